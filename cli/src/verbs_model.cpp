// fapkit model info | export — face models.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli.h"
#include "fapkit/converters/obj.h"
#include "fapkit/face/animate.h"
#include "fapkit/face/model_io.h"
#include "fapkit/fap/error.h"
#include "fapkit/fap/file_io.h"

namespace fapkit::cli {
namespace {

struct ModelFlags {
  std::string model = "builtin";
  std::string fdp_map;
  void add(CLI::App* app) {
    app->add_option("--model", model, "builtin, a fapkit .json model, or a Candide-3 .wfm")
        ->capture_default_str();
    app->add_option("--fdp-map", fdp_map,
                    "FDP map TSV for a .wfm (default: <stem>_fdp.tsv beside it)");
  }
  FaceModel load() const { return load_face_model(model, fdp_map); }
};

// The frontal FDP groups a face model should cover (2, 3, 4, 5, 8, 9, 11).
bool frontal(const FdpInfo& p) {
  if (p.group == 2 || p.group == 3 || p.group == 4 || p.group == 5 || p.group == 8) return true;
  if (p.group == 9) return p.index < 8 || p.index > 11;  // not the teeth
  if (p.group == 11) return p.index <= 3;                // hairline, not the skull's back
  return false;
}

}  // namespace

void add_model_verbs(CLI::App& app, std::vector<Verb>& verbs) {
  auto* model = app.add_subcommand("model", "Face models: info, export");
  model->require_subcommand(1);
  {
    auto* cmd = model->add_subcommand(
        "info", "Vertices, triangles, FDP coverage, FAPU and animatable FAPs");
    static ModelFlags flags;
    static bool json = false;
    flags.add(cmd);
    cmd->add_flag("--json", json, "print a machine-readable JSON summary");
    verbs.push_back(
        {cmd, [] {
           const FaceModel m = flags.load();
           const Fapu f = m.fapu();
           const FaceAnimator animator(m);
           std::vector<std::string> missing;
           int frontal_count = 0;
           for (const FdpInfo& p : fdp_table()) {
             if (!frontal(p)) continue;
             ++frontal_count;
             if (!m.fdp_position(p.name)) missing.emplace_back(p.name);
           }
           std::vector<int> faps;
           for (int fap = 3; fap <= kNumFaps; ++fap)
             if (animator.has_field(fap) || (fap >= 48 && fap <= 50)) faps.push_back(fap);
           if (json) {
             nlohmann::ordered_json j;
             j["name"] = m.name;
             j["vertices"] = m.vertex_count();
             j["triangles"] = m.triangles.size();
             j["fdp_points"] = m.fdp.size() + m.fdp_extra.size();
             j["frontal_fdp_missing"] = missing;
             j["fapu"] = {{"ES0", f.es0},
                          {"IRISD0", f.irisd0},
                          {"ENS0", f.ens0},
                          {"MNS0", f.mns0},
                          {"MW0", f.mw0}};
             j["animated_faps"] = faps;
             j["animation_units"] = m.has_animation_units;
             std::cout << j.dump(2) << "\n";
             return 0;
           }
           std::printf("model      %s\n", m.name.c_str());
           std::printf("vertices   %d\n", m.vertex_count());
           std::printf("triangles  %zu\n", m.triangles.size());
           std::printf("FDP points %zu (frontal: %d of %d present)\n",
                       m.fdp.size() + m.fdp_extra.size(),
                       frontal_count - static_cast<int>(missing.size()), frontal_count);
           if (!missing.empty()) {
             std::printf("  missing:");
             for (const auto& n : missing) std::printf(" %s", n.c_str());
             std::printf("\n");
           }
           std::printf(
               "FAPU       ES0 %.4g  IRISD0 %.4g  ENS0 %.4g  MNS0 %.4g  MW0 %.4g (model units)\n",
               f.es0, f.irisd0, f.ens0, f.mns0, f.mw0);
           std::printf("FAPs       %zu animate this model%s\n", faps.size(),
                       m.has_animation_units ? " (it also has its own animation units)" : "");
           return 0;
         }});
  }
  {
    auto* cmd = model->add_subcommand("export", "Write a model as .obj (or fapkit .json)");
    static ModelFlags flags;
    static std::string out;
    flags.add(cmd);
    cmd->add_option("output", out, "output .obj or .json")->required();
    verbs.push_back({cmd, [] {
                       const FaceModel m = flags.load();
                       const std::filesystem::path p(out);
                       if (p.extension() == ".obj") {
                         write_obj_file(p, m);
                       } else if (p.extension() == ".json") {
                         write_file_atomic(p, write_face_json(m));
                       } else {
                         throw Error("unknown output format '" + p.extension().string() +
                                         "' (expected .obj or .json)",
                                     out);
                       }
                       std::printf("%s -> %s (%d vertices, %zu triangles)\n", flags.model.c_str(),
                                   out.c_str(), m.vertex_count(), m.triangles.size());
                       return 0;
                     }});
  }
}

}  // namespace fapkit::cli
