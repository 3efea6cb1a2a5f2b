// fapkit demo — the main job.
#include <cstdio>

#include "cli.h"
#include "fapkit/app/demo_run.h"
#include "fapkit/fap/error.h"
#include "progress.h"

namespace fapkit::cli {

void add_demo_verbs(CLI::App& app, std::vector<Verb>& verbs) {
  auto* cmd =
      app.add_subcommand("demo",
                         "The whole method on the built-in data: synth, fit, track, analyze, "
                         "apply, play, export, and an HTML report");
  static DemoOptions o;
  static std::string out = "demo-out";
  cmd->add_option("-o,--output", out, "output folder")->capture_default_str();
  cmd->add_option("--persons", o.persons, "persons in the population")->capture_default_str();
  cmd->add_flag("--quick", o.quick, "a small, fast run (4 persons, 320x240)");
  cmd->add_option("--seed", o.seed, "random seed")->capture_default_str();
  static std::string guard;
  cmd->add_option("--guard-model", guard,
                  "also make a population with this model (e.g. candide3.wfm), track it with the "
                  "built-in one and report its round trip");
  verbs.push_back(
      {cmd, [] {
         o.out = out;
         o.guard_model = guard;
         if (o.persons < 2 || o.persons > 200) throw Error("--persons must be within 2..200");
         std::unique_ptr<ProgressBar> bar;
         std::string current;
         const DemoSummary s = run_demo(o, [&](const std::string& stage, int done, int total) {
           if (stage != current) {
             current = stage;
             bar = std::make_unique<ProgressBar>(stage);
           }
           (*bar)(done, total);
         });
         for (const DemoStage& st : s.stages)
           std::printf("  %6.2f s  %s\n", st.seconds, st.name.c_str());
         std::printf("%-9s %18s %8s %18s %8s\n", "round trip", "error (model)", "flipped",
                     "error (KLT)", "flipped");
         for (const DemoRoundTrip& r : s.round_trip)
           std::printf("%-10s %17.0f%% %8d %17.0f%% %8d\n", r.expression.c_str(),
                       100 * r.error_model, r.flipped_model, 100 * r.error_klt, r.flipped_klt);
         if (!s.guard_round_trip.empty())
           std::printf("guard (%s, tracked with the built-in model; truth encoded with %s):\n",
                       o.guard_model.filename().string().c_str(),
                       o.guard_model.filename().string().c_str());
         for (const GuardRoundTrip& r : s.guard_round_trip)
           std::printf("%-10s %17.0f%% %8d %17.0f%% %8d\n", r.expression.c_str(),
                       100 * r.error_tracked, r.flipped_tracked, 100 * r.error_truth,
                       r.flipped_truth);
         if (!s.motion.empty())
           std::printf(
               "motion followed (median per FDP point): least %.2f (%s) model-based, KLT + "
               "deformation %.2f there\n",
               s.motion.front().followed_model, s.motion.front().fdp.c_str(),
               s.motion.front().followed_klt);
         std::printf(
             "demo: %d sequences, tracking error %.2f px model-based (%.0f frames/s), %.2f px KLT "
             "+ deformation "
             "(%.0f frames/s), %zu .fap, %zu .glb, %zu videos -> %s (%.1f s)\n",
             s.sequences, s.mean_error_model, s.track_fps_model, s.mean_error_klt, s.track_fps_klt,
             s.faps.size(), s.glbs.size(), s.videos.size(), s.report.string().c_str(), s.seconds);
         return 0;
       }});
}

}  // namespace fapkit::cli
