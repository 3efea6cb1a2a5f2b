// Shared plumbing of the fapkit command line: each verb registers a subcommand and a
// run function; main() parses, runs the chosen verb and turns errors into exit codes
// (0 ok, 1 failure or problems found, 2 bad input or usage).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "fapkit/fap/stream.h"

namespace fapkit::cli {

struct Verb {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

// Each verb file defines one of these; main.cpp calls them all.
void add_fap_verbs(CLI::App& app, std::vector<Verb>& verbs);
void add_model_verbs(CLI::App& app, std::vector<Verb>& verbs);
void add_play_verbs(CLI::App& app, std::vector<Verb>& verbs);
void add_analysis_verbs(CLI::App& app, std::vector<Verb>& verbs);
void add_synthesis_verbs(CLI::App& app, std::vector<Verb>& verbs);
void add_export_verbs(CLI::App& app, std::vector<Verb>& verbs);
void add_demo_verbs(CLI::App& app, std::vector<Verb>& verbs);

// Writes a FAP stream as .fap, .csv or .json by the path's extension; for .fap, prints
// on stderr what a strict player would misread (a fractional fps).
void write_fap_output(const std::string& path, const FapStream& stream);

}  // namespace fapkit::cli
