// fapkit model info | export — face models.
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli.h"
#include "fapkit/pipeline/model.h"

namespace fapkit::cli {
namespace {

void print_model_info(const pipeline::ModelInfoSummary& s, bool json) {
  const Fapu& f = s.fapu;
  if (json) {
    const nlohmann::ordered_json fapu = {
        {"ES0", f.es0}, {"IRISD0", f.irisd0}, {"ENS0", f.ens0}, {"MNS0", f.mns0}, {"MW0", f.mw0}};
    const nlohmann::ordered_json j = {{"name", s.name},
                                      {"vertices", s.vertices},
                                      {"triangles", s.triangles},
                                      {"fdp_points", s.fdp_points},
                                      {"frontal_fdp_missing", s.frontal_missing},
                                      {"fapu", fapu},
                                      {"animated_faps", s.animated_faps},
                                      {"animation_units", s.animation_units}};
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("model      %s\n", s.name.c_str());
  std::printf("vertices   %d\n", s.vertices);
  std::printf("triangles  %zu\n", s.triangles);
  std::printf("FDP points %zu (frontal: %d of %d present)\n", s.fdp_points,
              s.frontal_fdp - static_cast<int>(s.frontal_missing.size()), s.frontal_fdp);
  if (!s.frontal_missing.empty()) {
    std::printf("  missing:");
    for (const auto& n : s.frontal_missing) std::printf(" %s", n.c_str());
    std::printf("\n");
  }
  std::printf("FAPU       ES0 %.4g  IRISD0 %.4g  ENS0 %.4g  MNS0 %.4g  MW0 %.4g (model units)\n",
              f.es0, f.irisd0, f.ens0, f.mns0, f.mw0);
  std::printf("FAPs       %zu animate this model%s\n", s.animated_faps.size(),
              s.animation_units ? " (it also has its own animation units)" : "");
}

}  // namespace

void add_model_flags(CLI::App* app, pipeline::ModelSpec& spec) {
  app->add_option("--model", spec.model, "builtin, a fapkit .json model, or a Candide-3 .wfm")
      ->capture_default_str();
  app->add_option("--fdp-map", spec.fdp_map,
                  "FDP map TSV for a .wfm (default: <stem>_fdp.tsv beside it)");
}

void add_model_verbs(CLI::App& app, std::vector<Verb>& verbs) {
  auto* model = app.add_subcommand("model", "Face models: info, export");
  model->require_subcommand(1);
  {
    auto* cmd = model->add_subcommand(
        "info", "Vertices, triangles, FDP coverage, FAPU and animatable FAPs");
    struct Args {
      pipeline::ModelInfoOptions o;
      bool json = false;
    };
    auto a = std::make_shared<Args>();
    add_model_flags(cmd, a->o.model);
    cmd->add_flag("--json", a->json, "print a machine-readable JSON summary");
    verbs.push_back({cmd, [a] {
                       print_model_info(pipeline::run_model_info(a->o), a->json);
                       return 0;
                     }});
  }
  {
    auto* cmd = model->add_subcommand("export", "Write a model as .obj (or fapkit .json)");
    auto o = std::make_shared<pipeline::ModelExportOptions>();
    add_model_flags(cmd, o->model);
    cmd->add_option("output", o->output, "output .obj or .json")->required();
    verbs.push_back({cmd, [o] {
                       const pipeline::ModelExportSummary s = pipeline::run_model_export(*o);
                       std::printf("%s -> %s (%d vertices, %zu triangles)\n",
                                   o->model.model.c_str(), o->output.c_str(), s.vertices,
                                   s.triangles);
                       return 0;
                     }});
  }
}

}  // namespace fapkit::cli
