#include "fapkit/analysis/dataset.h"

#include <map>
#include <nlohmann/json.hpp>

#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"
#include "fapkit/base/limits.h"
#include "fapkit/face/json_document.h"

namespace fs = std::filesystem;

namespace fapkit {

Dataset read_dataset(const fs::path& manifest) {
  return parse_dataset(read_file(manifest), manifest.parent_path(), manifest.string());
}

Dataset parse_dataset(std::string_view text, const fs::path& root, std::string_view source) {
  return read_json_document<Dataset>(
      text, source, "fapkit.dataset", "a manifest from fapkit synth",
      [&](const nlohmann::json& j, Dataset& d, const std::string& src) {
        d.root = root;
        d.fps = read_fps(j, src);
        d.prototypes = j.value("prototypes", "");
        if (j.contains("image_size"))
          read_image_size(j["image_size"], d.image_width, d.image_height, src);
        std::map<std::string, std::string> ids, tracks;  // → the item that has it
        for (const auto& it : j.at("items")) {
          DatasetItem i;
          i.id = it.value("id", "");
          i.person = it.value("person", "");
          i.expression = it.value("expression", "");
          if (i.expression.empty()) throw Error("item '" + i.id + "' has no expression label", src);
          // Labels become file names in analyze's output: none may leave the folder.
          check_file_label(i.expression, "expression", src);
          if (!i.id.empty()) check_file_label(i.id, "item id", src);
          if (!i.person.empty()) check_file_label(i.person, "person", src);
          i.outlier = it.value("outlier", false);
          i.frames = it.value("frames", "");
          i.truth = it.value("truth", "");
          i.fitted_truth = it.value("fitted_truth", "");
          i.track = it.value("track", "");
          // A sequence listed twice would count twice in its class's median.
          const std::string name = "item '" + i.id + "'";
          if (!i.id.empty() && !ids.emplace(i.id, name).second)
            throw Error(name + " is listed twice: a sequence would count twice", src);
          if (!i.track.empty() && !tracks.emplace(i.track, name).second)
            throw Error(name + " has the track of " + tracks[i.track] + " (" + i.track +
                            "): a sequence would count twice",
                        src);
          d.items.push_back(i);
        }
      });
}

void write_dataset(const fs::path& manifest, const Dataset& d) {
  nlohmann::ordered_json j = json_document("fapkit.dataset");
  j["fps"] = d.fps;
  j["image_size"] = {d.image_width, d.image_height};
  if (!d.prototypes.empty()) j["prototypes"] = d.prototypes;
  auto& items = j["items"] = nlohmann::ordered_json::array();
  for (const DatasetItem& i : d.items) {
    nlohmann::ordered_json ji = {{"id", i.id},
                                 {"person", i.person},
                                 {"expression", i.expression},
                                 {"outlier", i.outlier},
                                 {"frames", i.frames},
                                 {"truth", i.truth},
                                 {"fitted_truth", i.fitted_truth}};
    if (!i.track.empty()) ji["track"] = i.track;
    items.push_back(ji);
  }
  write_file_atomic(manifest, j.dump(1) + "\n");
}

}  // namespace fapkit
