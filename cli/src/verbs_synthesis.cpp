// fapkit analyze | encode | apply | clone — the paper's §4 and §5.
#include <cmath>
#include <cstdio>
#include <memory>

#include "cli.h"
#include "fapkit/pipeline/encode.h"
#include "media.h"
#include "progress.h"

namespace fapkit::cli {
namespace {

void print_analysis(const pipeline::AnalyzeOptions& o, const pipeline::AnalyzeSummary& s) {
  std::printf("%-9s %6s %7s %12s %12s %12s %12s\n", "class", "models", "trimmed", "MAD",
              "MAD trimmed", "eq7 exact", "eq7 greedy");
  for (const pipeline::ExpressionResult& r : s.expressions)
    std::printf("%-9s %6d %7zu %12.4f %12.4f %12.5f %12.5f\n", r.analysis.expression.c_str(),
                r.analysis.models, r.trimmed_ids.size(), r.analysis.mad_untrimmed, r.analysis.mad,
                r.analysis.objective_exact, r.analysis.objective_greedy);
  for (const pipeline::ExpressionResult& r : s.expressions)
    if (r.has_prototype)
      std::printf(
          "%-9s against its prototype: mean |peak - prototype| / |prototype| %.1f %%, %d FAPs "
          "flipped\n",
          r.analysis.expression.c_str(), 100 * r.round_trip.mean_relative_error,
          r.round_trip.flipped);
  for (const pipeline::ExpressionResult& r : s.expressions)
    if (!r.analysis.note.empty())
      std::printf("note: %s: %s\n", r.analysis.expression.c_str(), r.analysis.note.c_str());
  if (s.from_truth)
    std::printf("note: %d items had no track; their ground truth was analysed\n", s.from_truth);
  std::printf("analysed %d models in %zu classes -> %s (%.2f s)\n", s.models, s.expressions.size(),
              o.out.c_str(), s.seconds);
}

void add_analyze(CLI::App& app, std::vector<Verb>& verbs) {
  auto* cmd = app.add_subcommand(
      "analyze", "Representative expressions: normalise, trim, generalized median, MAD");
  auto o = std::make_shared<pipeline::AnalyzeOptions>();
  cmd->add_option("--manifest", o->manifest, "dataset manifest (fapkit synth writes one)")
      ->required();
  cmd->add_option("--alpha", o->analysis.alpha, "share trimmed per displacement set, eq. (6)")
      ->check(within(0, 0.49))
      ->capture_default_str();
  cmd->add_option("--fps", o->fps, "frame rate of the .fap streams")
      ->check(within(0.01, 1000))
      ->capture_default_str();
  cmd->add_option("--duration", o->duration_s, "seconds from neutral to apex in the .fap streams")
      ->check(within(0, 3600, true))
      ->capture_default_str();
  cmd->add_option("-o,--output", o->out, "output folder")->required();
  verbs.push_back({cmd, [o] {
                     if (o->fps != std::floor(o->fps))
                       std::fprintf(stderr,
                                    "warning: --fps %g is not an integer: players that read a "
                                    ".fap header's fps as an integer (Greta, Xface) will "
                                    "misread the streams\n",
                                    o->fps);
                     ProgressBar bar("analyze");
                     print_analysis(*o, media_verbs().analyze(*o, std::ref(bar)));
                     return 0;
                   }});
}

void add_encode(CLI::App& app, std::vector<Verb>& verbs) {
  auto* cmd = app.add_subcommand("encode",
                                 "A dynamic model (track file) -> .fap, via FAPU: the frontal "
                                 "x/y FAPs read in the head's frame, head rotation (FAPs "
                                 "48-50) and gaze where the track has them, every value "
                                 "within a human face's range");
  auto o = std::make_shared<pipeline::EncodeOptions>();
  cmd->add_option("--track", o->track, "dynamic model (fapkit track, or a representative.json)")
      ->required();
  cmd->add_option("--model", o->model, "model (default: the one in the track file)");
  cmd->add_option("--fps", o->encoding.fps, "output frame rate")
      ->check(within(0.01, 1000))
      ->capture_default_str();
  cmd->add_option("--duration", o->encoding.duration_s,
                  "spread the frames over this many seconds (PCHIP); 0 keeps them")
      ->check(within(0, 3600));
  cmd->add_option("-o,--output", o->output, "output .fap (or .csv/.json)")->required();
  verbs.push_back({cmd, [o] {
                     const pipeline::EncodeSummary s = pipeline::run_encode(*o);
                     print_warnings(o->output, s.warnings);
                     std::printf("encoded %zu frames, %zu FAPs -> %s\n", s.frames, s.faps,
                                 o->output.c_str());
                     return 0;
                   }});
}

void add_apply(CLI::App& app, std::vector<Verb>& verbs) {
  auto* cmd = app.add_subcommand("apply", "Apply a .fap stream to a fitted target face (paper §5)");
  auto o = std::make_shared<pipeline::ApplyOptions>();
  cmd->add_option("--fap", o->fap, ".fap (or .csv/.json) stream")->required();
  cmd->add_option("--face", o->face, "target fitted face (fapkit fit)")->required();
  cmd->add_flag("--x20", o->values_x20, "divide the .fap values by 20 (one 2.0 writer)");
  cmd->add_option("-o,--output", o->output, "animation JSON (fapkit play plays it)")->required();
  verbs.push_back({cmd, [o] {
                     const pipeline::AnimationSummary s = pipeline::run_apply(*o);
                     std::printf("applied %zu frames of %s to %s -> %s\n", s.frames, o->fap.c_str(),
                                 o->face.c_str(), o->output.c_str());
                     return 0;
                   }});
}

void add_clone(CLI::App& app, std::vector<Verb>& verbs) {
  auto* cmd = app.add_subcommand(
      "clone", "Clone a tracked person's expression onto a fitted target face (paper §5)");
  auto o = std::make_shared<pipeline::CloneOptions>();
  cmd->add_option("--source", o->source, "source dynamic model (fapkit track)")->required();
  cmd->add_option("--face", o->face, "target fitted face (fapkit fit)")->required();
  cmd->add_option("-o,--output", o->output, "animation JSON (fapkit play plays it)")->required();
  verbs.push_back({cmd, [o] {
                     const pipeline::AnimationSummary s = pipeline::run_clone(*o);
                     std::printf("cloned %zu frames of %s onto %s -> %s\n", s.frames,
                                 o->source.c_str(), o->face.c_str(), o->output.c_str());
                     return 0;
                   }});
}

}  // namespace

void add_synthesis_verbs(CLI::App& app, std::vector<Verb>& verbs) {
  add_analyze(app, verbs);
  add_encode(app, verbs);
  add_apply(app, verbs);
  add_clone(app, verbs);
}

}  // namespace fapkit::cli
