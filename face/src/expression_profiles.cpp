#include "fapkit/face/expression_profiles.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <nlohmann/json.hpp>

#include "fapkit/base/error.h"
#include "fapkit/face/action_units.h"
#include "fapkit/face/json_document.h"
#include "fapkit/fap/human_range.h"
#include "fapkit/fap/tables.h"

namespace fapkit {
namespace {

constexpr double kIntensity = 4;  // FACS's D

ExpressionProfile from_units(std::string name, std::vector<int> aus, std::string source) {
  ExpressionProfile p;
  p.name = std::move(name);
  for (int au : aus) p.units.emplace_back(au, kIntensity);
  p.faps = faps_of_units(p.units);
  p.source = std::move(source);
  return p;
}

std::size_t unit_index(int au) {
  const auto it = std::find(kOpenFaceActionUnits.begin(), kOpenFaceActionUnits.end(), au);
  if (it == kOpenFaceActionUnits.end()) {
    std::string known;
    for (int a : kOpenFaceActionUnits) {
      if (!known.empty()) known += ' ';
      known += std::to_string(a);
    }
    throw Error("AU " + std::to_string(au) + " is not in the AU table (" + known + ")");
  }
  return static_cast<std::size_t>(it - kOpenFaceActionUnits.begin());
}

// "12" → 12, or an error naming the key.
int number_key(const std::string& key, std::string_view what, const std::string& where) {
  std::size_t used = 0;
  int n = 0;
  try {
    n = std::stoi(key, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != key.size() || key.empty())
    throw Error(where + ": \"" + key + "\" is not " + std::string(what) + " number");
  return n;
}

double finite_number(const nlohmann::json& v, const std::string& where) {
  if (!v.is_number()) throw Error(where + " must be a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw Error(where + " is not finite");
  return x;
}

ExpressionProfile read_profile(const std::string& name, const nlohmann::json& j) {
  const std::string where = "expression \"" + name + "\"";
  if (!j.is_object()) throw Error(where + " must be an object with \"units\" or \"faps\"");
  const bool units = j.contains("units"), faps = j.contains("faps");
  if (units == faps) throw Error(where + " needs exactly one of \"units\" and \"faps\"");
  const nlohmann::json& values = units ? j["units"] : j["faps"];
  if (!values.is_object() || values.empty())
    throw Error(where + ": \"" + (units ? "units" : "faps") + "\" must be a non-empty object");
  ExpressionProfile p;
  p.name = name;
  p.source = j.value("source", "");
  for (const auto& [key, v] : values.items()) {
    if (units) {
      const int au = number_key(key, "an AU", where);
      const std::string at = where + ", AU " + key;
      try {
        unit_index(au);
      } catch (const Error& e) {
        throw Error(where + ": " + e.reason());
      }
      const double x = finite_number(v, at);
      if (x < 0 || x > 5) throw Error(at + ": intensity " + v.dump() + " is outside 0..5");
      p.units.emplace_back(au, x);
    } else {
      const int fap = number_key(key, "a FAP", where);
      const std::string at = where + ", FAP " + key;
      if (fap < 3 || fap > kNumFaps || (fap >= 48 && fap <= 50))
        throw Error(at + ": expressions use FAPs 3..68 but not 48..50 (head rotation)");
      const double x = finite_number(v, at);
      const HumanRange r = human_range(fap);
      if (!r.contains(x))
        throw Error(at + ": " + v.dump() + " is outside a human face's range " +
                    std::to_string(static_cast<int>(r.lo)) + ".." +
                    std::to_string(static_cast<int>(r.hi)));
      p.faps.emplace_back(fap, x);
    }
  }
  if (units) p.faps = faps_of_units(p.units);
  std::sort(p.faps.begin(), p.faps.end());
  return p;
}

}  // namespace

const std::vector<ExpressionProfile>& expression_profiles() {
  static const std::vector<ExpressionProfile> profiles = {
      from_units("anger", {4, 5, 7, 23}, "EMFACS 4+5+7+23"),
      from_units("disgust", {9, 15, 25}, "EMFACS 9+16+15, AU 25 for AU 16"),
      from_units("fear", {1, 2, 4, 5, 7, 20, 25}, "EMFACS 1+2+4+5+7+20+25 (25, 26 or 27)"),
      from_units("joy", {6, 12}, "EMFACS 6+12"),
      from_units("sadness", {1, 4, 15}, "EMFACS 1+4+15"),
      from_units("surprise", {1, 2, 5, 26}, "EMFACS 1+2+5B+26"),
  };
  return profiles;
}

const ExpressionProfile& find_expression_profile(std::string_view name,
                                                 const std::vector<ExpressionProfile>& profiles) {
  for (const ExpressionProfile& p : profiles)
    if (p.name == name) return p;
  std::string known;
  for (const ExpressionProfile& p : profiles) {
    if (!known.empty()) known += ", ";
    known += p.name;
  }
  throw Error("unknown expression '" + std::string(name) + "' (expected " + known + ")");
}

std::vector<std::pair<int, double>> faps_of_units(
    const std::vector<std::pair<int, double>>& units) {
  std::array<double, 17> intensities;
  intensities.fill(0);
  for (const auto& [au, x] : units) intensities[unit_index(au)] += x;
  const FapFrame f = action_unit_faps(intensities);
  std::vector<std::pair<int, double>> out;
  for (int fap = 3; fap <= kNumFaps; ++fap)
    if (f.has(fap) && f.get(fap) != 0) out.emplace_back(fap, f.get(fap));
  return out;
}

std::vector<ExpressionProfile> read_expression_profiles(std::string_view text,
                                                        std::string_view source) {
  return read_json_document<std::vector<ExpressionProfile>>(
      text, source, "fapkit.expressions", "expression profiles",
      [](const nlohmann::json& j, std::vector<ExpressionProfile>& out, const std::string& src) {
        out = expression_profiles();
        const nlohmann::json& e = j.at("expressions");
        if (!e.is_object() || e.empty())
          throw Error("\"expressions\" must be a non-empty object of named profiles", src);
        for (const auto& item : e.items()) {
          // Named copies, not structured bindings: clang 14 (the fuzz preset's, Debian 12)
          // cannot capture those in the lambdas below.
          const std::string& name = item.key();
          const nlohmann::json& body = item.value();
          if (name.empty() || name.size() > 64 ||
              name.find_first_of("/\\ \t\n.") != std::string::npos)
            throw Error("expression name \"" + name +
                            "\" must be 1–64 characters without spaces, dots or slashes",
                        src);
          ExpressionProfile p = naming(src, [&] { return read_profile(name, body); });
          const auto same = std::find_if(
              out.begin(), out.end(), [&](const ExpressionProfile& q) { return q.name == name; });
          if (same != out.end())
            *same = std::move(p);
          else
            out.push_back(std::move(p));
        }
      });
}

std::string expression_profiles_text(const std::vector<ExpressionProfile>& profiles) {
  std::string out;
  for (const ExpressionProfile& p : profiles) {
    out += p.name + ":";
    if (!p.units.empty()) {
      out += " AU";
      for (std::size_t i = 0; i < p.units.size(); ++i) {
        char t[32];
        std::snprintf(t, sizeof t, "%s%d@%g", i ? "+" : " ", p.units[i].first, p.units[i].second);
        out += t;
      }
      out += " =";
    }
    for (const auto& [fap, v] : p.faps) {
      char t[32];
      std::snprintf(t, sizeof t, " %d:%+g", fap, v);
      out += t;
    }
    if (!p.source.empty()) out += "  (" + p.source + ")";
    out += '\n';
  }
  return out;
}

}  // namespace fapkit
