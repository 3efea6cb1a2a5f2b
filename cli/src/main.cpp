#include <malloc.h>

#include <cstdlib>
#include <iostream>
#include <optional>

#include "cli.h"
#include "fapkit/base/error.h"
#include "fapkit/base/limits.h"
#include "fapkit/base/output_plan.h"

namespace {

// Limits on what any verb reads (fapkit/base/limits.h); accepted before or after the verb.
void add_limit_options(CLI::App& app, fapkit::Limits& limits) {
  const char* const group = "Limits (any verb)";
  app.add_option("--max-frames", limits.frames,
                 "refuse streams, tracks, animations and videos longer than this")
      ->check(fapkit::cli::within(1, 9e18))
      ->capture_default_str()
      ->group(group);
  app.add_option("--max-vertices", limits.vertices, "refuse face models with more vertices")
      ->check(fapkit::cli::within(1, 9e18))
      ->capture_default_str()
      ->group(group);
  app.add_option("--max-image-size", limits.image_side,
                 "refuse images and videos wider or taller (pixels)")
      ->check(fapkit::cli::within(1, 9e18))
      ->capture_default_str()
      ->group(group);
  app.add_option("--max-image-pixels", limits.image_pixels,
                 "refuse images and video frames with more pixels (width x height)")
      ->check(fapkit::cli::within(1, 9e18))
      ->capture_default_str()
      ->group(group);
  app.add_option("--max-file-size", limits.file_bytes,
                 "refuse larger input files (bytes; 2GB, 512MiB …)")
      ->transform(CLI::AsSizeValue(false))
      ->capture_default_str()
      ->group(group);
}

}  // namespace

int main(int argc, char** argv) {
  // llvmpipe page-faults megabytes per frame with glibc's default thresholds; these cut
  // a large mesh's render time about three-fold (DESIGN.md measurements).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  // FFmpeg's own complaints about a broken video ("moov atom not found") would add lines
  // to fapkit's one-line error, which names the file itself. A value set by the user wins.
  setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0);
  CLI::App app{
      "fapkit: MPEG-4 facial animation — FAP files, fitting, tracking, analysis, "
      "headless playback and glTF export"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "fapkit 0.1.0");
  fapkit::Limits limits;
  add_limit_options(app, limits);
  app.fallthrough();
  app.footer(
      "Every verb also takes the limit options --max-frames, --max-vertices, --max-image-size,\n"
      "--max-image-pixels and --max-file-size (see fapkit --help).");
  std::vector<fapkit::cli::Verb> verbs;
  fapkit::cli::add_fap_verbs(app, verbs);
  fapkit::cli::add_model_verbs(app, verbs);
  fapkit::cli::add_play_verbs(app, verbs);
  fapkit::cli::add_analysis_verbs(app, verbs);
  fapkit::cli::add_synthesis_verbs(app, verbs);
  fapkit::cli::add_export_verbs(app, verbs);
  fapkit::cli::add_demo_verbs(app, verbs);
  fapkit::cli::add_import_verbs(app, verbs);
  app.footer("");  // the verbs inherited it; the root's own help lists the options
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, as every other error: "fapkit <verb>: error: <what>", the verb's help named.
    std::string name;
    for (const fapkit::cli::Verb& verb : verbs)
      if (verb.app->parsed()) {
        name = verb.app->get_name();
        if (verb.app->get_parent() && verb.app->get_parent()->get_parent())
          name = verb.app->get_parent()->get_name() + " " + name;
      }
    const std::string prefix = name.empty() ? "fapkit" : "fapkit " + name;
    std::cerr << prefix << ": error: " << fapkit::printable(e.what(), 400) << " (" << prefix
              << " --help lists the options)\n";
    return 2;
  }
  fapkit::set_limits(limits);
  for (const fapkit::cli::Verb& verb : verbs) {
    if (!verb.app->parsed()) continue;
    std::string name = verb.app->get_name();
    if (verb.app->get_parent() && verb.app->get_parent()->get_parent())
      name = verb.app->get_parent()->get_name() + " " + name;
    try {
      std::optional<fapkit::OutputPlan> plan;
      if (verb.staged) plan.emplace();
      const int rc = verb.run();
      if (plan) plan->commit();
      return rc;
    } catch (const fapkit::Failure& e) {  // the machine failed, not the input
      std::cerr << "fapkit " << name << ": error: " << e.what() << "\n";
      return 1;
    } catch (const fapkit::Error& e) {
      std::cerr << "fapkit " << name << ": error: " << e.what() << "\n";
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "fapkit " << name << ": error: " << e.what() << "\n";
      return 1;
    }
  }
  return 2;
}
