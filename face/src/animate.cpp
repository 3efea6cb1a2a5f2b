#include "fapkit/face/animate.h"

#include <algorithm>
#include <set>

#include "fapkit/base/error.h"

namespace fapkit {

FaceAnimator::FaceAnimator(const FaceModel& model, AnimationMode mode)
    : model_(model),
      mode_(mode),
      fapu_(model.fapu()),
      fields_(kNumFaps),
      has_field_(kNumFaps, false) {
  const int n = model_.vertex_count();
  if (mode_ == AnimationMode::AnimationUnits && !model_.has_animation_units)
    throw Error("model '" + model_.name + "' has no animation units of its own");

  if (auto p = model_.fdp_position("7.1")) {
    pivot_ = *p;
  } else {
    pivot_ = model_.vertices.colwise().mean().transpose();
    pivot_.z() = model_.vertices.col(2).minCoeff();
  }

  // Per FAP, the driven vertices and their displacement per FAP unit value.
  std::vector<std::vector<FapDrive>> drives(kNumFaps);
  for (int fap = 3; fap <= kNumFaps; ++fap) {
    drives[fap - 1] = model_.drives_for(fap);
    const double unit = fapu_.unit(fap_info(fap).unit);
    for (FapDrive& d : drives[fap - 1]) d.per_unit *= unit;
  }

  if (mode_ == AnimationMode::AnimationUnits) {
    for (int fap = 3; fap <= kNumFaps; ++fap) {
      if (drives[fap - 1].empty()) continue;
      Vertices f = Vertices::Zero(n, 3);
      for (const FapDrive& d : drives[fap - 1]) f.row(d.vertex) += d.per_unit.transpose();
      fields_[fap - 1] = std::move(f);
      has_field_[fap - 1] = true;
    }
    return;
  }

  // Deformation: every control vertex is a hard pull; a FAP's field moves its own and
  // holds the others still.
  std::set<int> controls(model_.anchors.begin(), model_.anchors.end());
  for (const auto& [name, vs] : model_.fdp) controls.insert(vs.begin(), vs.end());
  for (const auto& ds : drives)
    for (const FapDrive& d : ds) controls.insert(d.vertex);
  std::vector<Pull> pulls;
  std::vector<int> row_of(n, -1);
  for (int v : controls) {
    row_of[v] = static_cast<int>(pulls.size());
    pulls.push_back({v});
  }
  const SpringMesh mesh(model_.vertices, model_.triangles);
  const Deformer deformer(mesh, pulls);
  for (int fap = 3; fap <= kNumFaps; ++fap) {
    if (drives[fap - 1].empty()) continue;
    Vertices targets = Vertices::Zero(static_cast<Eigen::Index>(pulls.size()), 3);
    for (const FapDrive& d : drives[fap - 1])
      targets.row(row_of[d.vertex]) += d.per_unit.transpose();
    fields_[fap - 1] = deformer.solve(targets);
    has_field_[fap - 1] = true;
  }
}

const Vertices& FaceAnimator::field(int fap) const {
  const FapInfo& info = fap_info(fap);
  if (!has_field_[info.number - 1])
    throw Error("FAP " + std::to_string(fap) + " (" + std::string(info.name) +
                ") does not move model '" + model_.name + "'");
  return fields_[info.number - 1];
}

bool FaceAnimator::has_field(int fap) const { return has_field_[fap_info(fap).number - 1]; }

Vertices FaceAnimator::deform(const FapFrame& frame) const {
  Vertices v = model_.vertices;
  for (int fap = 3; fap <= kNumFaps; ++fap)
    if (frame.has(fap) && has_field_[fap - 1] && frame.get(fap) != 0)
      v.noalias() += static_cast<double>(frame.get(fap)) * fields_[fap - 1];
  return v;
}

Eigen::Matrix3d FaceAnimator::head_rotation(const FapFrame& frame) const {
  auto angle = [&](int fap) {
    return frame.has(fap) ? static_cast<double>(frame.get(fap)) * fap_info(fap).sign * 1e-5 : 0.0;
  };
  // Pitch (down = +x rotation), yaw (to the face's left = +y), roll (to its right = +z),
  // applied in that order.
  return (Eigen::AngleAxisd(angle(50), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(angle(49), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(angle(48), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Vertices FaceAnimator::shape(const FapFrame& frame) const {
  Vertices v = deform(frame);
  if (!(frame.has(48) || frame.has(49) || frame.has(50))) return v;
  const Eigen::Matrix3d r = head_rotation(frame);
  const Eigen::RowVector3d c = pivot_.transpose();
  for (Eigen::Index i = 0; i < v.rows(); ++i) v.row(i) = (v.row(i) - c) * r.transpose() + c;
  return v;
}

}  // namespace fapkit
