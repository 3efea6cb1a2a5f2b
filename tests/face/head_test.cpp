// The head built around a control mesh (fapkit/face/head.h): what it keeps, what rides
// what, and that it follows the head's pose exactly.
#include "fapkit/face/head.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <filesystem>

#include "fapkit/face/animate.h"
#include "fapkit/face/expression_profiles.h"
#include "fapkit/face/model_io.h"
#include "shared_models.h"

namespace fapkit {
namespace {

FapFrame frame(std::initializer_list<std::pair<int, float>> faps) {
  FapFrame f;
  for (auto [fap, v] : faps) f.set(fap, v);
  return f;
}

// The mean head position of the vertices of `part`.
Eigen::Vector3d part_centre(const HeadMesh& h, const Vertices& shape, HeadPart part) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  int n = 0;
  for (std::size_t t = 0; t < h.triangles.size(); ++t)
    if (h.parts[t] == part)
      for (int v : h.triangles[t]) c += shape.row(v).transpose(), ++n;
  return n ? Eigen::Vector3d(c / n) : c;
}

TEST(Head, EdgeTrianglesListEachEdgesTrianglesOnce) {
  // Two triangles sharing 1-2, the second wound the other way: the shared edge is listed
  // once, with both; the others with one each; the keys are (low, high).
  const EdgeTriangles e = edge_triangles({{0, 1, 2}, {3, 1, 2}});
  ASSERT_EQ(e.size(), 5u);
  EXPECT_EQ(e.at({1, 2}), (std::vector<int>{0, 1}));
  EXPECT_EQ(e.at({0, 2}), (std::vector<int>{0}));
  EXPECT_EQ(e.at({1, 3}), (std::vector<int>{1}));
  EXPECT_EQ(e.count({2, 1}), 0u);
  // On the built-in face every edge mesh_edges lists has one or two triangles.
  const FaceModel& m = builtin_face();
  const EdgeTriangles b = edge_triangles(m.triangles);
  EXPECT_EQ(b.size(), mesh_edges(m.triangles).size());
  for (const auto& [edge, ts] : b) EXPECT_TRUE(ts.size() == 1 || ts.size() == 2);
}

TEST(Head, KeepsEveryControlVertexAndIsClosedAndFine) {
  const FaceModel& m = builtin_face();
  const HeadMesh h = build_head(m);
  // Butterfly interpolates: each control vertex of the face is a head vertex, unmoved.
  int found = 0;
  for (int v = 0; v < m.vertex_count(); ++v)
    for (int k = 0; k < h.face_vertices; ++k)
      if ((h.neutral.row(k) - m.vertices.row(v)).norm() < 1e-12) {
        ++found;
        break;
      }
  EXPECT_EQ(found, m.vertex_count());
  // 250 control triangles become 4 × 250 in the face; the skull, eyes and mouth add more.
  EXPECT_GE(h.triangles.size(), 4 * m.triangles.size() + 2500);
  EXPECT_EQ(h.neutral.rows(), static_cast<Eigen::Index>(h.colours.size()));
  // Closed: the skull reaches behind the face by about three eye distances.
  EXPECT_LT(h.neutral.col(2).minCoeff(), m.vertices.col(2).minCoeff() - 1.5);
  EXPECT_EQ(h.eyes.size(), 2u);
}

TEST(Head, FollowsTheHeadPoseExactly) {
  const FaceModel& m = builtin_face();
  const HeadMesh h = build_head(m);
  const FaceAnimator a(m);
  const FapFrame smile = frame({{3, 200}, {12, 150}, {13, 150}, {23, 20000}});
  FapFrame turned = smile;
  turned.set(49, 60000);
  turned.set(48, -20000);
  const Vertices local = h.shape(a.shape(smile)), moved = h.shape(a.shape(turned));
  const Eigen::Matrix3d r = a.head_rotation(turned);
  const Eigen::RowVector3d c = a.pivot().transpose();
  double worst = 0;
  for (Eigen::Index v = 0; v < local.rows(); ++v)
    worst = std::max(worst, ((local.row(v) - c) * r.transpose() + c - moved.row(v)).norm());
  EXPECT_LT(worst, 1e-9);
}

TEST(Head, LowerTeethAndTongueRideTheJawOnly) {
  const FaceModel& m = builtin_face();
  const HeadMesh h = build_head(m);
  const FaceAnimator a(m);
  const Vertices neutral = h.shape(m.vertices);
  const double mns = a.fapu().mns0 / 1024;
  for (auto [fap, axis] : {std::pair{3, 1}, std::pair{14, 2}, std::pair{15, 0}}) {
    const Vertices s = h.shape(a.shape(frame({{fap, 400}})));
    const Eigen::Vector3d jaw =
        *m.fdp_position("2.1", a.shape(frame({{fap, 400}}))) - *m.fdp_position("2.1");
    const Eigen::Vector3d tongue =
        part_centre(h, s, HeadPart::Tongue) - part_centre(h, neutral, HeadPart::Tongue);
    EXPECT_GT(jaw.norm(), 100 * mns) << "FAP " << fap << " moves the chin";
    EXPECT_NEAR((tongue - jaw).norm(), 0, 1e-9) << "FAP " << fap;
    EXPECT_GT(std::abs(tongue[axis]), 0.9 * jaw.norm());
  }
  // The lower lip alone (FAP 5) leaves the teeth where they are.
  const Vertices lip = h.shape(a.shape(frame({{5, 300}})));
  EXPECT_LT(
      (part_centre(h, lip, HeadPart::Teeth) - part_centre(h, neutral, HeadPart::Teeth)).norm(),
      1e-9);
}

TEST(Head, EyeballsTurnAboutTheirCentres) {
  const FaceModel& m = builtin_face();
  const HeadMesh h = build_head(m);
  const FaceAnimator a(m);
  const Vertices s = h.shape(a.shape(frame({{23, 30000}})));
  for (const HeadMesh::Eye& e : h.eyes) {
    double off = 0, moved = 0;
    for (int v : e.vertices) {
      off = std::max(off, std::abs((s.row(v).transpose() - e.centre).norm() - e.radius));
      moved = std::max(moved, (s.row(v) - h.neutral.row(v)).norm());
    }
    EXPECT_LT(off, 1e-9) << "still a sphere about its centre";
    const bool left = e.pupil == m.fdp.at("3.5");
    if (left) {
      // 30000 AU = 0.3 rad: the front of the eye moves by about r·sin(0.3).
      EXPECT_GT(moved, 0.9 * e.radius * std::sin(0.3));
    } else {
      EXPECT_LT(moved, 1e-12) << "the right eye stays";
    }
  }
}

// (r − g) / 255 of the atlas texel under a model point (the nearest vertex's UV).
double redness(const FaceModel& m, const std::vector<std::uint8_t>& rgb, int size,
               const Eigen::Vector3d& p) {
  int best = 0;
  for (int v = 0; v < m.vertex_count(); ++v)
    if ((m.vertices.row(v).transpose() - p).norm() < (m.vertices.row(best).transpose() - p).norm())
      best = v;
  const Eigen::Vector2d uv = atlas_face_uv(m.uvs[best]);
  const std::size_t i =
      (static_cast<std::size_t>(uv.y() * size) * size + static_cast<std::size_t>(uv.x() * size)) *
      3;
  return (rgb[i] - rgb[i + 1]) / 255.0;
}

// Candide-3 has no lip regions: its lips are painted from its outer-lip FDP points.
// Compression: none at rest nor where the skin stretches; a uniform shrink by 10 % reads
// 0.10 everywhere; a smile bunches the skin where a face folds in one.
TEST(Head, CompressionIsTheSkinsShortening) {
  const FaceModel& m = builtin_face();
  const HeadMesh h = build_head(m);
  const FaceAnimator a(m);
  auto max_of = [](const std::vector<float>& c) { return *std::max_element(c.begin(), c.end()); };
  const std::vector<float> rest = h.compression(h.neutral);
  ASSERT_EQ(static_cast<int>(rest.size()), h.face_vertices);
  EXPECT_LT(max_of(rest), 1e-9);
  EXPECT_LT(max_of(h.compression(1.1 * h.neutral)), 1e-9) << "stretched skin is not a fold";
  const std::vector<float> shrunk = h.compression(0.9 * h.neutral);
  int skin = 0;
  for (float c : shrunk)
    if (c > 0) {
      EXPECT_NEAR(c, 0.1, 1e-6);
      ++skin;
    }
  EXPECT_GT(skin, h.face_vertices / 2);

  FapFrame joy;  // the joy profile's apex (AU 6 + 12)
  for (const auto& [fap, v] : find_expression_profile("joy").faps)
    joy.set(fap, static_cast<float>(v));
  const Vertices smile = h.shape(a.shape(joy));
  const std::vector<float> c = h.compression(smile);
  auto near = [&](const char* fdp) {  // the largest compression within 0.15 ES of the point
    const Eigen::Vector3d p = *m.fdp_position(fdp);
    float best = 0;
    for (int v = 0; v < h.face_vertices; ++v)
      if ((h.neutral.row(v).transpose() - p).norm() < 0.15 * m.fapu().es0)
        best = std::max(best, c[v]);
    return best;
  };
  // The cheek bunches under the lower lids and beside the mouth corners; the forehead,
  // the brows and the chin stay smooth.
  for (const char* fdp : {"3.9", "3.10", "8.3", "8.4"}) EXPECT_GT(near(fdp), 0.1) << fdp;
  for (const char* fdp : {"11.1", "4.1", "4.2", "2.1"}) EXPECT_LT(near(fdp), 0.01) << fdp;
}

// The nasolabial folds: none at rest, nor where the lip corners stay (brows, a shut jaw's
// press, a head turn); the joy profile's smile deepens both, on the skin beside the
// mouth corners and not on the lips; on both models.
TEST(Head, NasolabialFoldsDeepenWithASmileOnly) {
  for (const FaceModel& m : test::builtin_and_candide()) {
    SCOPED_TRACE(m.name);
    const HeadMesh h = build_head(m);
    ASSERT_EQ(h.nasolabial.size(), 2u);
    const FaceAnimator a(m);
    auto max_of = [](const std::vector<float>& c) { return *std::max_element(c.begin(), c.end()); };
    EXPECT_EQ(max_of(h.nasolabial_depth(m.vertices)), 0.f);
    EXPECT_EQ(max_of(h.nasolabial_depth(a.shape(frame({{31, -150}, {32, -150}, {33, -150}})))), 0.f)
        << "brows";
    EXPECT_EQ(max_of(h.nasolabial_depth(a.shape(frame({{48, 0.3e5f}, {49, 0.3e5f}})))), 0.f)
        << "a head turn";
    FapFrame joy;
    for (const auto& [fap, v] : find_expression_profile("joy").faps)
      joy.set(fap, static_cast<float>(v));
    const std::vector<float> smile = h.nasolabial_depth(a.shape(joy));
    ASSERT_EQ(static_cast<int>(smile.size()), h.face_vertices);
    const Eigen::Vector3d left = *m.fdp_position("8.3"), right = *m.fdp_position("8.4");
    const double mw = (left - right).norm();
    float left_fold = 0, right_fold = 0;
    for (int v = 0; v < h.face_vertices; ++v) {
      const Eigen::Vector3d p = h.neutral.row(v).transpose();
      if ((p - left).norm() < 0.4 * mw && p.x() > left.x())
        left_fold = std::max(left_fold, smile[v]);
      if ((p - right).norm() < 0.4 * mw && p.x() < right.x())
        right_fold = std::max(right_fold, smile[v]);
    }
    EXPECT_GT(left_fold, 0.5f);
    EXPECT_GT(right_fold, 0.5f);
    for (std::size_t t = 0; t < h.triangles.size(); ++t)
      if (h.parts[t] == HeadPart::Lip)
        for (int v : h.triangles[t])
          if (v < h.face_vertices && smile[v] > 0) {
            bool on_skin = false;  // a vertex the lips share with the skin may darken
            for (std::size_t u = 0; u < h.triangles.size() && !on_skin; ++u)
              on_skin = h.parts[u] == HeadPart::Skin &&
                        std::find(h.triangles[u].begin(), h.triangles[u].end(), v) !=
                            h.triangles[u].end();
            EXPECT_TRUE(on_skin) << "lip vertex " << v << " darkened by " << smile[v];
          }
  }
}

// The eyeballs sit behind the lids on both models: every control vertex over an eyeball is
// on or before its surface, so no sclera shows through the skin beside the eye (Candide-3's
// outer corners lie 0.11 behind its inner ones).
TEST(Head, EyeballsStayBehindTheLids) {
  for (const FaceModel& m : test::builtin_and_candide()) {
    const HeadMesh h = build_head(m);
    ASSERT_EQ(h.eyes.size(), 2u);
    for (const HeadMesh::Eye& e : h.eyes) {
      int near = 0;  // control vertices over the eyeball
      for (int v = 0; v < m.vertex_count(); ++v) {
        const Eigen::Vector3d p = m.vertices.row(v).transpose();
        if ((p - e.centre).head<2>().norm() >= e.radius) continue;
        EXPECT_GE((p - e.centre).norm(), e.radius * (1 - 1e-9)) << m.name << " vertex " << v;
        ++near;
      }
      EXPECT_GE(near, 4) << m.name;
    }
  }
}

TEST(Head, AtlasPaintsCandideLipsFromItsFdpPoints) {
  const std::filesystem::path candide = test::shared_dir() / "models" / "candide3.wfm";
  if (!std::filesystem::exists(candide))
    GTEST_SKIP() << "needs " << candide << " (../shared/models)";
  const FaceModel m = load_face_model(candide.string());
  const HeadMesh h = build_head(m);
  constexpr int kSize = 512;
  const std::vector<std::uint8_t> rgb = head_skin_atlas(m, h, kSize);
  const Eigen::Vector3d lip = (*m.fdp_position("8.2") + *m.fdp_position("8.1")) / 2;
  const Eigen::Vector3d cheek = *m.fdp_position("5.3");
  EXPECT_GT(redness(m, rgb, kSize, lip), redness(m, rgb, kSize, cheek) + 0.12);
}

// Candide-3's eye openings are the 14 triangles round each iris. Its iris corners sit
// behind the lids and reach past the lids' lines in the picture, so 6 of them per
// eye have their centroids outside the opening's outline; by the centroids alone they
// were skin, a flap over the iris that a raised lid dragged down into a notch.
TEST(Head, CandidesEyeOpeningsAreTheTrianglesRoundTheIrises) {
  const std::filesystem::path candide = test::shared_dir() / "models" / "candide3.wfm";
  if (!std::filesystem::exists(candide))
    GTEST_SKIP() << "needs " << candide << " (../shared/models)";
  const FaceModel m = load_face_model(candide.string());
  int round_irises = 0;
  for (const Triangle& t : m.triangles)
    for (const char* pupil : {"3.5", "3.6"}) {
      const std::vector<int>& iris = m.fdp.at(pupil);
      if (std::any_of(t.begin(), t.end(),
                      [&](int v) { return std::find(iris.begin(), iris.end(), v) != iris.end(); }))
        ++round_irises;
    }
  ASSERT_EQ(round_irises, 28);
  HeadOptions o;
  o.subdivisions = 1;  // each control triangle becomes 4
  const HeadMesh h = build_head(m, o);
  EXPECT_EQ(std::count(h.parts.begin(), h.parts.end(), HeadPart::EyeOpening), 4 * round_irises);
}

// How far (x, y) lies inside the polygon of `loop`'s vertices (0 outside it).
double depth_inside(const Vertices& v, const std::vector<int>& loop, const Eigen::Vector2d& p) {
  bool in = false;
  double nearest = 1e300;
  for (std::size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++) {
    const Eigen::Vector2d a = v.row(loop[j]).head<2>(), b = v.row(loop[i]).head<2>();
    if ((b.y() > p.y()) != (a.y() > p.y()) &&
        p.x() < b.x() + (p.y() - b.y()) * (a.x() - b.x()) / (a.y() - b.y()))
      in = !in;
    const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    nearest = std::min(nearest, (p - a - t * (b - a)).norm());
  }
  return in ? nearest : 0.0;
}

// No skin of the refined face reaches into an eye's opening: the lids keep to the model's
// lid lines (the lid rims behind them, the lids' thickness, are not the face's surface).
// The butterfly's stencil overshot under Candide-3's lower lids (a short edge whose wings
// reach far down the cheek): a skin vertex 0.020 above the lid, a spike over the iris.
TEST(Head, NoSkinReachesIntoTheEyes) {
  for (const FaceModel& m : test::builtin_and_candide()) {
    const HeadMesh h = build_head(m);
    const double es0 = m.fapu().es0;
    double deepest = 0;
    for (std::size_t t = 0; t < h.triangles.size(); ++t)
      if (h.parts[t] == HeadPart::Skin)
        for (int v : h.triangles[t])
          for (const auto& loop : m.eye_loops)
            if (v < h.face_vertices)
              deepest =
                  std::max(deepest, depth_inside(m.vertices, loop, h.neutral.row(v).head<2>()));
    EXPECT_LT(deepest, 0.01 * es0) << m.name;
  }
}

TEST(Head, AtlasPaintsBrowsLipsAndTheIris) {
  const FaceModel& m = builtin_face();
  const HeadMesh h = build_head(m);
  constexpr int kSize = 512;
  const std::vector<std::uint8_t> rgb = head_skin_atlas(m, h, kSize);
  ASSERT_EQ(rgb.size(), static_cast<std::size_t>(kSize) * kSize * 3);
  auto grey_at_model = [&](const Eigen::Vector3d& p) {
    // The texel under a model point: the vertex nearest to it carries its UV.
    int best = 0;
    for (int v = 0; v < m.vertex_count(); ++v)
      if ((m.vertices.row(v).transpose() - p).norm() <
          (m.vertices.row(best).transpose() - p).norm())
        best = v;
    const Eigen::Vector2d uv = atlas_face_uv(m.uvs[best]);
    const std::size_t i = (static_cast<std::size_t>(uv.y() * kSize) * kSize +
                           static_cast<std::size_t>(uv.x() * kSize)) *
                          3;
    return (rgb[i] + rgb[i + 1] + rgb[i + 2]) / 3.0;
  };
  const double brow = grey_at_model(*m.fdp_position("4.3"));
  const double forehead = grey_at_model(Eigen::Vector3d(0.3, 0.88, 0));
  EXPECT_LT(brow, forehead - 60) << "brows are dark on the skin";
  EXPECT_GT(redness(m, rgb, kSize, *m.fdp_position("8.2")),
            redness(m, rgb, kSize, *m.fdp_position("5.3")) + 0.12)
      << "the lower lip is redder than the cheek";
  // The iris square's centre is the pupil: near black.
  const std::size_t c = (static_cast<std::size_t>(kAtlasStrip / 2 * kSize) * kSize +
                         static_cast<std::size_t>((kAtlasFaceWidth + kAtlasStrip / 2) * kSize)) *
                        3;
  EXPECT_LT(rgb[c], 20);
}

}  // namespace
}  // namespace fapkit
