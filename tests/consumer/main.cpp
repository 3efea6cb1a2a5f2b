// Built against the installed fapkit, linking every exported target and calling one
// function of each: the package config must find everything those targets name.
#include <fapkit/analysis/encode.h>
#include <fapkit/vision/track.h>
#include <fapkit/converters/fap_table_io.h>
#include <fapkit/face/model_io.h>
#include <fapkit/fap/fap_io.h>
#include <fapkit/pipeline/media.h>
#include <fapkit/pipeline/model.h>
#include <fapkit/player/renderer.h>

int main() {
  const fapkit::FapStream s = fapkit::read_fap(
      "2.1 consumer 25 1\n"
      "0 0 1 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 "
      "0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n"
      "0 512\n");
  if (s.frames.size() != 1 || s.frames[0].get(3) != 512.0f) return 1;  // fap
  const fapkit::FaceModel& model = fapkit::builtin_face();             // face
  if (model.vertex_count() < 100) return 2;
  if (fapkit::write_fap_csv(s).find("open_jaw") == std::string::npos) return 3;  // converters
  if (fapkit::observable_faps(model).empty()) return 4;                          // analysis
  fapkit::RenderOptions options;                                                 // player
  options.width = options.height = 64;
  fapkit::Renderer renderer(model, options);
  if (renderer.render(model.vertices).cols != 64) return 5;
  if (fapkit::pipeline::run_model_info({}).vertices != model.vertex_count()) return 6;  // pipeline
  if (fapkit_media_verbs()->version != fapkit::pipeline::kMediaVerbsVersion) return 7;    // media
  const cv::Mat plot = fapkit::plot_series({{0.0, 1.0}}, {"x"}, "t", "y");              // vision
  if (plot.empty()) return 8;
  return 0;
}
