#include "fapkit/fap/validate.h"

#include <gtest/gtest.h>

namespace fapkit {
namespace {

TEST(Validate, CleanStreamHasNoIssues) {
  FapStream s;
  FapFrame f;
  f.set(3, 1080);
  s.frames.push_back(f);
  FapReadReport r;
  r.had_header = true;
  r.version = "2.1";
  r.declared_frames = 1;
  r.numbering = FrameNumbering::ZeroBased;
  EXPECT_TRUE(validate(s, &r).empty());
}

TEST(Validate, FlagsRangesDirectionAndNumbering) {
  FapStream s;
  FapFrame f;
  f.set(3, 1081);  // above open_jaw's range
  f.set(4, -601);  // below lower_t_midlip's
  s.frames.push_back(f);
  FapFrame g;
  g.set(3, -1);    // open_jaw is unidirectional
  g.mask.set(0);
  g.viseme.select1 = 15;
  s.frames.push_back(g);
  FapReadReport r;
  r.had_header = true;
  r.version = "2.0";
  r.declared_frames = 3;
  r.numbering = FrameNumbering::Irregular;
  const auto issues = validate(s, &r);
  ASSERT_EQ(issues.size(), 7u);
  EXPECT_EQ(issues[3].frame, 0);
  EXPECT_EQ(issues[3].fap, 3);
  EXPECT_EQ(issues[5].fap, 1);
  EXPECT_EQ(issues[6].fap, 3);
}

}  // namespace
}  // namespace fapkit
