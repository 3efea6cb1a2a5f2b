// fapkit import | landmarks — other trackers' landmark tracks in, and dlib's out.
#include <cstdio>
#include <limits>
#include <memory>

#include "cli.h"
#include "fapkit/base/error.h"
#include "fapkit/pipeline/import.h"
#include "media.h"
#include "progress.h"

namespace fapkit::cli {
namespace {

void add_import(CLI::App& app, std::vector<Verb>& verbs) {
  auto* cmd = app.add_subcommand(
      "import",
      "Another tracker's landmarks (OpenFace 2.0 CSV, or a 68-point CSV/JSON) -> a fapkit "
      "track of the fitted model, ready for encode, clone, play, export and analyze");
  struct Args {
    pipeline::ImportOptions o;
    std::string openface, landmarks, size;
  };
  auto a = std::make_shared<Args>();
  auto* of = cmd->add_option("--openface", a->openface,
                             "OpenFace 2.0 FeatureExtraction CSV (landmarks, pose, gaze)");
  auto* lm = cmd->add_option("--landmarks", a->landmarks,
                             "68-point track in iBUG order: CSV frame,x0,y0,…,x67,y67 or JSON "
                             "[{\"frame\": n, \"points\": [[x, y] × 68]}] (fapkit landmarks)");
  of->excludes(lm);
  cmd->add_option("--face-id", a->o.face_id, "OpenFace: the face to import (files with several)")
      ->check(within(0, 2147483647));
  cmd->add_option("--min-confidence", a->o.import.min_confidence,
                  "frames below it (or with success 0) are interpolated")
      ->check(within(0, 1))
      ->capture_default_str();
  cmd->add_option("--fps", a->o.fps, "frame rate (default: OpenFace's timestamps, else 25)")
      ->check(within(0.01, 1000));
  cmd->add_option("--image-size", a->size,
                  "WxH of the video (default: the landmark file's, which fapkit landmarks writes; "
                  "else the landmarks' extent and a margin)");
  cmd->add_flag(
      "--keep-head-motion", a->o.import.keep_head_motion,
      "keep the head's translation, scale and roll in the positions (default: taken "
      "out; the head's rotation goes to FAPs 48-50, from OpenFace's pose or the landmarks)");
  cmd->add_option("--expression", a->o.expression, "label stored in the track (analyze)");
  cmd->add_option("--person", a->o.person, "label stored in the track (analyze)");
  cmd->add_option("--fitted", a->o.fitted, "also write the fitted neutral face (JSON)");
  add_model_flags(cmd, a->o.model);
  cmd->add_option("-o,--output", a->o.output, "track JSON")->required();
  verbs.push_back(
      {cmd, [a] {
         pipeline::ImportOptions o = a->o;
         if (a->openface.empty() == a->landmarks.empty())
           throw Error("give --openface FILE or --landmarks FILE");
         o.source = a->openface.empty() ? pipeline::LandmarkSource::Landmarks
                                        : pipeline::LandmarkSource::OpenFace;
         o.input = a->openface.empty() ? a->landmarks : a->openface;
         if (!a->size.empty())
           parse_size(a->size, "--image-size", 1, std::numeric_limits<int>::max(),
                      o.import.image_width, o.import.image_height);
         const pipeline::ImportSummary s = pipeline::run_import(o);
         std::printf(
             "imported %d frames (%d interpolated) of %s: fitted on frame %lld "
             "(%.2f px at the landmarks), %d nodes at %g fps%s%s -> %s\n",
             s.report.frames, s.report.interpolated, o.input.c_str(),
             static_cast<long long>(s.report.neutral_frame), s.report.fit_rms_px, s.nodes, s.fps,
             s.has_head ? (s.report.head_from_landmarks ? ", head pose (from the landmarks)"
                                                        : ", head pose")
                        : "",
             s.has_gaze ? ", gaze" : "", o.output.c_str());
         return 0;
       }});
}

void add_landmarks(CLI::App& app, std::vector<Verb>& verbs) {
  auto* cmd = app.add_subcommand(
      "landmarks", "dlib's 68 landmarks through a video -> the JSON import --landmarks reads");
  auto o = std::make_shared<pipeline::LandmarksOptions>();
  cmd->add_option("--video", o->video, "a video file or a folder of frames")->required();
  cmd->add_option("--landmark-model", o->landmark_model,
                  "dlib's 68-point shape predictor (Debian libdlib-data)")
      ->capture_default_str();
  cmd->add_option("--detect-every", o->detect_every,
                  "run the face detector on every N-th frame (between: refit in its box)")
      ->check(within(1, 100000))
      ->capture_default_str();
  cmd->add_option("-o,--output", o->output, "landmarks JSON")->required();
  verbs.push_back(
      {cmd, [o] {
         ProgressBar bar("landmarks");
         const pipeline::LandmarksSummary s = media_verbs().landmarks(*o, std::ref(bar));
         std::printf("found the face in %d of %d frames (%d detector runs) in %.1f s -> %s\n",
                     s.found, s.frames, s.detections, s.seconds, o->output.c_str());
         for (const std::string& w : s.warnings)
           std::fprintf(stderr, "landmarks: warning: %s\n", printable(w).c_str());
         return 0;
       }});
}

}  // namespace

void add_import_verbs(CLI::App& app, std::vector<Verb>& verbs) {
  add_import(app, verbs);
  add_landmarks(app, verbs);
}

}  // namespace fapkit::cli
