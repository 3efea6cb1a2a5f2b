// Expression synthesis (paper §5): apply a FAP stream to a target face, or clone a
// source person's dynamic expression onto it.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "fapkit/analysis/dynamic_model.h"
#include "fapkit/analysis/fitted_face.h"
#include "fapkit/face/model.h"
#include "fapkit/fap/stream.h"

namespace fapkit {

// A face animation ready to play or export: per frame, every vertex in the target
// photo's pixels (x right, y down) with depth.
struct Animation {
  std::string model = "builtin";
  std::string face;   // the fitted face file it animates
  std::string image;  // that face's photo
  int image_width = 0, image_height = 0;
  double fps = 25;
  std::vector<Vertices> frames;
};

// JSON: {"format": "fapkit.anim", "version": 1, "model", "face", "image", "image_size",
//        "fps", "frames": [[[x, y, z], …], …]}
std::string write_animation(const Animation& a);
Animation read_animation(std::string_view text, std::string_view source = "<memory>");
Animation read_animation_file(const std::filesystem::path& path);

// The fitted face an animation plays on: its `face` file when that can be read, else
// one made from the animation's own first frame and photo.
FittedFace animation_face(const Animation& animation);

// §5, second kind: the target's FDP points move by FAP × its own FAPU, the rest by the
// deformation (face/animate.h).
Animation apply_stream(const FapStream& stream, const FaceModel& base, const FittedFace& target);

// §5, first kind: the source's displacement vectors from its neutral, turned upright
// and scaled by the FAPU ratio (x by ES0, y by ENS0 + MNS0, as in the analysis's
// normalisation), turned into the target's frame and added to its neutral.
Animation clone_expression(const DynamicModel& source, const FaceModel& base,
                           const FittedFace& target);

}  // namespace fapkit
