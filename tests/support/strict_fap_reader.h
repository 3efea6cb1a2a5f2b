// A `.fap` reader as strict as the players that read fapkit's output: Greta's C++ player
// scans the header with fscanf("%f %s %d %d") and every mask bit, frame number and FAP
// value with "%d" (Xface's reader is as strict). A file it reads wrong — a float value,
// an empty name, a fractional fps — desynchronises it; tests check every .fap fapkit
// writes with it.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "fapkit/fap/fap_io.h"

namespace fapkit::test {

struct StrictFap {
  std::string error;  // empty when the file read cleanly
  float version = 0;
  std::string name;
  int fps = 0;
  int declared_frames = 0;
  std::vector<std::array<int, 68>> values;  // per frame, 0 where not masked (FAPs 1, 2: first field)
};

inline StrictFap read_fap_strictly(const std::filesystem::path& path) {
  StrictFap r;
  FILE* f = std::fopen(path.c_str(), "r");
  if (!f) {
    r.error = "cannot open";
    return r;
  }
  char name[4096];
  if (std::fscanf(f, "%f %4095s %d %d", &r.version, name, &r.fps, &r.declared_frames) != 4) {
    r.error = "header does not scan as '%f %s %d %d'";
  } else {
    r.name = name;
    // What a fractional fps or a missing name leaves behind: the header's rest.
    int c = std::fgetc(f);
    while (c == ' ' || c == '\t' || c == '\r') c = std::fgetc(f);
    if (c != '\n') r.error = "header has more than '%f %s %d %d' on its line";
  }
  for (int frame = 0; r.error.empty() && frame < r.declared_frames; ++frame) {
    std::array<int, 68> mask{}, values{};
    for (int& bit : mask) {
      if (std::fscanf(f, "%d", &bit) != 1 || (bit != 0 && bit != 1)) {
        r.error = "frame " + std::to_string(frame) + ": mask bit does not scan as %d 0/1";
        break;
      }
    }
    int number = 0;
    if (r.error.empty() && std::fscanf(f, "%d", &number) != 1)
      r.error = "frame " + std::to_string(frame) + ": frame number does not scan as %d";
    if (const int next = std::fgetc(f); r.error.empty() && next != ' ' && next != '\n' && next != '\r')
      r.error = "frame " + std::to_string(frame) + ": frame number is not an integer";
    else
      std::ungetc(next, f);
    for (int i = 0; r.error.empty() && i < 68; ++i) {
      if (!mask[i]) continue;
      const int fields = i == 0 ? 4 : i == 1 ? 6 : 1;
      for (int k = 0; k < fields && r.error.empty(); ++k) {
        int v = 0;
        if (std::fscanf(f, "%d", &v) != 1) r.error = "frame " + std::to_string(frame) + ": FAP " +
                                                     std::to_string(i + 1) + " does not scan as %d";
        if (k == 0) values[i] = v;
      }
      // "%d" stops at a '.' or an 'e': the next scan would start inside the number.
      const int next = std::fgetc(f);
      if (r.error.empty() && next != ' ' && next != '\n' && next != '\r' && next != EOF)
        r.error = "frame " + std::to_string(frame) + ": FAP " + std::to_string(i + 1) + " is not an integer";
      if (next != EOF) std::ungetc(next, f);
    }
    if (r.error.empty()) r.values.push_back(values);
  }
  if (r.error.empty()) {
    int extra = 0;
    if (std::fscanf(f, "%d", &extra) == 1) r.error = "more frames than the header declares";
  }
  std::fclose(f);
  return r;
}

// The strict reader reads `path` cleanly and gets what fapkit's own reader gets.
inline void expect_players_read(const std::filesystem::path& path) {
  SCOPED_TRACE(path.string());
  const StrictFap strict = read_fap_strictly(path);
  ASSERT_EQ(strict.error, "") << "a strict integer reader misreads it";
  const FapStream s = read_fap_file(path);
  EXPECT_EQ(strict.name, s.name);
  EXPECT_EQ(strict.fps, s.fps);
  ASSERT_EQ(strict.values.size(), s.frames.size());
  for (std::size_t f = 0; f < s.frames.size(); ++f)
    for (int fap = 3; fap <= kNumFaps; ++fap)
      if (s.frames[f].has(fap)) ASSERT_EQ(strict.values[f][fap - 1], s.frames[f].get(fap)) << "frame " << f << " FAP " << fap;
}

}  // namespace fapkit::test
