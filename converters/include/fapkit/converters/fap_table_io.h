// FAP streams as CSV (one row per frame, one column per FAP) and JSON.
//
// CSV columns: `frame`, then the FAP 1 fields (viseme_select1, viseme_select2,
// viseme_blend, viseme_def), the FAP 2 fields (expression_select1, expression_intensity1,
// expression_select2, expression_intensity2, init_face, expression_def), then FAPs 3..68
// by ISO name. An empty cell means "not masked", so the mask survives the round trip.
// Leading `#` lines carry the name and fps: `# name: …`, `# fps: 25`.
//
// JSON: {"format": "fapkit.fap", "version": 1, "name", "fps",
//        "frames": [{"number", "faps": {"open_jaw": 120, …}, "viseme": {…}, "expression": {…}}]}
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "fapkit/fap/fap_io.h"

namespace fapkit {

std::string write_fap_csv(const FapStream& stream);
FapStream read_fap_csv(std::string_view text, std::string_view source = "<memory>");

std::string write_fap_json(const FapStream& stream);
FapStream read_fap_json(std::string_view text, std::string_view source = "<memory>");

// Reads a stream from `.csv` or `.json` by extension, anything else as `.fap` with
// `options`; throws fapkit::Error.
FapStream read_fap_any(const std::filesystem::path& path, const FapReadOptions& options = {});
// Writes `.fap`, `.csv` or `.json` by extension, atomically.
void write_fap_any(const std::filesystem::path& path, const FapStream& stream);

}  // namespace fapkit
