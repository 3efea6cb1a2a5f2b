#include "fapkit/base/output_plan.h"

#include <map>
#include <mutex>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "fapkit/base/error.h"

namespace fs = std::filesystem;

namespace fapkit {

struct OutputPlan::State {
  std::mutex mutex;
  std::vector<std::pair<fs::path, fs::path>> staged;  // temporary → place, in order
  std::vector<fs::path> made;                         // folders this run created
  std::set<fs::path> inputs;                          // canonical paths read
};

namespace {

OutputPlan::State* active = nullptr;  // one plan per process (the command line's)

fs::path canonical_or_self(const fs::path& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(p, ec);
  return ec ? fs::absolute(p, ec) : c;
}

void rename_over(const fs::path& tmp, const fs::path& final) {
  std::error_code ec;
  if (fs::is_directory(tmp, ec) && fs::is_directory(final, ec)) fs::remove_all(final, ec);
  ec.clear();
  fs::rename(tmp, final, ec);
  if (ec) throw Failure("cannot move the output into place (" + ec.message() + ")", final.string());
}

}  // namespace

OutputPlan::OutputPlan() : state_(std::make_unique<State>()) {
  if (active) throw Error("an output plan is already active in this process");
  active = state_.get();
}

OutputPlan::~OutputPlan() {
  if (active == state_.get()) active = nullptr;
  std::error_code ec;
  for (const auto& [tmp, final] : state_->staged) fs::remove_all(tmp, ec);
  for (auto it = state_->made.rbegin(); it != state_->made.rend(); ++it) fs::remove_all(*it, ec);
}

void OutputPlan::commit() {
  std::lock_guard lock(state_->mutex);
  std::map<fs::path, fs::path> places;
  for (const auto& [tmp, final] : state_->staged) {
    const fs::path place = canonical_or_self(final);
    if (state_->inputs.count(place))
      throw Error("the output would overwrite an input of this run; choose another output",
                  final.string());
    if (const auto [it, fresh] = places.emplace(place, final); !fresh)
      throw Error("two outputs of this run would be the same file", final.string());
  }
  for (const auto& [tmp, final] : state_->staged) rename_over(tmp, final);
  state_->staged.clear();
  state_->made.clear();
  if (active == state_.get()) active = nullptr;
}

void move_into_place(const fs::path& tmp, const fs::path& final) {
  if (!active) return rename_over(tmp, final);
  // Refused as soon as it is written, before the verb reports success: an output onto a
  // file the run has read (commit() checks again, for inputs read after).
  const fs::path place = canonical_or_self(final);
  std::lock_guard lock(active->mutex);
  if (active->inputs.count(place)) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw Error("the output would overwrite an input of this run; choose another output",
                final.string());
  }
  active->staged.emplace_back(tmp, final);
}

void make_output_folder(const fs::path& dir) {
  std::error_code ec;
  if (dir.empty() || fs::is_directory(dir, ec)) return;
  // The outermost folder missing is the one to remove if the run fails.
  fs::path first = dir;
  for (fs::path p = dir.parent_path(); !p.empty() && !fs::exists(p, ec); p = p.parent_path())
    first = p;
  fs::create_directories(dir, ec);
  // Like a file that cannot be opened for writing, a folder that cannot be made is the
  // path's fault (read-only, not a folder on the way), not the machine's: Error, exit 2.
  if (ec || !fs::is_directory(dir))
    throw Error(
        "cannot create the output folder" + (ec ? " (" + ec.message() + ")" : std::string{}),
        dir.string());
  if (!active) return;
  std::lock_guard lock(active->mutex);
  active->made.push_back(first);
}

void note_input(const fs::path& path) {
  if (!active) return;
  const fs::path c = canonical_or_self(path);
  std::lock_guard lock(active->mutex);
  active->inputs.insert(c);
}

void check_writable(const fs::path& path, std::string_view what) {
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw Error(std::string(what) + " is a folder; name a file", path.string());
  const fs::path dir = path.parent_path();
  if (!dir.empty() && !fs::is_directory(dir, ec))
    throw Error(std::string(what) + ": the folder " + dir.string() + " does not exist",
                path.string());
}

}  // namespace fapkit
