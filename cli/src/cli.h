// Shared plumbing of the fapkit command line: each verb registers a subcommand whose flags
// fill an options object the verb owns (fapkit/pipeline/), and a run function that makes
// the one pipeline call and prints its summary; main() parses, runs the chosen verb and
// turns errors into exit codes (0 ok, 1 failure or problems found, 2 bad input or usage).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "fapkit/pipeline/options.h"

namespace fapkit::cli {

struct Verb {
  CLI::App* app = nullptr;
  std::function<int()> run;
  // The run's outputs go into place together when it succeeds, or none do
  // (fapkit/base/output_plan.h). False for the verbs that read what they write (demo, synth):
  // they clean up after themselves.
  bool staged = true;
};

// Each verb file defines one of these; main.cpp calls them all.
void add_fap_verbs(CLI::App& app, std::vector<Verb>& verbs);
void add_model_verbs(CLI::App& app, std::vector<Verb>& verbs);
void add_play_verbs(CLI::App& app, std::vector<Verb>& verbs);
void add_analysis_verbs(CLI::App& app, std::vector<Verb>& verbs);
void add_synthesis_verbs(CLI::App& app, std::vector<Verb>& verbs);
void add_export_verbs(CLI::App& app, std::vector<Verb>& verbs);
void add_demo_verbs(CLI::App& app, std::vector<Verb>& verbs);
void add_import_verbs(CLI::App& app, std::vector<Verb>& verbs);

// --model and --fdp-map.
void add_model_flags(CLI::App* app, pipeline::ModelSpec& spec);

// A number option's check: finite, within [lo, hi] (above lo, not at it, with `above_lo`).
// CLI::Range lets NaN through and prints its bounds as long decimals; this says
// "--fps: expected a number above 0 and at most 1000, found nan".
CLI::Validator within(double lo, double hi, bool above_lo = false);

// "WIDTHxHEIGHT", all of it, each side within [lo, hi]; else fapkit::Error naming `option`
// ("512x512junk", "0x0" and "-5x5" are refused, not read as 512x512 or the default).
void parse_size(const std::string& s, const char* option, int lo, int hi, int& width, int& height);

// play's and export's inputs: -o OUTPUT with --fap, --anim or one stream named alone (it
// becomes `fap`), or streams with --output-dir DIR. Throws fapkit::Error saying which.
void take_stream_inputs(std::vector<std::string>& inputs, std::string& fap, const std::string& anim,
                        const std::string& output, const std::string& output_dir);

// Prints "warning: <path>: <w>" on stderr for each of `warnings`.
void print_warnings(const std::string& path, const std::vector<std::string>& warnings);

}  // namespace fapkit::cli
