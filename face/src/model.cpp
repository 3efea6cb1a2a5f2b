#include "fapkit/face/model.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>

#include "fapkit/base/error.h"

namespace fapkit {
Eigen::Vector3d fap_direction(int fap) {
  const FapInfo& f = fap_info(fap);
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  const int axis = f.axis == Axis::X ? 0 : f.axis == Axis::Y ? 1 : f.axis == Axis::Z ? 2 : -1;
  if (axis >= 0) d[axis] = f.sign;
  return d;
}

std::optional<Eigen::Vector3d> FaceModel::fdp_position(std::string_view point) const {
  return fdp_position(point, vertices);
}

std::optional<Eigen::Vector3d> FaceModel::fdp_position(std::string_view point,
                                                       const Vertices& shape) const {
  if (auto it = fdp.find(point); it != fdp.end() && !it->second.empty()) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int v : it->second) sum += shape.row(v).transpose();
    return sum / static_cast<double>(it->second.size());
  }
  if (auto it = fdp_extra.find(point); it != fdp_extra.end()) return it->second;
  return std::nullopt;
}

std::vector<Eigen::Vector2d> FaceModel::uvs_top_down() const {
  std::vector<Eigen::Vector2d> out;
  out.reserve(uvs.size());
  for (const auto& t : uvs) out.emplace_back(t.x(), 1 - t.y());
  return out;
}

Fapu FaceModel::fapu() const {
  Fapu f = Fapu::from_points([this](std::string_view n) -> std::optional<Point3> {
    const auto p = fdp_position(n);
    if (!p) return std::nullopt;
    return Point3{p->x(), p->y(), p->z()};
  });
  // IRISD0 is the iris diameter, which MPEG-4 takes equal to the eyelid distance. A
  // model with a modelled iris (pupil point = mean of the iris outline, as Candide-3's
  // iris-box corners) gives the diameter directly: the outline's height, both eyes.
  double height = 0;
  int eyes = 0;
  for (const char* pupil : {"3.5", "3.6"}) {
    auto it = fdp.find(pupil);
    if (it == fdp.end() || it->second.size() < 2) continue;
    double lo = vertices(it->second[0], 1), hi = lo;
    for (int v : it->second) {
      lo = std::min(lo, vertices(v, 1));
      hi = std::max(hi, vertices(v, 1));
    }
    if (hi > lo) {
      height += hi - lo;
      ++eyes;
    }
  }
  if (eyes) f.irisd0 = height / eyes;
  return f;
}

std::vector<FapDrive> FaceModel::drives_for(int fap) const {
  if (auto it = drives.find(fap); it != drives.end()) return it->second;
  const FapInfo& info = fap_info(fap);
  std::vector<FapDrive> out;
  auto it = fdp.find(info.fdp);
  if (it == fdp.end()) return out;
  Eigen::Vector3d per_unit = Eigen::Vector3d::Zero();
  if (info.kind == FapKind::Translation) {
    per_unit = fap_direction(fap);
  } else if (info.kind == FapKind::Rotation && fap >= 23 && fap <= 26 && eyeball_radius > 0) {
    // Eyeball yaw (to the left: +x) and pitch (down: −y), linearised: the pupil moves
    // by r·θ on the eyeball's front.
    per_unit =
        fap <= 24 ? Eigen::Vector3d(eyeball_radius, 0, 0) : Eigen::Vector3d(0, -eyeball_radius, 0);
  } else {
    return out;
  }
  for (int v : it->second) out.push_back({v, per_unit});
  return out;
}

void FaceModel::validate(const std::string& source) const {
  const int n = vertex_count();
  auto bad = [&](const std::string& what) { throw Error(what, source); };
  if (n == 0) bad("model has no vertices");
  if (!vertices.allFinite()) bad("model has non-finite vertex coordinates");
  if (n > 1 && !((vertices.colwise().maxCoeff() - vertices.colwise().minCoeff()).maxCoeff() > 1e-9))
    bad("model's vertices all lie at one point");
  auto check = [&](int v, const std::string& where) {
    if (v < 0 || v >= n)
      bad(where + " refers to vertex " + std::to_string(v) + ", outside 0.." +
          std::to_string(n - 1));
  };
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const Triangle& tri = triangles[t];
    for (int v : tri) check(v, "triangle " + std::to_string(t));
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0])
      bad("triangle " + std::to_string(t) + " uses vertex " +
          std::to_string(tri[0] == tri[1] || tri[0] == tri[2] ? tri[0] : tri[1]) +
          " twice: a triangle needs three different vertices");
  }
  if (!uvs.empty() && static_cast<int>(uvs.size()) != n)
    bad("model has " + std::to_string(uvs.size()) + " UVs for " + std::to_string(n) + " vertices");
  if (!regions.empty() && regions.size() != triangles.size())
    bad("model has " + std::to_string(regions.size()) + " regions for " +
        std::to_string(triangles.size()) + " triangles");
  for (const auto& [point, vs] : fdp) {
    if (vs.empty()) bad("FDP point " + point + " has no vertices");
    for (int v : vs) check(v, "FDP point " + point);
  }
  for (int v : mouth_loop) check(v, "mouth loop");
  for (const auto& loop : eye_loops)
    for (int v : loop) check(v, "eye loop");
  for (int v : anchors) check(v, "anchor");
  for (const auto& [fap, ds] : drives) {
    if (fap < 3 || fap > kNumFaps)
      bad("drives name FAP " + std::to_string(fap) + ", outside 3..68");
    for (const FapDrive& d : ds) check(d.vertex, "FAP " + std::to_string(fap) + " drive");
  }
  // A model with the FDP points FAPU are measured between must give each a length: FDP
  // points on one spot would make every FAP's motion 0/0.
  std::optional<Fapu> units;
  try {
    units = fapu();
  } catch (const Error&) {  // lacks the points: a mesh that FAPs do not animate
  }
  if (units && !(units->es0 > 0 && units->ens0 > 0 && units->mns0 > 0 && units->mw0 > 0 &&
                 units->irisd0 > 0))
    bad("model's FAPU are not all positive (ES0 " + std::to_string(units->es0) + ", ENS0 " +
        std::to_string(units->ens0) + ", MNS0 " + std::to_string(units->mns0) + ", MW0 " +
        std::to_string(units->mw0) + ", IRISD0 " + std::to_string(units->irisd0) +
        "): do FDP points coincide?");
}

std::vector<std::array<int, 2>> mesh_edges(const std::vector<Triangle>& triangles) {
  std::vector<std::array<int, 2>> edges;
  edges.reserve(triangles.size() * 3);
  for (const Triangle& t : triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (a != b) edges.push_back({std::min(a, b), std::max(a, b)});
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}

EdgeTriangles edge_triangles(const std::vector<Triangle>& triangles) {
  EdgeTriangles out;
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      out[std::minmax(triangles[t][k], triangles[t][(k + 1) % 3])].push_back(static_cast<int>(t));
  return out;
}

Vertices vertex_normals(const Vertices& shape, const std::vector<Triangle>& triangles) {
  Vertices normals = Vertices::Zero(shape.rows(), 3);
  for (const Triangle& t : triangles) {
    const Eigen::Vector3d a = shape.row(t[0]), b = shape.row(t[1]), c = shape.row(t[2]);
    const Eigen::Vector3d n = (b - a).cross(c - a);  // length: twice the area
    for (int v : t) normals.row(v) += n.transpose();
  }
  for (Eigen::Index v = 0; v < normals.rows(); ++v) {
    const double len = normals.row(v).norm();
    if (len > 0)
      normals.row(v) /= len;
    else
      normals.row(v) = Eigen::RowVector3d(0, 0, 1);
  }
  return normals;
}

}  // namespace fapkit
