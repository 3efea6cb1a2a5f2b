#include "fapkit/fap/ops.h"

#include <gtest/gtest.h>

#include "fapkit/base/error.h"

namespace fapkit {
namespace {

FapStream ramp(int frames, double fps) {
  FapStream s;
  s.fps = fps;
  for (int i = 0; i < frames; ++i) {
    FapFrame f;
    f.number = i;
    f.set(3, static_cast<float>(100 * i));
    s.frames.push_back(f);
  }
  return s;
}

TEST(Resample, DoublingTheRateInterpolatesLinearly) {
  const FapStream out = resample(ramp(5, 5), 10);
  ASSERT_EQ(out.frames.size(), 10u);  // 1 s at 10 fps
  EXPECT_EQ(out.fps, 10);
  for (int k = 0; k < 9; ++k) EXPECT_FLOAT_EQ(out.frames[k].get(3), 50.f * k) << k;
  EXPECT_FLOAT_EQ(out.frames[9].get(3), 400.f);  // past the last input frame: held
  EXPECT_EQ(out.frames[9].number, 9);
}

TEST(Resample, StretchesToADuration) {
  const FapStream out = resample(ramp(5, 5), 25, 2.0);
  ASSERT_EQ(out.frames.size(), 50u);
  EXPECT_FLOAT_EQ(out.frames[25].get(3), 400.f);  // t = 1 s: beyond frame 4 (0.8 s)
  EXPECT_FLOAT_EQ(out.frames[10].get(3), 200.f);  // t = 0.4 s = input frame 2
}

TEST(Resample, AFapCarriedByFewFramesStaysWithinItsSpan) {
  FapStream s = ramp(5, 5);
  s.frames[1].set(19, 100);
  s.frames[3].set(19, 300);
  const FapStream out = resample(s, 10);
  EXPECT_FALSE(out.frames[1].has(19));  // t = 0.5 frames: before the first key
  EXPECT_TRUE(out.frames[2].has(19));
  EXPECT_FLOAT_EQ(out.frames[4].get(19), 200.f);
  EXPECT_TRUE(out.frames[6].has(19));
  EXPECT_FALSE(out.frames[7].has(19));  // t = 3.5 frames: after the last key
}

TEST(Resample, Fap1HoldsTheLatestValue) {
  FapStream s = ramp(3, 1);
  s.frames[1].mask.set(0);
  s.frames[1].viseme = {5, 0, 0, 0};
  const FapStream out = resample(s, 2);
  EXPECT_FALSE(out.frames[1].has(1));
  EXPECT_TRUE(out.frames[2].has(1));
  EXPECT_EQ(out.frames[5].viseme.select1, 5);
}

TEST(Resample, RejectsBadRates) {
  EXPECT_THROW(resample(ramp(2, 5), 0), Error);
  EXPECT_THROW(resample(ramp(2, 0), 5), Error);
}

TEST(FillFromCounterparts, PrefersTheOtherLipContourThenTheMirror) {
  FapStream s;
  FapFrame f;
  f.set(53, 40);   // stretch_l_cornerlip_o
  f.set(19, 300);  // close_t_l_eyelid
  f.set(12, -5);   // raise_l_cornerlip (inner)
  f.set(60, 7);    // raise_r_cornerlip_o
  s.frames.push_back(f);
  const FapFrame g = fill_from_counterparts(s).frames[0];
  EXPECT_FLOAT_EQ(g.get(6), 40);    // inner from outer
  EXPECT_FLOAT_EQ(g.get(54), 40);   // outer right from outer left (mirror)
  EXPECT_FLOAT_EQ(g.get(7), 40);    // inner right: mirror of 6, which came from 53
  EXPECT_FLOAT_EQ(g.get(20), 300);  // right eyelid from left
  EXPECT_FLOAT_EQ(g.get(13), 7);    // inner right from outer right, before the mirror (12 = -5)
  EXPECT_FLOAT_EQ(g.get(59), -5);   // outer left from inner left
  EXPECT_FALSE(g.has(3));           // no counterpart
}

}  // namespace
}  // namespace fapkit

namespace fapkit {
namespace {

TEST(Resample, PchipIsSmoothMonotoneAndHitsTheKeys) {
  FapStream s;
  s.fps = 1;
  for (float v : {0.f, 100.f, 100.f, 400.f}) {
    FapFrame f;
    f.set(3, v);
    s.frames.push_back(f);
  }
  const FapStream out = resample(s, 10, 0, Interpolation::Pchip);
  ASSERT_EQ(out.frames.size(), 40u);
  EXPECT_FLOAT_EQ(out.frames[10].get(3), 100);   // keys are hit
  EXPECT_FLOAT_EQ(out.frames[30].get(3), 400);
  for (int k = 10; k <= 20; ++k) EXPECT_NEAR(out.frames[k].get(3), 100, 1e-3) << k;  // flat stays flat
  for (int k = 1; k < 40; ++k) EXPECT_GE(out.frames[k].get(3), out.frames[k - 1].get(3) - 1e-3);  // monotone
  // Smooth: unlike linear, the curve eases into the plateau.
  const FapStream lin = resample(s, 10);
  EXPECT_GT(out.frames[8].get(3), lin.frames[8].get(3));
}

}  // namespace
}  // namespace fapkit
