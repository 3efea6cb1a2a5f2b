#include "fapkit/converters/arkit.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "fapkit/fap/human_range.h"

namespace fapkit {
namespace {

// Eye angles at weight 1, 1e-5 rad: Live Link Face's eye angles against its eyeLook
// weights in a real take, one least-squares slope per direction (in 0.631 rad, out 0.577,
// down 0.611, up 0.416).
constexpr double kIn = 63100, kOut = 57700, kDown = 61100, kUp = 41600;

const UnitTable& unit_table() {
  static const UnitTable t = [] {
    std::vector<std::vector<UnitTerm>> columns;
    for (const ArkitShape& s : arkit_shapes()) columns.push_back(s.terms);
    return UnitTable(columns, 1.0, 0.003, true);
  }();
  return t;
}

}  // namespace

const std::vector<ArkitShape>& arkit_shapes() {
  // FAP directions (../shared/reference/fap_table.tsv): 19/20 close_t_eyelid + is down;
  // 21/22 close_b_eyelid + is up; 23/24 yaw_eyeball + is to the face's left; 25/26
  // pitch_eyeball + is down; 31–36 eyebrows + is up; 37/38 squeeze + is inwards; 3
  // open_jaw + is down; 14 thrust_jaw + is forward; 15 shift_jaw + is to the face's right;
  // 16/17 push lips + is forward; 4/51 upper midlip + is down, 5/52 lower midlip + is up;
  // 8/9, 55/56 upper lip sides + down; 10/11, 57/58 lower lip sides + up; 6/7, 53/54
  // corners stretched + is outwards; 12/13, 59/60 corners raised + is up; 18 depress_chin
  // + is up (the chin boss rises); 39/40 puff + is outwards; 41/42 lift_cheek + is up;
  // 61/62 stretch_nose + is outwards; 63 raise_nose + is up.
  static const std::vector<ArkitShape> shapes = {
      {"eyeBlinkLeft", {{19, 1024}}},
      {"eyeLookDownLeft", {{25, kDown}}},
      {"eyeLookInLeft", {{23, -kIn}}},  // the left eye turns to the face's right
      {"eyeLookOutLeft", {{23, kOut}}},
      {"eyeLookUpLeft", {{25, -kUp}}},
      {"eyeSquintLeft", {{21, 400}}},
      {"eyeWideLeft", {{19, -400}}},
      {"eyeBlinkRight", {{20, 1024}}},
      {"eyeLookDownRight", {{26, kDown}}},
      {"eyeLookInRight", {{24, kIn}}},  // the right eye turns to the face's left
      {"eyeLookOutRight", {{24, -kOut}}},
      {"eyeLookUpRight", {{26, -kUp}}},
      {"eyeSquintRight", {{22, 400}}},
      {"eyeWideRight", {{20, -400}}},
      {"jawForward", {{14, 400}}},
      {"jawLeft", {{15, -200}}},
      {"jawRight", {{15, 200}}},
      {"jawOpen", {{3, 1000}}},
      {"mouthClose", {{4, 100}, {51, 100}, {5, 300}, {52, 300}}},
      {"mouthFunnel",
       {{16, 400}, {17, 400}, {4, -150}, {51, -150}, {5, -150}, {52, -150}, {6, -100},
        {7, -100}, {53, -100}, {54, -100}}},
      {"mouthPucker", {{16, 600}, {17, 600}, {6, -150}, {7, -150}, {53, -150}, {54, -150}}},
      {"mouthLeft", {{53, 200}, {6, 100}, {54, -200}, {7, -100}}},
      {"mouthRight", {{54, 200}, {7, 100}, {53, -200}, {6, -100}}},
      {"mouthSmileLeft", {{59, 300}, {12, 300}, {53, 100}, {6, 100}}},
      {"mouthSmileRight", {{60, 300}, {13, 300}, {54, 100}, {7, 100}}},
      {"mouthFrownLeft", {{59, -250}, {12, -250}}},
      {"mouthFrownRight", {{60, -250}, {13, -250}}},
      {"mouthDimpleLeft", {{6, 150}, {12, 40}}},
      {"mouthDimpleRight", {{7, 150}, {13, 40}}},
      {"mouthStretchLeft", {{53, 250}, {6, 150}, {59, -80}, {12, -40}}},
      {"mouthStretchRight", {{54, 250}, {7, 150}, {60, -80}, {13, -40}}},
      {"mouthRollLower", {{52, 120}, {57, 120}, {58, 120}}},
      {"mouthRollUpper", {{51, 120}, {55, 120}, {56, 120}}},
      {"mouthShrugLower", {{18, 200}, {52, 200}, {5, 150}}},
      {"mouthShrugUpper", {{51, -200}, {4, -100}}},
      {"mouthPressLeft", {{8, 80}, {10, 80}}},
      {"mouthPressRight", {{9, 80}, {11, 80}}},
      {"mouthLowerDownLeft", {{57, -300}, {10, -300}}},
      {"mouthLowerDownRight", {{58, -300}, {11, -300}}},
      {"mouthUpperUpLeft", {{55, -250}, {8, -250}}},
      {"mouthUpperUpRight", {{56, -250}, {9, -250}}},
      {"browDownLeft", {{31, -300}, {33, -300}, {37, 150}}},
      {"browDownRight", {{32, -300}, {34, -300}, {38, 150}}},
      {"browInnerUp", {{31, 400}, {32, 400}}},
      {"browOuterUpLeft", {{35, 300}, {33, 150}}},
      {"browOuterUpRight", {{36, 300}, {34, 150}}},
      {"cheekPuff", {{39, 250}, {40, 250}}},
      {"cheekSquintLeft", {{41, 300}}},
      {"cheekSquintRight", {{42, 300}}},
      {"noseSneerLeft", {{61, 150}, {63, 100}}},
      {"noseSneerRight", {{62, 150}, {63, 100}}},
      {"tongueOut", {{45, 600}}},
  };
  return shapes;
}

int arkit_shape_index(std::string_view name) {
  const auto& shapes = arkit_shapes();
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    const std::string_view s = shapes[i].name;
    if (s.size() != name.size()) continue;
    bool same = true;
    for (std::size_t c = 0; c < s.size() && same; ++c)
      same = std::tolower(static_cast<unsigned char>(s[c])) ==
             std::tolower(static_cast<unsigned char>(name[c]));
    if (same) return static_cast<int>(i);
  }
  return -1;
}

FapFrame arkit_faps(const ArkitWeights& weights, int* bounded) {
  const UnitTable& t = unit_table();
  Eigen::VectorXd x(t.units());
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    const float w = weights[static_cast<std::size_t>(k)];
    x(k) = std::isnan(w) ? 0.0 : std::clamp(static_cast<double>(w), 0.0, 1.0);
  }
  const Eigen::VectorXd v = t.values(x);
  FapFrame frame;
  for (std::size_t r = 0; r < t.faps().size(); ++r) {
    const int fap = t.faps()[r];
    const double value = std::round(v(static_cast<Eigen::Index>(r)));
    const double kept = human_range(fap).clamp(value);
    if (bounded && kept != value) ++*bounded;
    frame.set(fap, static_cast<float>(kept + 0.0));
  }
  return frame;
}

ArkitWeights arkit_weights(const FapFrame& frame, Eigen::VectorXd& warm) {
  unit_table().solve(frame, warm);
  ArkitWeights w{};
  for (Eigen::Index k = 0; k < warm.size(); ++k)
    w[static_cast<std::size_t>(k)] = static_cast<float>(std::round(warm(k) * 10000) / 10000);
  return w;
}

ArkitWeights arkit_weights(const FapFrame& frame) {
  Eigen::VectorXd warm;
  return arkit_weights(frame, warm);
}

std::string write_arkit_csv(const FapStream& stream) {
  std::string out = "frame,time_s";
  for (const ArkitShape& s : arkit_shapes()) out += "," + std::string(s.name);
  out += '\n';
  char buf[32];
  Eigen::VectorXd warm;
  for (std::size_t i = 0; i < stream.frames.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%zu,%.4f", i,
                  stream.fps > 0 ? static_cast<double>(i) / stream.fps : 0.0);
    out += buf;
    for (float w : arkit_weights(stream.frames[i], warm)) {
      std::snprintf(buf, sizeof buf, ",%.4g", static_cast<double>(w));
      out += buf;
    }
    out += '\n';
  }
  return out;
}

}  // namespace fapkit
