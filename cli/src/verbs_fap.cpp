// fapkit info | validate | convert — FAP files.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli.h"
#include "fapkit/converters/arkit.h"
#include "fapkit/converters/fap_table_io.h"
#include "fapkit/fap/error.h"
#include "fapkit/fap/fap_io.h"
#include "fapkit/fap/file_io.h"
#include "fapkit/fap/summary.h"
#include "fapkit/fap/validate.h"

namespace fapkit::cli {
namespace {

struct ReadFlags {
  bool x20 = false;
  bool strict = false;
  void add(CLI::App* app) {
    app->add_flag("--x20", x20, "divide values by 20 (one 2.0 writer stores 20x the FAP values)");
    app->add_flag("--strict", strict,
                  "refuse stray lines (neither header, mask nor values) instead of skipping them");
  }
  FapReadOptions options() const { return {x20, strict}; }
};

nlohmann::ordered_json summary_json(const std::string& file, const FapSummary& s,
                                    const FapReadReport& r) {
  nlohmann::ordered_json j;
  j["file"] = file;
  j["version"] = s.version;
  j["name"] = s.name;
  j["fps"] = s.fps;
  j["frames"] = s.frames;
  j["duration_s"] = s.duration_s;
  j["numbering"] = std::string(to_string(s.numbering));
  j["has_header"] = r.had_header;
  auto& faps = j["faps"] = nlohmann::ordered_json::array();
  for (const FapRange& f : s.faps)
    faps.push_back({{"fap", f.fap},
                    {"name", std::string(fap_info(f.fap).name)},
                    {"unit", std::string(to_string(fap_info(f.fap).unit))},
                    {"frames", f.frames},
                    {"min", f.min},
                    {"max", f.max}});
  j["warnings"] = r.warnings;
  return j;
}

void print_summary(const std::string& file, const FapSummary& s, const FapReadReport& r) {
  std::printf("%s\n", file.c_str());
  std::printf("  version   %s\n", s.version.empty() ? "(no header)" : s.version.c_str());
  std::printf("  name      %s\n", s.name.c_str());
  std::printf("  fps       %g\n", s.fps);
  std::printf("  frames    %lld (%s numbering)\n", static_cast<long long>(s.frames),
              std::string(to_string(s.numbering)).c_str());
  std::printf("  duration  %.3f s\n", s.duration_s);
  std::printf("  FAPs used %zu\n", s.faps.size());
  for (const FapRange& f : s.faps) {
    const FapInfo& info = fap_info(f.fap);
    std::printf("    %2d %-22s %-5s %6lld frames  [%g, %g]\n", f.fap,
                std::string(info.name).c_str(), std::string(to_string(info.unit)).c_str(),
                static_cast<long long>(f.frames), static_cast<double>(f.min),
                static_cast<double>(f.max));
  }
  for (const std::string& w : r.warnings) std::printf("  note: %s\n", w.c_str());
}

}  // namespace

void write_fap_output(const std::string& path, const FapStream& stream) {
  write_fap_any(path, stream);
  if (std::filesystem::path(path).extension() == ".fap")
    for (const std::string& w : fap_write_warnings(stream))
      std::fprintf(stderr, "warning: %s: %s\n", path.c_str(), w.c_str());
}

void add_fap_verbs(CLI::App& app, std::vector<Verb>& verbs) {
  {
    auto* cmd = app.add_subcommand(
        "info", "Summarise .fap files: header, frames, FAPs used and their ranges");
    static std::vector<std::string> files;
    static bool json = false;
    static ReadFlags flags;
    cmd->add_option("files", files, ".fap files")->required();
    cmd->add_flag("--json", json, "print a machine-readable JSON summary");
    flags.add(cmd);
    verbs.push_back({cmd, [] {
                       nlohmann::ordered_json all = nlohmann::ordered_json::array();
                       for (const std::string& file : files) {
                         FapReadReport report;
                         const FapStream s = read_fap_file(file, flags.options(), &report);
                         const FapSummary summary = summarize(s, report);
                         if (json) {
                           all.push_back(summary_json(file, summary, report));
                         } else {
                           print_summary(file, summary, report);
                         }
                       }
                       if (json) std::cout << (files.size() == 1 ? all[0] : all).dump(2) << "\n";
                       return 0;
                     }});
  }
  {
    auto* cmd = app.add_subcommand(
        "validate",
        "Check .fap files strictly: value ranges, frame numbering, header (exit 1 on problems)");
    static std::vector<std::string> files;
    static ReadFlags flags;
    cmd->add_option("files", files, ".fap files")->required();
    flags.add(cmd);
    verbs.push_back({cmd, [] {
                       int problems = 0;
                       for (const std::string& file : files) {
                         FapReadReport report;
                         const FapStream s = read_fap_file(file, flags.options(), &report);
                         const auto issues = validate(s, &report);
                         for (const ValidationIssue& i : issues) {
                           std::printf("%s: ", file.c_str());
                           if (i.frame >= 0)
                             std::printf("frame %lld: ", static_cast<long long>(i.frame));
                           std::printf("%s\n", i.message.c_str());
                         }
                         if (issues.empty())
                           std::printf("%s: ok (%zu frames)\n", file.c_str(), s.frames.size());
                         problems += static_cast<int>(issues.size());
                       }
                       return problems ? 1 : 0;
                     }});
  }
  {
    auto* cmd = app.add_subcommand(
        "convert",
        "Convert a FAP stream between .fap, .csv and .json (.fap -> .fap normalises to 2.1)");
    static std::string in, out;
    static ReadFlags flags;
    static bool arkit = false;
    cmd->add_flag("--arkit", arkit, "write ARKit-52 blendshape weights (CSV) instead of FAPs");
    cmd->add_option("input", in, "input .fap, .csv or .json")->required();
    cmd->add_option("output", out, "output .fap, .csv or .json")->required();
    flags.add(cmd);
    verbs.push_back(
        {cmd, [] {
           FapStream s = read_fap_any(in, flags.options());
           if (s.name.empty())
             s.name = std::filesystem::path(in).stem().string();  // headerless input
           if (arkit) {
             if (std::filesystem::path(out).extension() != ".csv")
               throw Error("--arkit writes CSV: give an output ending in .csv", out);
             write_file_atomic(out, write_arkit_csv(s));
             std::printf("%s -> %s (%zu frames)\n", in.c_str(), out.c_str(), s.frames.size());
             return 0;
           }
           write_fap_output(out, s);
           const std::int64_t rounded =
               std::filesystem::path(out).extension() == ".fap" ? fap_values_rounded(s) : 0;
           std::printf("%s -> %s (%zu frames", in.c_str(), out.c_str(), s.frames.size());
           if (rounded)
             std::printf(", %lld FAP value%s rounded to %s", static_cast<long long>(rounded),
                         rounded == 1 ? "" : "s", rounded == 1 ? "an integer" : "integers");
           std::printf(")\n");
           return 0;
         }});
  }
}

}  // namespace fapkit::cli
