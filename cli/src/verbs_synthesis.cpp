// fapkit analyze | encode | apply | clone — the paper's §4 and §5.
#include <cmath>
#include <cstdio>

#include "cli.h"
#include "fapkit/analysis/encode.h"
#include "fapkit/analysis/synthesis.h"
#include "fapkit/app/analyze_run.h"
#include "fapkit/converters/fap_table_io.h"
#include "fapkit/face/model_io.h"
#include "fapkit/fap/error.h"
#include "fapkit/fap/fap_io.h"
#include "fapkit/fap/file_io.h"
#include "progress.h"

namespace fapkit::cli {

void add_synthesis_verbs(CLI::App& app, std::vector<Verb>& verbs) {
  {
    auto* cmd = app.add_subcommand(
        "analyze", "Representative expressions: normalise, trim, generalized median, MAD");
    static AnalyzeRunOptions o;
    static std::string manifest, out;
    cmd->add_option("--manifest", manifest, "dataset manifest (fapkit synth writes one)")
        ->required();
    cmd->add_option("--alpha", o.analysis.alpha, "share trimmed per displacement set, eq. (6)")
        ->capture_default_str();
    cmd->add_option("--fps", o.fps, "frame rate of the .fap streams")->capture_default_str();
    cmd->add_option("--duration", o.duration_s, "seconds from neutral to apex in the .fap streams")
        ->capture_default_str();
    cmd->add_option("-o,--output", out, "output folder")->required();
    verbs.push_back(
        {cmd, [] {
           o.manifest = manifest;
           o.out = out;
           if (!(o.analysis.alpha >= 0 && o.analysis.alpha < 1))
             throw Error("--alpha must be within [0, 1)");
           if (o.fps != std::floor(o.fps))
             std::fprintf(
                 stderr,
                 "warning: --fps %g is not an integer: players that read a .fap header's fps as an "
                 "integer (Greta, Xface) will misread the streams\n",
                 o.fps);
           ProgressBar bar("analyze");
           const AnalyzeRunSummary s = run_analyze(o, std::ref(bar));
           std::printf("%-9s %6s %7s %12s %12s %12s %12s\n", "class", "models", "trimmed", "MAD",
                       "MAD trimmed", "eq7 exact", "eq7 greedy");
           for (const ExpressionResult& r : s.expressions)
             std::printf("%-9s %6d %7zu %12.4f %12.4f %12.5f %12.5f\n",
                         r.analysis.expression.c_str(), r.analysis.models, r.trimmed_ids.size(),
                         r.analysis.mad_untrimmed, r.analysis.mad, r.analysis.objective_exact,
                         r.analysis.objective_greedy);
           for (const ExpressionResult& r : s.expressions)
             if (r.has_prototype)
               std::printf(
                   "%-9s against its prototype: mean |peak - prototype| / |prototype| %.0f %%, %d "
                   "FAPs flipped\n",
                   r.analysis.expression.c_str(), 100 * r.round_trip.mean_relative_error,
                   r.round_trip.flipped);
           for (const ExpressionResult& r : s.expressions)
             if (!r.analysis.note.empty())
               std::printf("note: %s: %s\n", r.analysis.expression.c_str(),
                           r.analysis.note.c_str());
           if (s.from_truth)
             std::printf("note: %d items had no track; their ground truth was analysed\n",
                         s.from_truth);
           std::printf("analysed %d models in %zu classes -> %s (%.2f s)\n", s.models,
                       s.expressions.size(), out.c_str(), s.seconds);
           return 0;
         }});
  }
  {
    auto* cmd = app.add_subcommand("encode",
                                   "A dynamic model (track file) -> .fap, via FAPU: the frontal "
                                   "x/y FAPs (not depth, eyeball or head-rotation FAPs)");
    static std::string track, model, out;
    static EncodeOptions o;
    cmd->add_option("--track", track, "dynamic model (fapkit track, or a representative.json)")
        ->required();
    cmd->add_option("--model", model, "model (default: the one in the track file)");
    cmd->add_option("--fps", o.fps, "output frame rate")->capture_default_str();
    cmd->add_option("--duration", o.duration_s,
                    "spread the frames over this many seconds (PCHIP); 0 keeps them");
    cmd->add_option("-o,--output", out, "output .fap (or .csv/.json)")->required();
    verbs.push_back(
        {cmd, [] {
           const DynamicModel m = read_dynamic_model_file(track);
           const FaceModel topology = load_face_model(model.empty() ? m.model : model);
           const FapStream s = encode_dynamic_model(m, topology, o);
           write_fap_output(out, s);
           std::printf(
               "encoded %zu frames, %zu FAPs (%s) -> %s\n", s.frames.size(), s.used().count(),
               "the frontal x/y FAPs; depth, eyeball and head-rotation FAPs are not encoded",
               out.c_str());
           return 0;
         }});
  }
  {
    auto* cmd =
        app.add_subcommand("apply", "Apply a .fap stream to a fitted target face (paper §5)");
    static std::string fap, face, out;
    static bool x20 = false;
    cmd->add_option("--fap", fap, ".fap (or .csv/.json) stream")->required();
    cmd->add_option("--face", face, "target fitted face (fapkit fit)")->required();
    cmd->add_flag("--x20", x20, "divide the .fap values by 20 (one 2.0 writer)");
    cmd->add_option("-o,--output", out, "animation JSON (fapkit play plays it)")->required();
    verbs.push_back({cmd, [] {
                       const FittedFace target = read_fitted_face_file(face);
                       const FaceModel base = load_face_model(target.model);
                       FapReadOptions ro;
                       ro.values_x20 = x20;
                       const FapStream s = read_fap_any(fap, ro);
                       Animation a = apply_stream(s, base, target);
                       a.face = face;
                       write_file_atomic(out, write_animation(a));
                       std::printf("applied %zu frames of %s to %s -> %s\n", a.frames.size(),
                                   fap.c_str(), face.c_str(), out.c_str());
                       return 0;
                     }});
  }
  {
    auto* cmd = app.add_subcommand(
        "clone", "Clone a tracked person's expression onto a fitted target face (paper §5)");
    static std::string source, face, out;
    cmd->add_option("--source", source, "source dynamic model (fapkit track)")->required();
    cmd->add_option("--face", face, "target fitted face (fapkit fit)")->required();
    cmd->add_option("-o,--output", out, "animation JSON (fapkit play plays it)")->required();
    verbs.push_back({cmd, [] {
                       const FittedFace target = read_fitted_face_file(face);
                       const FaceModel base = load_face_model(target.model);
                       Animation a =
                           clone_expression(read_dynamic_model_file(source), base, target);
                       a.face = face;
                       write_file_atomic(out, write_animation(a));
                       std::printf("cloned %zu frames of %s onto %s -> %s\n", a.frames.size(),
                                   source.c_str(), face.c_str(), out.c_str());
                       return 0;
                     }});
  }
}

}  // namespace fapkit::cli
