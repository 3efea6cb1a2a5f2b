#include "fapkit/fap/tables.h"

#include <charconv>

#include "fapkit/base/error.h"

namespace fapkit {
namespace {

#include "tables_data.inc"

}  // namespace

std::span<const FapInfo> fap_table() { return kFapTable; }

const FapInfo& fap_info(int number) {
  if (number < 1 || number > kNumFaps)
    throw Error("FAP number " + std::to_string(number) + " is outside 1..68");
  return kFapTable[number - 1];
}

const FapInfo* find_fap(std::string_view name) {
  for (const FapInfo& f : kFapTable)
    if (f.name == name || f.bifs_name == name) return &f;
  std::string_view digits = name;
  if (digits.starts_with("fap") || digits.starts_with("FAP")) digits.remove_prefix(3);
  int number = 0;
  auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), number);
  if (ec == std::errc() && end == digits.data() + digits.size() && !digits.empty() &&
      number >= 1 && number <= kNumFaps)
    return &kFapTable[number - 1];
  return nullptr;
}

std::span<const FdpInfo> fdp_table() { return kFdpTable; }

const FdpInfo* find_fdp(std::string_view name) {
  for (const FdpInfo& p : kFdpTable)
    if (p.name == name) return &p;
  return nullptr;
}

int mirror_fap(int n) {
  // Pairs (left, right) whose numbers differ by one, left first.
  static constexpr int kPairs[][2] = {
      {6, 7},   {8, 9},   {10, 11}, {12, 13}, {19, 20}, {21, 22}, {23, 24}, {25, 26},
      {27, 28}, {29, 30}, {31, 32}, {33, 34}, {35, 36}, {37, 38}, {39, 40}, {41, 42},
      {53, 54}, {55, 56}, {57, 58}, {59, 60}, {61, 62}, {65, 66}, {67, 68}};
  for (const auto& p : kPairs) {
    if (p[0] == n) return p[1];
    if (p[1] == n) return p[0];
  }
  return 0;
}

int lip_contour_fap(int n) {
  // Inner lip FAPs 4..13 and outer lip FAPs 51..60 describe the same motions in order.
  if (n >= 4 && n <= 13) return n + 47;
  if (n >= 51 && n <= 60) return n - 47;
  return 0;
}

std::string_view to_string(FapUnit unit) {
  switch (unit) {
    case FapUnit::None: return "none";
    case FapUnit::MNS: return "MNS";
    case FapUnit::MW: return "MW";
    case FapUnit::ENS: return "ENS";
    case FapUnit::ES: return "ES";
    case FapUnit::IRISD: return "IRISD";
    case FapUnit::AU: return "AU";
  }
  return "?";
}

std::string_view to_string(FapKind kind) {
  switch (kind) {
    case FapKind::Viseme: return "viseme";
    case FapKind::Expression: return "expression";
    case FapKind::Translation: return "translation";
    case FapKind::Rotation: return "rotation";
    case FapKind::Scale: return "scale";
  }
  return "?";
}

}  // namespace fapkit
