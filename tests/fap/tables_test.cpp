#include "fapkit/fap/tables.h"

#include <gtest/gtest.h>

#include "fapkit/base/error.h"

namespace fapkit {
namespace {

TEST(FapTable, HasAll68InOrder) {
  ASSERT_EQ(fap_table().size(), 68u);
  for (int n = 1; n <= 68; ++n) EXPECT_EQ(fap_info(n).number, n);
  EXPECT_THROW(fap_info(0), Error);
  EXPECT_THROW(fap_info(69), Error);
}

TEST(FapTable, OpenJawIsUnidirectionalDownInMns) {
  const FapInfo& f = fap_info(3);
  EXPECT_EQ(f.name, "open_jaw");
  EXPECT_EQ(f.unit, FapUnit::MNS);
  EXPECT_FALSE(f.bidirectional);
  EXPECT_EQ(f.kind, FapKind::Translation);
  EXPECT_EQ(f.axis, Axis::Y);
  EXPECT_EQ(f.sign, -1);
  EXPECT_EQ(f.fdp, "2.1");
  EXPECT_EQ(f.i_min, -1080);
  EXPECT_EQ(f.i_max, 1080);
}

TEST(FapTable, LeftIsPlusXRightIsMinusX) {
  EXPECT_EQ(fap_info(6).axis, Axis::X);   // stretch_l_cornerlip: left
  EXPECT_EQ(fap_info(6).sign, +1);
  EXPECT_EQ(fap_info(7).sign, -1);        // stretch_r_cornerlip: right
  EXPECT_EQ(fap_info(16).axis, Axis::Z);  // push_b_lip: forward
  EXPECT_EQ(fap_info(16).sign, +1);
}

TEST(FapTable, RotationsHaveAxes) {
  EXPECT_EQ(fap_info(48).kind, FapKind::Rotation);
  EXPECT_EQ(fap_info(48).axis, Axis::X);  // head_pitch
  EXPECT_EQ(fap_info(49).axis, Axis::Y);  // head_yaw
  EXPECT_EQ(fap_info(50).axis, Axis::Z);  // head_roll
  EXPECT_EQ(fap_info(23).axis, Axis::Y);  // yaw_l_eyeball
  EXPECT_EQ(fap_info(25).axis, Axis::X);  // pitch_l_eyeball
  EXPECT_EQ(fap_info(1).kind, FapKind::Viseme);
  EXPECT_EQ(fap_info(2).kind, FapKind::Expression);
}

TEST(FapTable, FindsByIsoNameBifsAliasAndNumber) {
  ASSERT_NE(find_fap("stretch_l_cornerlip"), nullptr);
  EXPECT_EQ(find_fap("stretch_l_cornerlip")->number, 6);
  EXPECT_EQ(find_fap("stretch_l_corner")->number, 6);      // BIFS alias of FAP 6
  EXPECT_EQ(find_fap("stretch_l_cornerlip_o")->number, 53);
  EXPECT_EQ(find_fap("lower_b_lip_lm")->number, 10);       // BIFS alias of FAP 10
  EXPECT_EQ(find_fap("fap19")->number, 19);
  EXPECT_EQ(find_fap("19")->number, 19);
  EXPECT_EQ(find_fap("nope"), nullptr);
  EXPECT_EQ(find_fap("69"), nullptr);
}

TEST(FdpTable, Has84Points) {
  EXPECT_EQ(fdp_table().size(), 84u);
  ASSERT_NE(find_fdp("9.15"), nullptr);
  EXPECT_EQ(find_fdp("9.15")->group, 9);
  EXPECT_EQ(find_fdp("8.3")->side, 'L');
  EXPECT_EQ(find_fdp("12.1"), nullptr);
}

TEST(FapTable, CounterpartsAreSymmetric) {
  for (int n = 1; n <= 68; ++n) {
    if (int m = mirror_fap(n)) EXPECT_EQ(mirror_fap(m), n);
    if (int c = lip_contour_fap(n)) {
      EXPECT_EQ(lip_contour_fap(c), n);
      EXPECT_EQ(fap_info(n).unit, fap_info(c).unit) << n;
      EXPECT_EQ(fap_info(n).sign, fap_info(c).sign) << n;
    }
  }
  EXPECT_EQ(mirror_fap(19), 20);
  EXPECT_EQ(lip_contour_fap(4), 51);
  EXPECT_EQ(mirror_fap(3), 0);
}

}  // namespace
}  // namespace fapkit
