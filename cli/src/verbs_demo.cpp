// fapkit demo — the main job.
#include <cstdio>
#include <memory>

#include "cli.h"
#include "media.h"
#include "progress.h"

namespace fapkit::cli {
namespace {

void print_demo(const pipeline::DemoOptions& o, const pipeline::DemoSummary& s) {
  for (const pipeline::DemoStage& st : s.stages)
    std::printf("  %6.2f s  %s\n", st.seconds, st.name.c_str());
  std::printf("%-9s %18s %8s %18s %8s\n", "round trip", "error (model)", "flipped", "error (KLT)",
              "flipped");
  for (const pipeline::DemoRoundTrip& r : s.round_trip)
    std::printf("%-10s %17.1f%% %8d %17.1f%% %8d\n", r.expression.c_str(), 100 * r.error_model,
                r.flipped_model, 100 * r.error_klt, r.flipped_klt);
  const std::string guard = o.guard_model.filename().string();
  if (!s.guard_round_trip.empty()) {
    std::printf("guard: a population of %s, tracked with the built-in model (model-based)\n",
                guard.c_str());
    std::printf("%-9s %18s %8s %18s %8s\n", "guard", "error (tracked)", "flipped",
                "error (its truth)", "flipped");
  }
  for (const pipeline::GuardRoundTrip& r : s.guard_round_trip)
    std::printf("%-10s %17.1f%% %8d %17.1f%% %8d\n", r.expression.c_str(), 100 * r.error_tracked,
                r.flipped_tracked, 100 * r.error_truth, r.flipped_truth);
  if (s.real_video)
    std::printf(
        "real video %s: %d frames at %.0f frames/s; played on the face %.4f, a still face "
        "%.4f: ratio %.2f (%d compared)\n",
        s.real_video->video.filename().string().c_str(), s.real_video->frames,
        s.real_video->track_fps, s.real_video->median, s.real_video->still_median,
        s.real_video->ratio, s.real_video->compared);
  if (!s.verdicts.empty())
    std::printf("%-10s %-9s %22s %22s\n", "classifier", "expected", "built-in head reads",
                "target reads");
  for (const pipeline::DemoVerdict& v : s.verdicts)
    std::printf("%-10s %-9s %15s %.2f %s %15s %.2f %s\n", v.expression.c_str(), v.expected.c_str(),
                v.head.read.empty() ? "no face" : v.head.read.c_str(), v.head.p_read,
                v.head.recognized ? "yes" : " no",
                v.target.read.empty() ? "no face" : v.target.read.c_str(), v.target.p_read,
                v.target.recognized ? "yes" : " no");
  if (!s.motion.empty())
    std::printf(
        "motion followed (median per FDP point): least %.2f (%s) model-based, KLT + "
        "deformation %.2f there\n",
        s.motion.front().followed_model, s.motion.front().fdp.c_str(),
        s.motion.front().followed_klt);
  std::printf(
      "demo: %d sequences, tracking error %.2f px model-based (%.0f frames/s), %.2f px KLT "
      "+ deformation (%.0f frames/s), %zu .fap, %zu .glb, %zu videos -> %s (%.1f s)\n",
      s.sequences, s.mean_error_model_px, s.track_fps_model, s.mean_error_klt_px, s.track_fps_klt,
      s.faps.size(), s.glbs.size(), s.videos.size(), s.report.string().c_str(), s.seconds);
}

}  // namespace

void add_demo_verbs(CLI::App& app, std::vector<Verb>& verbs) {
  auto* cmd =
      app.add_subcommand("demo",
                         "The whole method on the built-in data: synth, fit, track, analyze, "
                         "apply, play, export, and an HTML report");
  auto o = std::make_shared<pipeline::DemoOptions>();
  o->out = "demo-out";
  cmd->add_option("-o,--output", o->out, "output folder")->capture_default_str();
  cmd->add_option("--persons", o->persons, "persons in the population")
      ->check(within(1, 1000))
      ->capture_default_str();
  cmd->add_flag("--quick", o->quick, "a small, fast run (4 persons, 320x240)");
  cmd->add_option("--seed", o->seed, "random seed")->capture_default_str();
  cmd->add_option("--guard-model", o->guard_model,
                  "also make a population with this model (e.g. candide3.wfm), track it with the "
                  "built-in one and report its round trip");
  cmd->add_option("--real-video", o->real_video,
                  "also run fit --auto, track --anchor, encode and resynth on this face video "
                  "(scripts/fetch-real-media.sh) and report it");
  verbs.push_back({cmd,
                   [o] {
                     std::unique_ptr<ProgressBar> bar;
                     std::string current;
                     const auto progress = [&](const std::string& stage, int done, int total) {
                       if (stage != current) {
                         current = stage;
                         bar = std::make_unique<ProgressBar>(stage);
                       }
                       (*bar)(done, total);
                     };
                     print_demo(*o, media_verbs().demo(*o, progress));
                     return 0;
                   },
                   false});
}

}  // namespace fapkit::cli
