#include "fapkit/vision/synth.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "fapkit/base/error.h"
#include "fapkit/face/model_io.h"
#include "shared_models.h"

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
  // raise_l_cornerlip (12): AU 12 at 4 of 5 is 480, × 1.2 × (1 + 0.1) at the apex; the
  // right one × (1 − 0.1).
  EXPECT_NEAR(f.frames.back().get(12), 633.6, 1e-3);
  EXPECT_NEAR(f.frames.back().get(13), 518.4, 1e-3);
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

// The eyes are painted where the model's pupils and lids are. Candide-3's pupil (3.5) is
// the mean of its iris's four corners; painted at the first corner alone, its eyes sat half
// an iris off their lids, and its true lid motion moved only the white. The opening is an
// almond through the lid points, so a lid's edge is where its FDP point is.
TEST(Synth, EyesArePaintedOnTheModelsPupilsAndLids) {
  SynthOptions o;
  o.persons = 1;
  const Person p = make_persons(o)[0];
  for (const FaceModel& m : test::builtin_and_candide()) {
    constexpr int kSize = 512;
    const cv::Mat tex = skin_texture(m, p, kSize);
    cv::Mat grey;
    cv::cvtColor(tex, grey, cv::COLOR_BGR2GRAY);
    // An FDP point in the texture: the mean of its vertices' texture coordinates.
    const auto texel = [&](const char* fdp) {
      double u = 0, v = 0;
      for (const int i : m.fdp.at(fdp)) u += m.uvs[i].x(), v += m.uvs[i].y();
      const double k = static_cast<double>(m.fdp.at(fdp).size());
      return cv::Point2d(u / k * kSize, (1 - v / k) * kSize);
    };
    for (const char* pupil : {"3.5", "3.6"}) {
      const cv::Point2d at = texel(pupil);
      // The darkest pixels near the pupil: the painted pupil's disc.
      const int r = kSize / 12;
      const cv::Rect box(static_cast<int>(at.x) - r, static_cast<int>(at.y) - r, 2 * r, 2 * r);
      const cv::Mat dark = grey(box & cv::Rect(0, 0, kSize, kSize)) < 30;
      const cv::Moments mo = cv::moments(dark, true);
      ASSERT_GT(mo.m00, 4) << m.name << " " << pupil << ": no pupil painted near " << at;
      const cv::Point2d centre(box.x + mo.m10 / mo.m00, box.y + mo.m01 / mo.m00);
      EXPECT_LT(cv::norm(centre - at), 1.5) << m.name << " " << pupil;
    }
    for (auto [lid, pupil] :
         {std::pair{"3.1", "3.5"}, {"3.3", "3.5"}, {"3.2", "3.6"}, {"3.4", "3.6"}}) {
      const cv::Point2d l = texel(lid), towards = (texel(pupil) - l) / cv::norm(texel(pupil) - l);
      const auto shade = [&](double along) {
        const cv::Point2d q = l + along * towards;
        return grey.at<unsigned char>(cvRound(q.y), cvRound(q.x));
      };
      // Two texels in: the white or the iris. Three out: skin, neither white nor the pupil.
      const int in = shade(2), out = shade(-3);
      EXPECT_TRUE(in > 200 || in < 110) << m.name << " " << lid << ": " << in;
      EXPECT_TRUE(out > 110 && out < 200) << m.name << " " << lid << ": " << out;
    }
  }
}

}  // namespace
}  // namespace fapkit

namespace fapkit {
namespace {

// The seed alone decides a person's skin and the camera noise: drawing from OpenCV's
// global generator in between (as other code may) changes neither.
TEST(Synth, TheSeedAloneDecidesTextureAndNoise) {
  SynthOptions o;
  o.persons = 1;
  const Person p = make_persons(o)[0];
  const FaceModel m = person_model(builtin_face(), p);
  cv::theRNG().state = 1;
  const cv::Mat a = skin_texture(m, p, 96);
  cv::theRNG().state = 12345;
  cv::Mat junk(8, 8, CV_32F);
  cv::randn(junk, 0, 1);
  const cv::Mat b = skin_texture(m, p, 96);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0);

  cv::Mat x(16, 16, CV_8UC3, cv::Scalar(128, 128, 128)), y = x.clone();
  std::mt19937 r1(7), r2(7);
  cv::theRNG().state = 99;
  add_camera_noise(x, 3, r1);
  cv::theRNG().state = 4242;
  add_camera_noise(y, 3, r2);
  EXPECT_EQ(cv::norm(x, y, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(x, cv::Mat(16, 16, CV_8UC3, cv::Scalar(128, 128, 128)), cv::NORM_INF), 0);
}

}  // namespace
}  // namespace fapkit
