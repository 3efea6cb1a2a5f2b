// The six basic expressions as FAP profiles: the action units FACS gives for each, turned
// into FAPs by the AU table (action_units.h). One table, used by the synthetic population
// (its prototypes), the demo and its round trip; `fapkit synth --expression-profile FILE`
// replaces or adds profiles from a user's file.
//
// The AU combinations are the published prototypes of Ekman & Friesen's EMFACS (Friesen &
// Ekman 1983; the FACS manual's Table 11-1 lists the same families), every unit at intensity 4
// (FACS's D, "severe"), so that the population's 0.8–1.2 × variation stays within a human
// face's range (fap/human_range.h):
//
//   expression  action units                 source
//   anger       4 + 5 + 7 + 23               EMFACS
//   disgust     9 + 15 + 25                  EMFACS 9 + 16 + 15: AU 16 (lower lip depressor)
//                                            is not in the AU table; AU 25's lower lip drop
//                                            stands for it
//   fear        1 + 2 + 4 + 5 + 7 + 20 + 25  EMFACS (its mouth: 25, 26 or 27; with 26's
//                                            jaw drop face-api reads surprise)
//   joy         6 + 12                       EMFACS
//   sadness     1 + 4 + 15                   EMFACS
//   surprise    1 + 2 + 5 + 26               EMFACS (5B: the lids at 4 as the rest)
//
// An independent classifier trained on photographs of real faces reads each of these,
// played on the built-in head, as its expression (tests/player/expression_judge_test.cpp).
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace fapkit {

struct ExpressionProfile {
  std::string name;                          // "joy"
  std::vector<std::pair<int, double>> units; // (AU, intensity 0–5); empty for a FAP profile
  std::vector<std::pair<int, double>> faps;  // apex FAP values (from `units`, or given)
  std::string source;                        // where the profile comes from
};

// The six, in the paper's order (anger disgust fear joy sadness surprise).
const std::vector<ExpressionProfile>& expression_profiles();

// The profile named `name` in `profiles`; throws fapkit::Error naming the ones there are.
const ExpressionProfile& find_expression_profile(
    std::string_view name, const std::vector<ExpressionProfile>& profiles = expression_profiles());

// The FAP values of AU intensities (through the AU table), zeros dropped, by FAP number.
std::vector<std::pair<int, double>> faps_of_units(const std::vector<std::pair<int, double>>& units);

// A user's profiles, a JSON document:
//   {"format": "fapkit.expressions", "version": 1, "expressions": {
//      "joy":   {"units": {"6": 3, "12": 5}, "source": "…"},
//      "smirk": {"faps": {"12": 300, "59": 320}}}}
// Each expression gives either "units" (AUs of the table, intensities 0–5) or "faps" (FAP
// numbers 3–68 but not 48–50, each within the human range). The result is the built-in
// six with the file's replacing those of the same name, in order, then the file's new ones.
// Throws fapkit::Error naming `source` and what is wrong.
std::vector<ExpressionProfile> read_expression_profiles(std::string_view text,
                                                        std::string_view source);

// The profiles as text: one line per expression with its units, FAPs and source.
std::string expression_profiles_text(const std::vector<ExpressionProfile>& profiles);

}  // namespace fapkit
