// fapkit info | validate | convert — FAP files.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "cli.h"
#include "fapkit/converters/arkit.h"
#include "fapkit/converters/fap_table_io.h"
#include "fapkit/fap/error.h"
#include "fapkit/fap/fap_io.h"
#include "fapkit/fap/file_io.h"
#include "fapkit/fap/parallel.h"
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

// The files named, a folder standing for its files with one of `extensions` (sorted).
std::vector<std::string> expand_inputs(const std::vector<std::string>& args,
                                       const std::vector<std::string>& extensions) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  for (const std::string& a : args) {
    std::error_code ec;
    if (!fs::is_directory(a, ec)) {
      out.push_back(a);
      continue;
    }
    std::vector<std::string> inside;
    for (const auto& e : fs::directory_iterator(a, ec))
      if (e.is_regular_file() && std::find(extensions.begin(), extensions.end(),
                                           e.path().extension().string()) != extensions.end())
        inside.push_back(e.path().string());
    if (inside.empty()) throw Error("the folder holds no " + extensions[0] + " file", a);
    std::sort(inside.begin(), inside.end());
    out.insert(out.end(), inside.begin(), inside.end());
  }
  return out;
}

// One conversion; returns the line that reports it.
std::string convert_one(const std::string& in, const std::string& out, const ReadFlags& flags,
                        bool arkit) {
  FapStream s = read_fap_any(in, flags.options());
  if (s.name.empty()) s.name = std::filesystem::path(in).stem().string();  // headerless input
  char line[64];
  std::snprintf(line, sizeof line, " (%zu frames", s.frames.size());
  std::string report = in + " -> " + out + line;
  if (arkit) {
    if (std::filesystem::path(out).extension() != ".csv")
      throw Error("--arkit writes CSV: give an output ending in .csv", out);
    write_file_atomic(out, write_arkit_csv(s));
    return report + ")";
  }
  write_fap_output(out, s);
  const std::int64_t rounded =
      std::filesystem::path(out).extension() == ".fap" ? fap_values_rounded(s) : 0;
  if (rounded)
    report += ", " + std::to_string(rounded) + " FAP value" + (rounded == 1 ? "" : "s") +
              " rounded to " + (rounded == 1 ? "an integer" : "integers");
  return report + ")";
}

// Many inputs into one folder, `jobs` at a time: every input converted that can be (a bad
// one is reported, and leaves nothing), in the input order; 2 when any failed.
int convert_many(const std::vector<std::string>& inputs, const std::string& dir,
                 const std::string& to, const ReadFlags& flags, bool arkit, int jobs) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw Error("cannot create the output folder", dir);
  std::vector<std::string> outputs;
  std::map<std::string, std::string> taken;  // output → the input that writes it
  for (const std::string& in : inputs) {
    outputs.push_back((fs::path(dir) / (fs::path(in).stem().string() + "." + to)).string());
    if (const auto [it, fresh] = taken.emplace(outputs.back(), in); !fresh)
      throw Error("'" + it->second + "' and '" + in + "' would both write " + outputs.back() +
                  ": give inputs with different names");
  }
  std::vector<std::string> reports(inputs.size());
  std::vector<char> failed(inputs.size(), 0);
  parallel_for(
      static_cast<int>(inputs.size()),
      [&](int b, int e, int) {
        for (int i = b; i < e; ++i) {
          try {
            reports[i] = convert_one(inputs[i], outputs[i], flags, arkit);
          } catch (const std::exception& x) {
            reports[i] = "fapkit convert: error: " + std::string(x.what());
            failed[i] = 1;
          }
        }
      },
      1, jobs);
  int bad = 0;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    std::fprintf(failed[i] ? stderr : stdout, "%s\n", reports[i].c_str());
    bad += failed[i];
  }
  std::printf("converted %zu of %zu files -> %s\n", inputs.size() - bad, inputs.size(),
              dir.c_str());
  return bad ? 2 : 0;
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
    cmd->add_option("files", files, ".fap files, or folders of them")->required();
    cmd->add_flag("--json", json, "print a machine-readable JSON summary");
    flags.add(cmd);
    verbs.push_back({cmd, [] {
                       nlohmann::ordered_json all = nlohmann::ordered_json::array();
                       const auto inputs = expand_inputs(files, {".fap"});
                       for (const std::string& file : inputs) {
                         FapReadReport report;
                         const FapStream s = read_fap_file(file, flags.options(), &report);
                         const FapSummary summary = summarize(s, report);
                         if (json) {
                           all.push_back(summary_json(file, summary, report));
                         } else {
                           print_summary(file, summary, report);
                         }
                       }
                       if (json) std::cout << (inputs.size() == 1 ? all[0] : all).dump(2) << "\n";
                       return 0;
                     }});
  }
  {
    auto* cmd = app.add_subcommand(
        "validate",
        "Check .fap files strictly: value ranges, frame numbering, header (exit 1 on problems)");
    static std::vector<std::string> files;
    static ReadFlags flags;
    cmd->add_option("files", files, ".fap files, or folders of them")->required();
    flags.add(cmd);
    verbs.push_back({cmd, [] {
                       int problems = 0;
                       for (const std::string& file : expand_inputs(files, {".fap"})) {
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
    static std::vector<std::string> args;
    static std::string dir, to = "fap";
    static int jobs = 1;
    static ReadFlags flags;
    static bool arkit = false;
    cmd->add_flag("--arkit", arkit, "write ARKit-52 blendshape weights (CSV) instead of FAPs");
    cmd->add_option("files", args,
                    "INPUT OUTPUT (.fap, .csv or .json); with -o, every argument is an input "
                    "(files, or folders of them)")
        ->required();
    cmd->add_option("-o,--output-dir", dir, "write one output per input into this folder");
    cmd->add_option("--to", to, "with -o: the outputs' format")
        ->check(CLI::IsMember({"fap", "csv", "json"}))
        ->capture_default_str();
    cmd->add_option("-j,--jobs", jobs, "with -o: inputs converted at once")
        ->check(CLI::Range(1, 256))
        ->capture_default_str();
    flags.add(cmd);
    verbs.push_back({cmd, [] {
                       if (!dir.empty()) {
                         if (arkit && to != "csv") throw Error("--arkit writes CSV: add --to csv");
                         return convert_many(expand_inputs(args, {".fap", ".csv", ".json"}), dir,
                                             to, flags, arkit, jobs);
                       }
                       if (args.size() != 2)
                         throw Error("give an input and an output, or inputs and -o DIR (" +
                                     std::to_string(args.size()) + " arguments given)");
                       std::printf("%s\n", convert_one(args[0], args[1], flags, arkit).c_str());
                       return 0;
                     }});
  }
}

}  // namespace fapkit::cli
