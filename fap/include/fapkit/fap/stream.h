// FAP frames and streams: the value types everything else passes around.
#pragma once

#include <array>
#include <bitset>
#include <cstdint>
#include <string>
#include <vector>

#include "fapkit/fap/tables.h"

namespace fapkit {

// FAP 1: viseme_select1, viseme_select2 (0..14), viseme_blend (0..63), viseme_def (bit).
struct Viseme {
  int select1 = 0, select2 = 0, blend = 0, def = 0;
  bool operator==(const Viseme&) const = default;
};

// FAP 2: expression_select1/2 (0..6 = neutral, joy, sadness, anger, fear, disgust,
// surprise), intensity1/2 (0..63), init_face, expression_def.
struct Expression {
  int select1 = 0, intensity1 = 0, select2 = 0, intensity2 = 0, init_face = 0, def = 0;
  bool operator==(const Expression&) const = default;
};

// Bit (n - 1) is FAP n.
using FapMask = std::bitset<kNumFaps>;

struct FapFrame {
  std::int64_t number = 0;  // the frame number as written in the file (index, or ms)
  FapMask mask;             // which FAPs this frame carries
  // values[n - 1] is FAP n in its own unit; 0 where not masked; unused for FAPs 1, 2.
  std::array<float, kNumFaps> values{};
  Viseme viseme;            // meaningful when FAP 1 is masked
  Expression expression;    // meaningful when FAP 2 is masked

  bool has(int fap) const { return mask.test(fap - 1); }
  float get(int fap) const { return values[fap - 1]; }
  void set(int fap, float value) {
    mask.set(fap - 1);
    values[fap - 1] = value;
  }
  void clear(int fap) {
    mask.reset(fap - 1);
    values[fap - 1] = 0;
  }
  bool operator==(const FapFrame&) const = default;
};

struct FapStream {
  std::string name;
  double fps = 25;
  std::vector<FapFrame> frames;

  double duration_s() const { return fps > 0 ? static_cast<double>(frames.size()) / fps : 0; }
  // Union of all frames' masks.
  FapMask used() const;
  bool operator==(const FapStream&) const = default;
};

}  // namespace fapkit
