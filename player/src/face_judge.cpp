#include "fapkit/player/face_judge.h"

#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fapkit/base/error.h"

extern char** environ;

namespace fapkit {
namespace fs = std::filesystem;

namespace {

fs::path judge_script() {
  if (const char* s = std::getenv("FAPKIT_FACE_JUDGE"); s && *s) return s;
  return fs::path(FAPKIT_SOURCE_DIR) / "scripts" / "judge" / "face-judge.cjs";
}

// Runs argv (argv[0] looked up on PATH), stdout captured, stderr to `err`; the exit code,
// −1 when it could not start or was killed.
int run(const std::vector<std::string>& argv, std::string& out, std::string& err) {
  int out_pipe[2], err_pipe[2];
  if (::pipe(out_pipe) != 0) return -1;
  if (::pipe(err_pipe) != 0) {
    ::close(out_pipe[0]), ::close(out_pipe[1]);
    return -1;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], 2);
  for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]})
    posix_spawn_file_actions_addclose(&actions, fd);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = ::posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(out_pipe[1]), ::close(err_pipe[1]);
  if (spawned == 0) {
    // Both pipes read as they fill: a child that writes much to stderr (tfjs's warnings)
    // would block on it while we waited for stdout's end.
    pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
    std::string* sink[2] = {&out, &err};
    char buf[8192];
    for (int open = 2; open > 0;) {
      if (::poll(fds, 2, -1) < 0) break;
      for (int i = 0; i < 2; ++i) {
        if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
        const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
        if (n > 0) {
          sink[i]->append(buf, static_cast<std::size_t>(n));
        } else {
          fds[i].fd = -1;  // its end: poll ignores it from now on
          --open;
        }
      }
    }
  }
  ::close(out_pipe[0]), ::close(err_pipe[0]);
  if (spawned != 0) return -1;
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

std::string face_judge_missing() {
  const fs::path script = judge_script();
  if (!fs::exists(script)) return "the judge's script " + script.string() + " is absent";
  std::string out, err;
  if (run({"node", "--version"}, out, err) != 0) return "node is not installed";
  // Where face-judge.cjs looks: the source tree's build/node, then NODE_PATH.
  std::vector<fs::path> roots = {script.parent_path().parent_path().parent_path() / "build" /
                                 "node" / "node_modules"};
  if (const char* p = std::getenv("NODE_PATH")) {
    std::istringstream paths(p);
    for (std::string r; std::getline(paths, r, ':');)
      if (!r.empty()) roots.push_back(r);
  }
  for (const fs::path& r : roots)
    if (fs::exists(r / "@vladmandic" / "face-api")) return "";
  return "face-api is not installed (scripts/install-deps.sh puts it in build/node)";
}

std::vector<FaceJudgement> judge_faces(const std::vector<fs::path>& images) {
  if (images.empty()) return {};
  std::vector<std::string> argv = {"node", judge_script().string()};
  for (const fs::path& f : images) argv.push_back(f.string());
  std::string out, err;
  const int rc = run(argv, out, err);
  if (rc != 0)
    throw Failure("the face judge (" + judge_script().string() + ") exited " + std::to_string(rc) +
                  ": " + printable(err, 400));
  std::vector<FaceJudgement> judged;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty()) continue;
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.contains("found"))
      throw Failure("the face judge wrote a line that is not its JSON: " + printable(line, 200));
    FaceJudgement f;
    f.found = j.at("found").get<bool>();
    if (j.contains("expressions"))
      for (const auto& [cls, p] : j.at("expressions").items()) f.expressions[cls] = p.get<double>();
    judged.push_back(std::move(f));
  }
  if (judged.size() != images.size())
    throw Failure("the face judge answered " + std::to_string(judged.size()) + " of " +
                  std::to_string(images.size()) + " images");
  return judged;
}

std::string face_api_class(const std::string& expression) {
  static const std::map<std::string, std::string> kClass = {
      {"anger", "angry"}, {"disgust", "disgusted"}, {"fear", "fearful"},
      {"joy", "happy"},   {"sadness", "sad"},       {"surprise", "surprised"}};
  const auto it = kClass.find(expression);
  return it == kClass.end() ? "" : it->second;
}

ExpressionVerdict expression_verdict(const std::string& expression,
                                     const std::vector<FaceJudgement>& judgements) {
  ExpressionVerdict v;
  v.expected = face_api_class(expression);
  v.judged = static_cast<int>(judgements.size());
  for (const FaceJudgement& j : judgements) v.found += j.found;
  for (const FaceJudgement& j : judgements)
    if (j.found)
      for (const auto& [cls, p] : j.expressions) v.mean[cls] += p / v.found;
  for (const auto& [cls, p] : v.mean)
    if (v.read.empty() || p > v.p_read) v.read = cls, v.p_read = p;
  if (const auto it = v.mean.find(v.expected); it != v.mean.end()) v.p_expected = it->second;
  return v;
}

std::vector<int> apex_frames(const FapStream& stream, double share) {
  std::vector<double> m;
  for (const FapFrame& f : stream.frames) {
    double top = 0;
    for (int fap = 3; fap <= kNumFaps; ++fap)
      if (f.has(fap) && (fap <= 22 || (fap >= 31 && fap <= 47) || fap >= 51))
        top = std::max(top, std::abs(double(f.get(fap))));
    m.push_back(top);
  }
  const double top = m.empty() ? 0 : *std::max_element(m.begin(), m.end());
  std::vector<int> apex;
  for (int i = 0; i < static_cast<int>(m.size()); ++i)
    if (top > 0 && m[i] >= share * top) apex.push_back(i);
  return apex;
}

}  // namespace fapkit
