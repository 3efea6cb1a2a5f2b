#include "fapkit/analysis/synth.h"

#include <gtest/gtest.h>

#include "fapkit/face/model_io.h"
#include "fapkit/fap/error.h"

namespace fapkit {
namespace {

TEST(Synth, PlansAreDeterministicWithOutliersInEveryClass) {
  SynthOptions o;
  o.persons = 10;
  const auto persons = make_persons(o);
  const auto a = plan_sequences(persons, o), b = plan_sequences(make_persons(o), o);
  ASSERT_EQ(a.size(), 60u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].frames, b[i].frames);
    EXPECT_EQ(a[i].outlier, b[i].outlier);
    EXPECT_GE(a[i].frames, o.min_frames);
    EXPECT_LE(a[i].frames, o.max_frames);
  }
  for (const std::string& e : basic_expressions()) {
    int outliers = 0;
    for (const Sequence& s : a) outliers += s.expression == e && s.outlier;
    EXPECT_EQ(outliers, 1) << e;
  }
  o.expressions = {"glee"};
  EXPECT_THROW(plan_sequences(persons, o), Error);
}

TEST(Synth, StreamsGoFromNeutralToTheApex) {
  Sequence s;
  s.expression = "joy";
  s.frames = 20;
  s.intensity = 1.2;
  s.asymmetry = 0.1;
  s.apex_at = 0.8;
  const FapStream f = sequence_stream(s);
  ASSERT_EQ(f.frames.size(), 20u);
  for (int fap = 3; fap <= kNumFaps; ++fap) EXPECT_EQ(f.frames[0].get(fap), 0) << fap;
  // raise_l_cornerlip (12): 200 × 1.2 × (1 + 0.1) at the apex; the right one × (1 − 0.1).
  EXPECT_NEAR(f.frames.back().get(12), 264, 1e-3);
  EXPECT_NEAR(f.frames.back().get(13), 216, 1e-3);
  EXPECT_LT(f.frames[5].get(12), f.frames[10].get(12));
}

TEST(Synth, PersonsDifferInShapeNotTopology) {
  SynthOptions o;
  o.persons = 2;
  const auto persons = make_persons(o);
  const FaceModel a = person_model(builtin_face(), persons[0]);
  const FaceModel b = person_model(builtin_face(), persons[1]);
  EXPECT_EQ(a.triangles, builtin_face().triangles);
  EXPECT_GT((a.vertices - b.vertices).cwiseAbs().maxCoeff(), 0.01);
  const cv::Mat tex = skin_texture(a, persons[0], 128);
  EXPECT_EQ(tex.rows, 128);
  cv::Scalar mean, sd;
  cv::meanStdDev(tex, mean, sd);
  EXPECT_GT(sd[1], 8) << "the texture needs detail for KLT";
}

}  // namespace
}  // namespace fapkit
