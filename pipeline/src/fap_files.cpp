#include "fapkit/pipeline/fap_files.h"

#include <filesystem>

#include "fapkit/converters/arkit.h"
#include "fapkit/converters/arkit_capture.h"
#include "fapkit/converters/fap_table_io.h"
#include "fapkit/converters/landmark_formats.h"
#include "fapkit/face/action_units.h"
#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"
#include "fapkit/base/output_plan.h"
#include "fapkit/base/parallel.h"
#include "fapkit/pipeline/inputs.h"

namespace fs = std::filesystem;

namespace fapkit::pipeline {
namespace {

const std::vector<std::string> kFapExtensions = {".fap"};
const std::vector<std::string> kStreamExtensions = {".fap", ".csv", ".json"};

Conversion convert_one(const std::string& in, const std::string& out, const ConvertOptions& o) {
  Conversion c;
  c.input = in;
  c.output = out;
  if (o.from_au + o.to_au + o.from_arkit > 1)
    throw Error("--from-au, --to-au and --from-arkit: choose one");
  FapStream s;
  if (o.from_arkit) {
    ArkitImport imported = faps_from_arkit(read_arkit_capture(read_file(in), in), o.fps, in);
    s = std::move(imported.stream);
    c.notes = std::move(imported.notes);
  } else {
    s = o.from_au
            ? faps_from_action_units(read_openface_csv(read_file(in), in, o.face_id, false), in)
            : read_fap_any(in, o.read);
  }
  if (s.name.empty()) s.name = fs::path(in).stem().string();  // headerless input, AUs
  c.frames = s.frames.size();
  if (o.to_au) {
    if (fs::path(out).extension() != ".csv")
      throw Error("--to-au writes CSV: give an output ending in .csv", out);
    write_file_atomic(out, write_openface_csv(action_units_from_faps(s)));
    return c;
  }
  if (o.arkit) {
    if (fs::path(out).extension() != ".csv")
      throw Error("--arkit writes CSV: give an output ending in .csv", out);
    write_file_atomic(out, write_arkit_csv(s));
    return c;
  }
  c.warnings = write_fap_output(out, s);
  if (fs::path(out).extension() == ".fap") c.rounded = fap_values_rounded(s);
  return c;
}

ConvertSummary convert_many(const ConvertOptions& o, const Progress& progress) {
  if ((o.arkit || o.to_au) && o.to != "csv")
    throw Error(std::string(o.arkit ? "--arkit" : "--to-au") + " writes CSV: add --to csv");
  const std::vector<std::string> inputs = expand_inputs(o.inputs, kStreamExtensions);
  const std::vector<std::string> outputs = outputs_in(o.output_dir, inputs, o.to);
  make_output_folder(o.output_dir);
  ConvertSummary summary;
  summary.files.resize(inputs.size());
  const int n = static_cast<int>(inputs.size());
  parallel_for(
      n,
      [&](int b, int e, int) {
        for (int i = b; i < e; ++i) {
          try {
            summary.files[i] = convert_one(inputs[i], outputs[i], o);
          } catch (const std::exception& x) {
            Conversion& c = summary.files[i];
            c = {};
            c.input = inputs[i];
            c.output = outputs[i];
            c.error = x.what();
          }
        }
      },
      1, o.jobs);
  for (const Conversion& c : summary.files) summary.failed += !c.error.empty();
  if (progress) progress(n, n);
  return summary;
}

}  // namespace

std::vector<std::string> write_fap_output(const std::string& path, const FapStream& stream) {
  write_fap_any(path, stream);
  if (fs::path(path).extension() == ".fap") return fap_write_warnings(stream);
  return {};
}

InfoSummary run_info(const InfoOptions& o, const Progress& progress) {
  InfoSummary summary;
  const std::vector<std::string> inputs = expand_inputs(o.inputs, kFapExtensions);
  for (const std::string& file : inputs) {
    FileInfo info;
    info.file = file;
    const FapStream s = read_fap_file(file, o.read, &info.report);
    info.summary = summarize(s, info.report);
    summary.files.push_back(std::move(info));
    if (progress) progress(static_cast<int>(summary.files.size()), static_cast<int>(inputs.size()));
  }
  return summary;
}

ValidateSummary run_validate(const ValidateOptions& o, const Progress& progress) {
  ValidateSummary summary;
  const std::vector<std::string> inputs = expand_inputs(o.inputs, kFapExtensions);
  for (const std::string& file : inputs) {
    FapReadReport report;
    const FapStream s = read_fap_file(file, o.read, &report);
    summary.files.push_back({file, s.frames.size(), validate(s, &report)});
    summary.problems += static_cast<int>(summary.files.back().issues.size());
    if (progress) progress(static_cast<int>(summary.files.size()), static_cast<int>(inputs.size()));
  }
  return summary;
}

ConvertSummary run_convert(const ConvertOptions& o, const Progress& progress) {
  if (!o.output_dir.empty()) return convert_many(o, progress);
  if (o.inputs.size() != 1 || o.output.empty())
    throw Error("give an input and an output, or inputs and -o DIR (" +
                std::to_string(o.inputs.size() + !o.output.empty()) + " arguments given)");
  refuse_overwriting(o.output, o.inputs);
  ConvertSummary summary;
  summary.files.push_back(convert_one(o.inputs[0], o.output, o));
  return summary;
}

}  // namespace fapkit::pipeline
