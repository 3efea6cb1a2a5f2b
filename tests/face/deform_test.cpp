#include "fapkit/face/deform.h"

#include <gtest/gtest.h>

#include "fapkit/base/error.h"

namespace fapkit {
namespace {

// A path 0 — 1 — 2 along x with edge lengths 1 and 3 (two degenerate triangles give
// the edges 0-1, 1-2 and 0-2; a third vertex would do as well, so build it by hand).
struct Chain {
  Vertices rest;
  std::vector<Triangle> tris;
};

Chain chain(double l1, double l2) {
  Chain c;
  c.rest.resize(3, 3);
  c.rest << 0, 0, 0, l1, 0, 0, l1 + l2, 0, 0;
  c.tris = {{0, 1, 1}, {1, 2, 2}};  // edges 0-1 and 1-2 only
  return c;
}

TEST(Deformer, EqualSpringsSplitTheDisplacement) {
  const Chain c = chain(1, 1);
  const SpringMesh mesh(c.rest, c.tris);
  ASSERT_EQ(mesh.edges().size(), 2u);
  const Deformer d(mesh, {{0}, {2}});
  Vertices targets(2, 3);
  targets << 0, 0, 0, 1, 2, 0;
  const Vertices u = d.solve(targets);
  EXPECT_NEAR(u(1, 0), 0.5, 1e-9);
  EXPECT_NEAR(u(1, 1), 1.0, 1e-9);
  EXPECT_NEAR(u(2, 0), 1.0, 1e-15);  // hard pulls reach their targets exactly
}

TEST(Deformer, StiffnessIsInverseLength) {
  // minimise k01 u1² + k12 (u1 − 1)² with k = 1/len: u1 = k12 / (k01 + k12) = 0.25.
  const Chain c = chain(1, 3);
  const Deformer d(SpringMesh(c.rest, c.tris), {{0}, {2}});
  Vertices targets(2, 3);
  targets << 0, 0, 0, 1, 0, 0;
  EXPECT_NEAR(d.solve(targets)(1, 0), 0.25, 1e-9);
}

TEST(Deformer, SoftPullsBalanceAgainstTheSprings) {
  // Node 1 pulled softly to 1 with weight w (× the mean stiffness, here 1), node 0
  // fixed, node 2 free: w (u1 − 1)² + (u1)² + (u2 − u1)² → u1 = w / (1 + w), u2 = u1.
  const Chain c = chain(1, 1);
  const Deformer d(SpringMesh(c.rest, c.tris), {{0}, {1, 3.0}});
  Vertices targets(2, 3);
  targets << 0, 0, 0, 1, 0, 0;
  const Vertices u = d.solve(targets);
  EXPECT_NEAR(u(1, 0), 0.75, 1e-6);
  EXPECT_NEAR(u(2, 0), 0.75, 1e-6);
}

TEST(Deformer, IsLinearInTheTargets) {
  Vertices rest(4, 3);
  rest << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0;
  const std::vector<Triangle> tris = {{0, 1, 2}, {1, 3, 2}};
  const Deformer d(SpringMesh(rest, tris), {{0}, {3, 10.0}});
  Vertices a(2, 3), b(2, 3);
  a << 0.1, 0.2, 0.3, -1, 0.5, 0;
  b << -0.4, 0, 0.2, 0.3, 0.3, 1;
  EXPECT_TRUE(d.solve(a + b).isApprox(d.solve(a) + d.solve(b), 1e-9));
}

TEST(Deformer, UnreachedNodesStayStillAndBadPullsThrow) {
  Vertices rest(4, 3);
  rest << 0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 5, 0;  // vertex 3 is in no triangle
  const std::vector<Triangle> tris = {{0, 1, 2}};
  const SpringMesh mesh(rest, tris);
  const Deformer d(mesh, {{0}});
  Vertices t(1, 3);
  t << 1, 1, 1;
  const Vertices u = d.solve(t);
  EXPECT_NEAR(u(1, 0), 1, 1e-6);  // the triangle follows its one pull rigidly
  EXPECT_NEAR(u.row(3).norm(), 0, 1e-12);
  EXPECT_THROW(Deformer(mesh, {{0}, {0}}), Error);
  EXPECT_THROW(Deformer(mesh, {{7}}), Error);
  EXPECT_THROW(d.solve(Vertices(2, 3)), Error);
}

}  // namespace
}  // namespace fapkit
