// Runs the fapkit binary the way a user does and captures what it prints.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace fapkit::test {

struct CliResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// `args` is appended to the binary's path as-is (quote paths yourself). With `dir`, run
// there; with `timeout_s`, a run still going after that long is killed (exit 124), so a
// hang fails the test instead of stalling it.
inline CliResult run_fapkit(const std::string& args, const std::string& dir = {},
                            int timeout_s = 0) {
  const std::string command = (dir.empty() ? "" : "cd '" + dir + "' && ") +
                              (timeout_s > 0 ? "timeout " + std::to_string(timeout_s) + " " : "") +
                              std::string(FAPKIT_BINARY) + " " + args + " 2>&1";
  CliResult r;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace fapkit::test
