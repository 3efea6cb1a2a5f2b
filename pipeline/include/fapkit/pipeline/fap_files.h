// `fapkit info`, `validate` and `convert`: FAP files, one or many per call.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fapkit/fap/fap_io.h"
#include "fapkit/base/progress.h"
#include "fapkit/fap/summary.h"
#include "fapkit/fap/validate.h"

namespace fapkit::pipeline {

struct InfoOptions {
  std::vector<std::string> inputs;  // .fap files, or folders of them
  FapReadOptions read;
};
struct FileInfo {
  std::string file;
  FapSummary summary;
  FapReadReport report;
};
struct InfoSummary {
  std::vector<FileInfo> files;  // in the input order
};
InfoSummary run_info(const InfoOptions& options, const Progress& progress = {});

struct ValidateOptions {
  std::vector<std::string> inputs;  // .fap files, or folders of them
  FapReadOptions read;
};
struct FileValidation {
  std::string file;
  std::size_t frames = 0;
  std::vector<ValidationIssue> issues;  // empty: the file is valid
};
struct ValidateSummary {
  std::vector<FileValidation> files;
  int problems = 0;  // issues over all files
};
ValidateSummary run_validate(const ValidateOptions& options, const Progress& progress = {});

struct ConvertOptions {
  // Without `output_dir`: inputs[0] → `output` (.fap, .csv or .json by its extension).
  // With it: every input (files, or folders of them) → <output_dir>/<stem>.<to>.
  std::vector<std::string> inputs;
  std::string output;
  std::string output_dir;
  std::string to = "fap";  // with output_dir: fap, csv or json
  bool arkit = false;      // write ARKit-52 blendshape weights (CSV) instead of FAPs
  // Action units (fapkit/converters/action_units.h): `from_au` reads OpenFace AU
  // intensities (a CSV with AU01_r … columns; `face_id` as import's) and writes FAPs;
  // `to_au` reads FAPs and writes the AU intensities as OpenFace's columns (CSV).
  bool from_au = false, to_au = false;
  int face_id = -1;
  // `from_arkit` reads a blendshape capture (Live Link Face CSV, MediaPipe JSON or CSV;
  // fapkit/converters/arkit_capture.h) and writes FAPs at `fps` (0: the capture's rate).
  bool from_arkit = false;
  double fps = 0;
  int jobs = 1;  // with output_dir: inputs converted at once
  FapReadOptions read;
};
struct Conversion {
  std::string input, output;
  std::size_t frames = 0;
  std::int64_t rounded = 0;           // FAP values rounded to integers (.fap output)
  std::vector<std::string> warnings;  // what a strict player would misread
  std::vector<std::string> notes;     // from_arkit: the capture's summary
  std::string error;                  // not empty: this input failed and wrote nothing
};
struct ConvertSummary {
  std::vector<Conversion> files;  // in the input order
  int failed = 0;
};
// One input: throws fapkit::Error on a bad one. Many: every input converted that can be,
// each failure reported in its Conversion.
ConvertSummary run_convert(const ConvertOptions& options, const Progress& progress = {});

// Writes a FAP stream as .fap, .csv or .json by the path's extension; returns, for .fap,
// what a strict player would misread (a fractional fps).
std::vector<std::string> write_fap_output(const std::string& path, const FapStream& stream);

}  // namespace fapkit::pipeline
