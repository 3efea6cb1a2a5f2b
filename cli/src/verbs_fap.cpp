// fapkit info | validate | convert — FAP files.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli.h"
#include "fapkit/base/error.h"
#include "fapkit/base/text.h"
#include "fapkit/fap/tables.h"
#include "fapkit/pipeline/fap_files.h"

namespace fapkit::cli {
namespace {

void add_read_flags(CLI::App* app, FapReadOptions& read) {
  app->add_flag("--x20", read.values_x20,
                "divide values by 20 (one 2.0 writer stores 20x the FAP values)");
  app->add_flag("--strict", read.strict,
                "refuse stray lines (neither header, mask nor values) instead of skipping them");
}

nlohmann::ordered_json summary_json(const pipeline::FileInfo& f) {
  const FapSummary& s = f.summary;
  nlohmann::ordered_json j;
  j["file"] = f.file;
  j["version"] = s.version;
  j["name"] = s.name;
  j["fps"] = s.fps;
  j["frames"] = s.frames;
  j["duration_s"] = s.duration_s;
  j["numbering"] = std::string(to_string(s.numbering));
  j["has_header"] = f.report.had_header;
  auto& faps = j["faps"] = nlohmann::ordered_json::array();
  for (const FapRange& r : s.faps)
    faps.push_back({{"fap", r.fap},
                    {"name", std::string(fap_info(r.fap).name)},
                    {"unit", std::string(to_string(fap_info(r.fap).unit))},
                    {"frames", r.frames},
                    {"min", r.min},
                    {"max", r.max}});
  j["warnings"] = f.report.warnings;
  return j;
}

void print_summary(const pipeline::FileInfo& f) {
  const FapSummary& s = f.summary;
  std::printf("%s\n", f.file.c_str());
  std::printf("  version   %s\n", s.version.empty() ? "(no header)" : s.version.c_str());
  std::printf("  name      %s\n", s.name.c_str());
  std::printf("  fps       %g\n", s.fps);
  std::printf("  frames    %lld (%s numbering)\n", static_cast<long long>(s.frames),
              std::string(to_string(s.numbering)).c_str());
  std::printf("  duration  %.3f s\n", s.duration_s);
  std::printf("  FAPs used %zu\n", s.faps.size());
  for (const FapRange& r : s.faps) {
    const FapInfo& info = fap_info(r.fap);
    std::printf("    %2d %-22s %-5s %6lld frames  [%g, %g]\n", r.fap,
                std::string(info.name).c_str(), std::string(to_string(info.unit)).c_str(),
                static_cast<long long>(r.frames), static_cast<double>(r.min),
                static_cast<double>(r.max));
  }
  for (const std::string& w : f.report.warnings) std::printf("  note: %s\n", w.c_str());
}

void add_info(CLI::App& app, std::vector<Verb>& verbs) {
  auto* cmd = app.add_subcommand(
      "info", "Summarise .fap files: header, frames, FAPs used and their ranges");
  struct Args {
    pipeline::InfoOptions o;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("files", a->o.inputs, ".fap files, or folders of them")->required();
  cmd->add_flag("--json", a->json, "print a machine-readable JSON summary");
  add_read_flags(cmd, a->o.read);
  verbs.push_back({cmd, [a] {
                     const pipeline::InfoSummary s = pipeline::run_info(a->o);
                     if (!a->json) {
                       for (const pipeline::FileInfo& f : s.files) print_summary(f);
                       return 0;
                     }
                     nlohmann::ordered_json all = nlohmann::ordered_json::array();
                     for (const pipeline::FileInfo& f : s.files) all.push_back(summary_json(f));
                     std::cout << (s.files.size() == 1 ? all[0] : all).dump(2) << "\n";
                     return 0;
                   }});
}

void add_validate(CLI::App& app, std::vector<Verb>& verbs) {
  auto* cmd = app.add_subcommand(
      "validate",
      "Check .fap files strictly: value ranges, frame numbering, header (exit 1 on problems)");
  auto o = std::make_shared<pipeline::ValidateOptions>();
  cmd->add_option("files", o->inputs, ".fap files, or folders of them")->required();
  add_read_flags(cmd, o->read);
  verbs.push_back({cmd, [o] {
                     const pipeline::ValidateSummary s = pipeline::run_validate(*o);
                     for (const pipeline::FileValidation& f : s.files) {
                       for (const ValidationIssue& i : f.issues) {
                         std::printf("%s: ", f.file.c_str());
                         if (i.frame >= 0)
                           std::printf("frame %lld: ", static_cast<long long>(i.frame));
                         std::printf("%s\n", i.message.c_str());
                       }
                       if (f.issues.empty())
                         std::printf("%s: ok (%zu frames)\n", f.file.c_str(), f.frames);
                     }
                     return s.problems ? 1 : 0;
                   }});
}

// The line that reports one conversion.
std::string conversion_line(const pipeline::Conversion& c) {
  std::string line = c.input + " -> " + c.output + " (" + std::to_string(c.frames) + " frames";
  if (c.rounded)
    line += ", " + std::to_string(c.rounded) + " FAP value" + (c.rounded == 1 ? "" : "s") +
            " rounded to " + (c.rounded == 1 ? "an integer" : "integers");
  return line + ")";
}

// What convert's flags fill: the options and the files (inputs, then the output).
struct ConvertArgs {
  pipeline::ConvertOptions o;
  std::vector<std::string> files;
};

void add_convert(CLI::App& app, std::vector<Verb>& verbs) {
  auto* cmd = app.add_subcommand(
      "convert",
      "Convert a FAP stream between .fap, .csv and .json (.fap -> .fap normalises to 2.1), to "
      "ARKit weights and from ARKit captures, and from and to OpenFace action units");
  auto a = std::make_shared<ConvertArgs>();
  cmd->add_flag("--arkit", a->o.arkit, "write ARKit-52 blendshape weights (CSV) instead of FAPs");
  cmd->add_flag("--from-au", a->o.from_au,
                "read OpenFace action-unit intensities (CSV with AU01_r ...) and write FAPs");
  cmd->add_flag("--to-au", a->o.to_au,
                "write the FAPs as action-unit intensities (CSV, OpenFace's AU columns)");
  cmd->add_option("--face-id", a->o.face_id, "with --from-au: the face (files with several)")
      ->check(within(0, 2147483647));
  cmd->add_flag("--from-arkit", a->o.from_arkit,
                "read a blendshape capture (Live Link Face CSV, MediaPipe JSON or CSV) and write "
                "FAPs: the ARKit shapes, head and eye angles");
  cmd->add_option(
         "--fps", a->o.fps,
         "with --from-arkit: output frame rate (default: the capture's timecodes, else 30)")
      ->check(within(0.01, 1000));
  cmd->add_option("files", a->files,
                  "INPUT OUTPUT (.fap, .csv or .json); with -o, every argument is an input "
                  "(files, or folders of them)")
      ->required();
  cmd->add_option("-o,--output-dir", a->o.output_dir,
                  "write one output per input into this folder");
  cmd->add_option("--to", a->o.to, "with -o: the outputs' format")
      ->check(CLI::IsMember({"fap", "csv", "json"}))
      ->capture_default_str();
  cmd->add_option("-j,--jobs", a->o.jobs, "with -o: inputs converted at once")
      ->check(within(1, 256))
      ->capture_default_str();
  add_read_flags(cmd, a->o.read);
  verbs.push_back({cmd, [a] {
                     pipeline::ConvertOptions o = a->o;
                     o.inputs = a->files;
                     // `-o out.csv` reads as a file but names a folder: refused, not made.
                     if (const std::string ext =
                             std::filesystem::path(o.output_dir).extension().string();
                         !std::filesystem::is_directory(o.output_dir) &&
                         (ext == ".fap" || ext == ".csv" || ext == ".json"))
                       throw Error(
                           "-o names the folder that takes one output per input; to "
                           "convert one file, give both: fapkit convert INPUT " +
                               o.output_dir,
                           o.output_dir);
                     if (o.output_dir.empty()) {
                       if (a->files.size() != 2)
                         throw Error("give an input and an output, or inputs and -o DIR (" +
                                     std::to_string(a->files.size()) + " arguments given)");
                       o.inputs = {a->files[0]};
                       o.output = a->files[1];
                     }
                     const pipeline::ConvertSummary s = pipeline::run_convert(o);
                     for (const pipeline::Conversion& c : s.files) {
                       print_warnings(c.output, c.warnings);
                       for (const std::string& n : c.notes)
                         std::printf("%s: %s\n", printable(c.input).c_str(), printable(n).c_str());
                       if (c.error.empty())
                         std::printf("%s\n", conversion_line(c).c_str());
                       else
                         std::fprintf(stderr, "fapkit convert: error: %s\n", c.error.c_str());
                     }
                     if (!o.output_dir.empty())
                       std::printf("converted %zu of %zu files -> %s\n", s.files.size() - s.failed,
                                   s.files.size(), o.output_dir.c_str());
                     return s.failed ? 2 : 0;
                   }});
}

}  // namespace

CLI::Validator within(double lo, double hi, bool above_lo) {
  char range[64];
  std::snprintf(range, sizeof range, "in %s%g, %g]", above_lo ? "(" : "[", lo, hi);
  return CLI::Validator([=](const std::string& s) { return number_problem(s, lo, hi, above_lo); },
                        range);
}

void parse_size(const std::string& s, const char* option, int lo, int hi, int& width, int& height) {
  char x = 0;
  int used = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%n", &width, &x, &height, &used) != 3 || x != 'x' ||
      used != static_cast<int>(s.size()) || width < lo || height < lo || width > hi || height > hi)
    throw Error(std::string(option) + " must be WIDTHxHEIGHT, each " + std::to_string(lo) + ".." +
                std::to_string(hi) + " (got '" + s + "')");
}

void print_warnings(const std::string& path, const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings)
    std::fprintf(stderr, "warning: %s: %s\n", printable(path).c_str(), printable(w).c_str());
}

void add_fap_verbs(CLI::App& app, std::vector<Verb>& verbs) {
  add_info(app, verbs);
  add_validate(app, verbs);
  add_convert(app, verbs);
}

}  // namespace fapkit::cli
