// One run's outputs, written as a whole or not at all.
//
// While an OutputPlan is active, every file fapkit writes (write_file_atomic, the video
// and frame-folder sinks) goes to a temporary name beside its place (temp_path_beside)
// and is moved into place only by commit(), after the run has succeeded. A run that fails
// — an error, a full disk, an exception — leaves nothing: the plan's destructor removes
// every staged file and every folder the run made, and files that were there before stay
// as they were. commit() also refuses to move an output onto a file the run read
// (read_file and the frame sources note what they read), so no input is ever replaced,
// whatever path spelling names it.
//
// The command line makes one plan per verb run (cli/src/main.cpp). Without a plan (the
// library called directly, the demo, which reads what it writes) writes go into place at
// once, each one atomically.
#pragma once

#include <filesystem>
#include <memory>
#include <string_view>

namespace fapkit {

class OutputPlan {
 public:
  OutputPlan();   // becomes the process's active plan; throws if one already is
  ~OutputPlan();  // without commit(): removes what the run staged and the folders it made
  OutputPlan(const OutputPlan&) = delete;
  OutputPlan& operator=(const OutputPlan&) = delete;

  // Moves every staged output into place, in the order written. Throws fapkit::Error (and
  // moves nothing) when an output is a file the run read or two outputs share a path.
  void commit();

  struct State;

 private:
  std::unique_ptr<State> state_;
};

// Where a writer's finished temporary `tmp` goes: renamed onto `final` now, or recorded
// for the active plan's commit. A folder replaces a folder of the same name. Throws
// fapkit::Failure when the rename fails.
void move_into_place(const std::filesystem::path& tmp, const std::filesystem::path& final);

// Creates `dir` and its missing parents. The active plan removes, on failure, the
// folders this made. Throws fapkit::Error when it cannot (a read-only place, a file on the way).
void make_output_folder(const std::filesystem::path& dir);

// A file the run reads: the active plan refuses to move an output onto it.
void note_input(const std::filesystem::path& path);

// Before any work: `path` can be written as a file — its folder exists and it is not a
// folder. Throws fapkit::Error naming `path` and `what` ("--overlay", "the output").
void check_writable(const std::filesystem::path& path, std::string_view what = "the output");

}  // namespace fapkit
