// `fapkit play`: a FAP stream or an animation played headlessly (OSMesa) to PNG frames or
// a video, on a model or on a fitted face over its photo.
#pragma once

#include <string>
#include <vector>

#include "fapkit/pipeline/options.h"

namespace fapkit::pipeline {

struct PlayOptions {
  std::string fap;         // a .fap (or .csv/.json) stream …
  std::string anim;        // … or an animation from apply or clone
  std::string face;        // with `fap`: play it on this fitted face, over its photo
  ModelSpec model;         // with `fap` alone
  std::string texture;     // photo that textures the face (through the model's UVs)
  std::string background;  // #RRGGBB or an image; default: the face's photo, or grey
  // 0 × 0: a fitted face's photo size (its longer side at most 1920), else 512 × 512
  int width_px = 512, height_px = 512;
  double fps = 0;  // output frame rate; 0: the stream's (animations play at their own)
  bool perspective = false, wireframe = false, fdp_points = false;
  bool control_mesh = false;  // the control mesh as it is instead of the full head
  bool antialias = true;       // 4x multisampling
  bool folds = true;           // compressed skin darkened (RenderOptions::folds)
  bool animation_units = false;  // the model's own units (Candide-3) instead of the deformation
  bool values_x20 = false;
  std::string contact_sheet;  // also a contact sheet PNG of every `every`-th frame
  int every = 0;              // 0: 24 thumbnails in all
  std::string output;         // a folder (frame_%05d.png) or a .mp4/.avi/.mkv video
  // Many streams in one call, instead of `fap` and `output`: every input (.fap/.csv/.json
  // files, or folders of them) → <output_dir>/<stem>/frame_%05d.png, or
  // <output_dir>/<stem>.<to> for a video; one renderer (and start-up) for all of them.
  std::vector<std::string> inputs;
  std::string output_dir;
  std::string to = "png";  // png, mp4, mkv or avi
};
struct PlayedFile {
  std::string input, output;
  int frames = 0;
  std::string error;  // why this input was skipped (nothing of it is left); empty: played
};
struct PlaySummary {
  int frames = 0;
  double fps = 0;
  std::string sink;  // what was written
  double seconds = 0, render_fps = 0;
  std::vector<std::string> notes;
  std::vector<PlayedFile> files;  // with output_dir: one per input, in the input order
  int failed = 0;                 // of them, skipped for an error
};
PlaySummary run_play(const PlayOptions& options, const Progress& progress = {});

}  // namespace fapkit::pipeline
