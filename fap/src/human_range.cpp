#include "fapkit/fap/human_range.h"

#include "fapkit/base/error.h"
#include "fapkit/fap/tables.h"

namespace fapkit {
namespace {

// {lo, hi} per FAP 3..68 (see human_range.h for the neutral distances in mm).
constexpr HumanRange kRanges[kNumFaps - 2] = {
    {0, 1800},         // 3 open_jaw: chin down ≤ 35 mm / MNS0 20 mm
    {-450, 350},       // 4 lower_t_midlip: up 8 mm (AU 10), down 5 mm (pressed)
    {-600, 600},       // 5 raise_b_midlip: ±10 mm against the jaw (AU 17, 25)
    {-300, 350},       // 6 stretch_l_cornerlip: out 15 mm, in 10 mm / MW0 50 mm (AU 20, 18)
    {-300, 350},       // 7 stretch_r_cornerlip
    {-450, 350},       // 8 lower_t_lip_lm: as 4
    {-450, 350},       // 9 lower_t_lip_rm
    {-600, 600},       // 10 raise_b_lip_lm: as 5
    {-600, 600},       // 11 raise_b_lip_rm
    {-650, 650},       // 12 raise_l_cornerlip: ±12 mm / MNS0 (AU 12, 15)
    {-650, 650},       // 13 raise_r_cornerlip
    {-600, 600},       // 14 thrust_jaw: ±10 mm forward / MNS0
    {-250, 250},       // 15 shift_jaw: ±10 mm sideways / MW0
    {-600, 600},       // 16 push_b_lip: ±10 mm (pout, AU 18)
    {-600, 600},       // 17 push_t_lip
    {-300, 300},       // 18 depress_chin: ±5 mm (AU 17)
    {-500, 1100},      // 19 close_t_l_eyelid: closed = 1 IRISD0; lifted 5 mm (AU 5)
    {-500, 1100},      // 20 close_t_r_eyelid
    {-300, 600},       // 21 close_b_l_eyelid: up 5 mm (AU 6, 7), down 3 mm
    {-300, 600},       // 22 close_b_r_eyelid
    {-80000, 80000},   // 23 yaw_l_eyeball: ±45° (0.79 rad)
    {-80000, 80000},   // 24 yaw_r_eyeball
    {-70000, 70000},   // 25 pitch_l_eyeball: ±40°
    {-70000, 70000},   // 26 pitch_r_eyeball
    {-100, 100},       // 27 thrust_l_eyeball: ±5 mm / ES0 63 mm
    {-100, 100},       // 28 thrust_r_eyeball
    {-400, 400},       // 29 dilate_l_pupil: 2–8 mm pupils in an 11 mm iris
    {-400, 400},       // 30 dilate_r_pupil
    {-350, 450},       // 31 raise_l_i_eyebrow: up 12 mm, down 8 mm / ENS0 40 mm (AU 1, 4)
    {-350, 450},       // 32 raise_r_i_eyebrow
    {-350, 450},       // 33 raise_l_m_eyebrow
    {-350, 450},       // 34 raise_r_m_eyebrow
    {-350, 450},       // 35 raise_l_o_eyebrow (AU 2)
    {-350, 450},       // 36 raise_r_o_eyebrow
    {-150, 200},       // 37 squeeze_l_eyebrow: towards the centre 10 mm / ES0 (AU 4)
    {-150, 200},       // 38 squeeze_r_eyebrow
    {-250, 250},       // 39 puff_l_cheek: ±12 mm / ES0
    {-250, 250},       // 40 puff_r_cheek
    {-300, 350},       // 41 lift_l_cheek: up 10 mm / ENS0 (AU 6)
    {-300, 350},       // 42 lift_r_cheek
    {-1100, 1100},     // 43 shift_tongue_tip: the tongue reaches the lips (MW0)
    {-1100, 1100},     // 44 raise_tongue_tip
    {-1100, 1100},     // 45 thrust_tongue_tip
    {-1100, 1100},     // 46 raise_tongue
    {-60000, 60000},   // 47 tongue_roll: ±35°
    {-105000, 125000}, // 48 head_pitch: up 60°, down 70°
    {-140000, 140000}, // 49 head_yaw: ±80°
    {-80000, 80000},   // 50 head_roll: ±45°
    {-450, 350},       // 51 lower_t_midlip_o: as 4
    {-600, 600},       // 52 raise_b_midlip_o: as 5
    {-300, 350},       // 53 stretch_l_cornerlip_o: as 6
    {-300, 350},       // 54 stretch_r_cornerlip_o
    {-450, 350},       // 55 lower_t_lip_lm_o
    {-450, 350},       // 56 lower_t_lip_rm_o
    {-600, 600},       // 57 raise_b_lip_lm_o
    {-600, 600},       // 58 raise_b_lip_rm_o
    {-650, 650},       // 59 raise_l_cornerlip_o: as 12
    {-650, 650},       // 60 raise_r_cornerlip_o
    {-150, 200},       // 61 stretch_l_nose: nostril flare 5 mm / ENS0 (AU 38)
    {-150, 200},       // 62 stretch_r_nose
    {-150, 200},       // 63 raise_nose: wrinkled up 5 mm (AU 9)
    {-120, 120},       // 64 bend_nose: ±3 mm sideways
    {-250, 250},       // 65 raise_l_ear: ±10 mm / ENS0
    {-250, 250},       // 66 raise_r_ear
    {-250, 250},       // 67 pull_l_ear
    {-250, 250},       // 68 pull_r_ear
};

}  // namespace

HumanRange human_range(int fap) {
  if (fap < 1 || fap > kNumFaps) throw Error("no FAP " + std::to_string(fap) + " (1..68)");
  if (fap < 3) return {};
  return kRanges[fap - 3];
}

}  // namespace fapkit
