#include "track_model_impl.h"

namespace fapkit {

Points2 ModelTracker::Impl::shape(const Eigen::VectorXd& th) const {
  const Eigen::VectorXd xy = fields * th.segment(kPose, K), z = depth_fields * th.segment(kPose, K);
  const Eigen::Matrix3d R = rotation(th(3), th(4), th(5))[0];
  const double scale = 1 + th(2);
  Points2 out(n, 2);
  for (int v = 0; v < n; ++v) {
    const Eigen::Vector3d p = R * deformed(v, xy, z);
    out(v, 0) = center.x() + th(0) + scale * p.x();
    out(v, 1) = center.y() + th(1) + scale * p.y();
  }
  return out;
}

Eigen::MatrixXd ModelTracker::Impl::jacobian(const Eigen::VectorXd& th) const {
  const int D = dims();
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(2 * n + kPhoto, D);
  const Eigen::VectorXd xy = fields * th.segment(kPose, K), z = depth_fields * th.segment(kPose, K);
  const auto R = rotation(th(3), th(4), th(5));
  const double scale = 1 + th(2);
  // Each FAP's field seen through the pose: rows 2v, 2v + 1 of s Π R D_k.
  const Eigen::Matrix<double, 2, 3> SR = scale * R[0].topRows<2>();
  for (int v = 0; v < n; ++v) {
    const Eigen::Vector3d u = deformed(v, xy, z);
    const Eigen::Vector3d p = R[0] * u;
    B(2 * v, 0) = 1;
    B(2 * v + 1, 1) = 1;
    B(2 * v, 2) = p.x();
    B(2 * v + 1, 2) = p.y();
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d d = scale * (R[1 + a] * u);
      B(2 * v, 3 + a) = d.x();
      B(2 * v + 1, 3 + a) = d.y();
    }
    for (int k = 0; k < K; ++k) {
      const Eigen::Vector2d f =
          SR * Eigen::Vector3d(fields(2 * v, k), fields(2 * v + 1, k), depth_fields(v, k));
      B(2 * v, kPose + k) = f.x();
      B(2 * v + 1, kPose + k) = f.y();
    }
  }
  for (int c = 0; c < kPhoto; ++c) B(2 * n + c, photo() + c) = 1;
  return B;
}

void ModelTracker::Impl::build_samples(const Level (&levels)[kLevels], const FaceModel& model) {
  for (int l = 0; l < kLevels; ++l) {
    const double s = 1.0 / (1 << l);
    const int step = o.sample_step;
    for (std::size_t t = 0; t < model.triangles.size(); ++t) {
      if (!model.regions.empty() && model.regions[t] == Region::Eye) continue;
      const Triangle& tri = model.triangles[t];
      const Eigen::Vector2d a = s * neutral.row(tri[0]).transpose(),
                            b = s * neutral.row(tri[1]).transpose(),
                            c = s * neutral.row(tri[2]).transpose();
      const double det = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
      if (std::abs(det) < 0.5) continue;
      const int x0 = static_cast<int>(std::ceil(std::min({a.x(), b.x(), c.x()})));
      const int x1 = static_cast<int>(std::floor(std::max({a.x(), b.x(), c.x()})));
      const int y0 = static_cast<int>(std::ceil(std::min({a.y(), b.y(), c.y()})));
      const int y1 = static_cast<int>(std::floor(std::max({a.y(), b.y(), c.y()})));
      for (int y = y0 - y0 % step; y <= y1; y += step)
        for (int x = x0 - x0 % step; x <= x1; x += step) {
          const Eigen::Vector2d p(x, y);
          const double w1 = ((p - a).x() * (c - a).y() - (p - a).y() * (c - a).x()) / det;
          const double w2 = ((b - a).x() * (p - a).y() - (b - a).y() * (p - a).x()) / det;
          const double w0 = 1 - w1 - w2;
          if (w0 < 0 || w1 < 0 || w2 < 0) continue;
          double v = 0, dx = 0, dy = 0;
          const Level& lv = levels[l];
          if (!sample_at(lv, x - lv.origin.x, y - lv.origin.y, v, dx, dy)) continue;
          if (std::hypot(dx, dy) < o.min_gradient) continue;  // flat: says nothing about motion
          const Eigen::Vector2d at = (p / s - center) / light_scale;
          samples[l].push_back(
              {static_cast<int>(t),
               {tri[0], tri[1], tri[2]},
               {static_cast<float>(w0), static_cast<float>(w1), static_cast<float>(w2)},
               static_cast<float>(v),
               {static_cast<float>(at.x()), static_cast<float>(at.y())}});
        }
    }
  }
  build_stencils(levels, model);
  std::vector<std::array<int, 2>> pairs;
  for (const Triangle& t : model.triangles)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (t[i] <= t[j]) pairs.push_back({t[i], t[j]});
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  blocks = pairs;
}

void ModelTracker::Impl::build_stencils(const Level (&levels)[kLevels], const FaceModel& model) {
  HeadOptions ho;
  ho.closed_head = false;  // the face alone
  // Flat (TrackOptions::smooth_surface false): no refined face, every sample on its triangle.
  const HeadMesh head = o.smooth_surface ? build_head(model, ho) : HeadMesh{};
  const int fv = head.face_vertices;
  const Eigen::SparseMatrix<double, Eigen::RowMajor> rows =
      fv > 0 ? Eigen::SparseMatrix<double, Eigen::RowMajor>(head.from_control.topRows(fv))
             : Eigen::SparseMatrix<double, Eigen::RowMajor>(0, n);
  const Eigen::MatrixXd refined = rows * Eigen::MatrixXd(neutral);  // fv × 2, pixels
  for (int l = 0; l < kLevels; ++l) {
    const double s = 1.0 / (1 << l);
    const Level& lv = levels[l];
    // Which refined triangle covers each pixel of the level (its index + 1; 0: none).
    cv::Mat owner = cv::Mat::zeros(lv.image.rows, lv.image.cols, CV_32S);
    for (std::size_t t = 0; t < head.triangles.size(); ++t) {
      const HeadPart part = head.parts[t];
      if (part != HeadPart::Skin && part != HeadPart::Lip) continue;
      const Triangle& tri = head.triangles[t];
      if (tri[0] >= fv || tri[1] >= fv || tri[2] >= fv) continue;
      cv::Point pts[3];
      for (int i = 0; i < 3; ++i)
        pts[i] = {static_cast<int>(std::lround(s * refined(tri[i], 0) - lv.origin.x)),
                  static_cast<int>(std::lround(s * refined(tri[i], 1) - lv.origin.y))};
      cv::fillConvexPoly(owner, pts, 3, cv::Scalar(static_cast<int>(t) + 1));
    }
    stencil_start[l].assign(1, 0);
    stencils[l].clear();
    std::vector<std::pair<int, double>> acc;
    for (const Sample& q : samples[l]) {
      const Eigen::Vector2d p = q.b[0] * neutral.row(q.v[0]).transpose() +
                                q.b[1] * neutral.row(q.v[1]).transpose() +
                                q.b[2] * neutral.row(q.v[2]).transpose();  // full-resolution pixels
      const int cx = static_cast<int>(std::lround(s * p.x() - lv.origin.x));
      const int cy = static_cast<int>(std::lround(s * p.y() - lv.origin.y));
      acc.clear();
      bool placed = false;
      if (cx >= 0 && cy >= 0 && cx < owner.cols && cy < owner.rows)
        if (const int id = owner.at<int>(cy, cx); id > 0) {
          const Triangle& tri = head.triangles[static_cast<std::size_t>(id - 1)];
          const Eigen::Vector2d a = refined.row(tri[0]).transpose(),
                                b = refined.row(tri[1]).transpose(),
                                c = refined.row(tri[2]).transpose();
          Eigen::Matrix2d m;
          m << b - a, c - a;
          if (std::abs(m.determinant()) > 1e-9) {
            const Eigen::Vector2d w = m.inverse() * (p - a);
            const double bw[3] = {1 - w.sum(), w(0), w(1)};
            if (std::min({bw[0], bw[1], bw[2]}) > -0.5) {  // the pixel's rounding: nearly inside
              for (int i = 0; i < 3; ++i)
                for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(rows, tri[i]);
                     it; ++it)
                  acc.emplace_back(static_cast<int>(it.col()), bw[i] * it.value());
              placed = true;
            }
          }
        }
      if (!placed)
        for (int i = 0; i < 3; ++i) acc.emplace_back(q.v[i], q.b[i]);
      std::sort(acc.begin(), acc.end());
      for (std::size_t i = 0; i < acc.size();) {
        double w = 0;
        const int v = acc[i].first;
        for (; i < acc.size() && acc[i].first == v; ++i) w += acc[i].second;
        if (std::abs(w) > 1e-6) stencils[l].push_back({v, static_cast<float>(w)});
      }
      stencil_start[l].push_back(static_cast<std::uint32_t>(stencils[l].size()));
    }
  }
}

Eigen::MatrixXd ModelTracker::Impl::vertex_hessian_times(const Eigen::MatrixXd& B) const {
  const int D = static_cast<int>(B.cols());
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const RowMajor Br = B;
  RowMajor HBr = RowMajor::Zero(2 * n + kPhoto, D);
  auto add_block = [&](int to, int from) {
    const double h00 = HP(2 * to, 2 * from), h01 = HP(2 * to, 2 * from + 1),
                 h10 = HP(2 * to + 1, 2 * from), h11 = HP(2 * to + 1, 2 * from + 1);
    const double* bx = Br.row(2 * from).data();
    const double* by = Br.row(2 * from + 1).data();
    double* ox = HBr.row(2 * to).data();
    double* oy = HBr.row(2 * to + 1).data();
    for (int c = 0; c < D; ++c) {
      ox[c] += h00 * bx[c] + h01 * by[c];
      oy[c] += h10 * bx[c] + h11 * by[c];
    }
  };
  for (const auto& [u, v] : blocks) {
    add_block(u, v);
    if (u != v) add_block(v, u);
  }
  Eigen::MatrixXd HB = HBr;
  HB.middleRows(0, 2 * n).noalias() +=
      HP.block(0, 2 * n, 2 * n, kPhoto) * B.middleRows(2 * n, kPhoto);
  HB.middleRows(2 * n, kPhoto).noalias() += HP.middleRows(2 * n, kPhoto) * B;
  return HB;
}

void ModelTracker::Impl::add_landmark_term(const Points2& P) {
  if (landmarks.empty()) return;
  const double stiff = o.landmark_weight * landmark_trust * HP.diagonal().head(2 * n).mean();
  const double c2 = landmark_noise_px * landmark_noise_px;
  for (const auto& [v, target] : landmarks) {
    const double rx = P(v, 0) - target.x(), ry = P(v, 1) - target.y();
    const double w = stiff / (1 + (rx * rx + ry * ry) / c2);
    HP(2 * v, 2 * v) += w;
    HP(2 * v + 1, 2 * v + 1) += w;
    gP(2 * v) += w * rx;
    gP(2 * v + 1) += w * ry;
  }
}

// The residuals of the samples of level `l` against the shape `P`, and their image gradients.
void ModelTracker::Impl::residuals(const Level& lv, int l, const Points2& P, Residuals& r) const {
  const double s = 1.0 / (1 << l);
  const std::vector<Sample>& S = samples[l];
  r.res.assign(S.size(), 0);
  r.gx.assign(S.size(), 0);
  r.gy.assign(S.size(), 0);
  r.valid.assign(S.size(), 0);
  const double gain = 1 + theta(photo()), bias = theta(photo() + 1);
  const Light slope = theta.segment<kLight>(photo() + 2);
  for (std::size_t j = 0; j < S.size(); ++j) {
    const Sample& q = S[j];
    double px = 0, py = 0;
    for (std::uint32_t k = stencil_start[l][j]; k < stencil_start[l][j + 1]; ++k) {
      const Stencil& w = stencils[l][k];
      px += w.weight * P(w.vertex, 0), py += w.weight * P(w.vertex, 1);
    }
    const double x = s * px - lv.origin.x, y = s * py - lv.origin.y;
    double v = 0, dx = 0, dy = 0;
    r.valid[j] = sample_at(lv, x, y, v, dx, dy);
    r.res[j] = r.valid[j] ? v - ((gain + slope.dot(light_at(q))) * q.t + bias) : 0;
    r.gx[j] = static_cast<float>(dx * s);
    r.gy[j] = static_cast<float>(dy * s);
  }
  hide_overlapped(l, P, r.valid);
}

// Normal equations in vertex space, H_P (2N + 2)² and g_P, summed triangle by triangle
// (its three vertices' x, y, then the light's kPhoto terms), each sample weighted by Tukey's
// biweight with cut-off `k`. Returns the weighted RMS residual.
double ModelTracker::Impl::accumulate(const std::vector<Sample>& S, const Residuals& rs, double k) {
  HP.setZero(2 * n + kPhoto, 2 * n + kPhoto);
  gP.setZero(2 * n + kPhoto);
  double wsum = 0, r2 = 0;
  constexpr int kT = 6 + kPhoto;
  Eigen::Matrix<double, kT, kT> Ht;
  Eigen::Matrix<double, kT, 1> gt;
  auto flush = [&](const Sample& q) {
    Ht.triangularView<Eigen::StrictlyUpper>() = Ht.transpose();
    int idx[kT];
    for (int i = 0; i < 3; ++i) idx[2 * i] = 2 * q.v[i], idx[2 * i + 1] = 2 * q.v[i] + 1;
    for (int c = 0; c < kPhoto; ++c) idx[6 + c] = 2 * n + c;
    for (int u = 0; u < kT; ++u) {
      gP(idx[u]) += gt(u);
      for (int v = 0; v < kT; ++v) HP(idx[u], idx[v]) += Ht(u, v);
    }
  };
  Ht.setZero();
  gt.setZero();
  for (std::size_t j = 0; j < S.size(); ++j) {
    const Sample& q = S[j];
    if (j > 0 && q.tri != S[j - 1].tri) {
      flush(S[j - 1]);
      Ht.setZero();
      gt.setZero();
    }
    if (!rs.valid[j]) continue;
    const double r = rs.res[j];
    // Tukey's biweight: what does not match at all (an occluder) has no say.
    const double z = r / k;
    if (z * z >= 1) continue;
    const double w = (1 - z * z) * (1 - z * z);
    wsum += w;
    r2 += w * r * r;
    Eigen::Matrix<double, kT, 1> J;
    for (int i = 0; i < 3; ++i) J(2 * i) = q.b[i] * rs.gx[j], J(2 * i + 1) = q.b[i] * rs.gy[j];
    J(6) = -q.t;
    J(7) = -1;
    J.tail<kLight>() = -q.t * light_at(q);
    Ht.selfadjointView<Eigen::Lower>().rankUpdate(J, w);
    gt.noalias() += (w * r) * J;
  }
  if (!S.empty()) flush(S.back());
  return std::sqrt(r2 / std::max(wsum, 1.0));
}

// The pulls beside the appearance: detected landmarks when anchoring (every level), the
// landmark term, and at full resolution the inner lips to the mouth's opening.
void ModelTracker::Impl::add_pulls(int l, const Points2& P) {
  // Each vertex to its point with `stiff` on both coordinates.
  const auto pull = [&](const std::vector<std::pair<int, Eigen::Vector2d>>& targets, double stiff) {
    for (const auto& [v, target] : targets) {
      HP(2 * v, 2 * v) += stiff;
      HP(2 * v + 1, 2 * v + 1) += stiff;
      gP(2 * v) += stiff * (P(v, 0) - target.x());
      gP(2 * v + 1) += stiff * (P(v, 1) - target.y());
    }
  };
  if (!anchors.empty())
    pull(anchors, o.anchor_weight * landmark_trust * HP.diagonal().head(2 * n).mean());
  add_landmark_term(P);
  if (l == 0 && !lip_targets.empty()) {
    const double stiff = o.lip_weight * HP.diagonal().head(2 * n).mean();
    for (const LipTarget& t : lip_targets) {
      HP(2 * t.vertex + 1, 2 * t.vertex + 1) += stiff;
      gP(2 * t.vertex + 1) += stiff * (P(t.vertex, 1) - t.y);
    }
  }
  if (l == 0 && !corner_targets.empty())
    pull(corner_targets, o.lip_weight * HP.diagonal().head(2 * n).mean());
}

// The Gauss–Newton step on the parameters from the vertex-space normal equations (B: the
// parameters' Jacobian), with a weak prior pulling the FAP values towards 0: a direction
// the image cannot see (a FAP under a flat patch, two FAPs that cancel where there are
// samples) goes back to rest instead of running on at the last frame's speed; the rest it
// biases by about `prior` of their value.
Eigen::VectorXd ModelTracker::Impl::step_of(const Eigen::MatrixXd& B) const {
  const Eigen::MatrixXd HB = vertex_hessian_times(B);
  Eigen::MatrixXd H = B.transpose() * HB;
  Eigen::VectorXd grad = B.transpose() * gP;
  const double fap_curvature = H.diagonal().segment(kPose, K).mean();
  for (int d = kPose; d < kPose + K; ++d) {
    const double c = o.prior * H(d, d) + 1e-6 * fap_curvature;
    H(d, d) += c;
    grad(d) += c * theta(d);
  }
  // Where the lips meet, the inner and the outer contour's corners are one point of skin
  // a millimetre or two apart: a pull on the difference of their FAPs (12 and 59, 6 and
  // 53, …), in FAP units, keeps the inner corner, a sliver the image hardly shows, with
  // the outer one.
  // Likewise the two eyes' lids: blinks and the expressions' lid actions are bilateral, and
  // a pitched head foreshortens the lids, which one eye's sliver of image can take for a lid
  // moving on its own. Their pull is as strong as the less seen lid's curvature, not the
  // mean of the two: a wink is seen on one eye only, and pulled by the mean, the other
  // eye's still lid held it shut (one upper lid closed by 250 came back as 6; now 84).
  for (const auto& [i, j, weight, by_weaker] : twins) {
    const int a = kPose + i, b = kPose + j;
    const double pa = peak[i], pb = peak[j];
    const double ha = H(a, a) * pa * pa, hb = H(b, b) * pb * pb;  // in FAP units
    const double c = weight * (by_weaker ? std::min(ha, hb) : 0.5 * (ha + hb));
    const double u = theta(a) / pa - theta(b) / pb;
    H(a, a) += c / (pa * pa);
    H(b, b) += c / (pb * pb);
    H(a, b) -= c / (pa * pb);
    H(b, a) -= c / (pa * pb);
    grad(a) += c * u / pa;
    grad(b) -= c * u / pb;
  }
  return bounded_step(H, grad);
}

// −H⁻¹ g, with each FAP the step would carry out of its bounds (what a face can do,
// fapkit/fap/human_range.h; unidirectional ones not below 0) held at the bound it crosses
// and the rest solved again given that: clamped only afterwards, the others would keep
// what they took on to balance it.
Eigen::VectorXd ModelTracker::Impl::bounded_step(const Eigen::MatrixXd& H,
                                                 const Eigen::VectorXd& grad) const {
  Eigen::VectorXd step = -H.ldlt().solve(grad);
  std::vector<char> held(static_cast<std::size_t>(K), 0);
  for (int round = 0; round < 4; ++round) {
    bool crossed = false;
    for (int c = 0; c < K; ++c) {
      const double to = theta(kPose + c) + step(kPose + c);
      if (!held[static_cast<std::size_t>(c)] && (to < lo[c] || to > hi[c])) {
        held[static_cast<std::size_t>(c)] = 1;
        crossed = true;
      }
    }
    if (!crossed) break;
    std::vector<Eigen::Index> free_dims, held_dims;
    for (Eigen::Index d = 0; d < H.rows(); ++d) {
      const bool h = d >= kPose && d < kPose + K && held[static_cast<std::size_t>(d - kPose)];
      (h ? held_dims : free_dims).push_back(d);
    }
    Eigen::VectorXd fixed(static_cast<Eigen::Index>(held_dims.size()));
    for (std::size_t i = 0; i < held_dims.size(); ++i) {
      const int c = static_cast<int>(held_dims[i] - kPose);
      fixed(static_cast<Eigen::Index>(i)) =
          std::clamp(theta(kPose + c) + step(kPose + c), lo[c], hi[c]) - theta(kPose + c);
    }
    const Eigen::MatrixXd Hff = H(free_dims, free_dims);
    const Eigen::VectorXd rhs = -(grad(free_dims) + H(free_dims, held_dims) * fixed);
    const Eigen::VectorXd free_step = Hff.ldlt().solve(rhs);
    for (std::size_t i = 0; i < free_dims.size(); ++i)
      step(free_dims[i]) = free_step(static_cast<Eigen::Index>(i));
    for (std::size_t i = 0; i < held_dims.size(); ++i)
      step(held_dims[i]) = fixed(static_cast<Eigen::Index>(i));
  }
  return step;
}

double ModelTracker::Impl::align(const Level& lv, int l, int iterations) {
  const double s = 1.0 / (1 << l);
  Residuals rs;
  double rms = 0;
  for (int it = 0; it < iterations; ++it) {
    const Points2 P = shape(theta);
    residuals(lv, l, P, rs);
    // Robust scale: MAD of the valid residuals, from a histogram of 1/16 grey level
    // (a selection over every sample, each iteration, cost a tenth of the frame).
    const double mad = median_abs(rs.res, rs.valid);
    if (!std::isfinite(mad)) return mad;  // too few samples seen
    rms = accumulate(samples[l], rs, o.tukey_c * std::max(1.4826 * mad, 0.5));
    add_pulls(l, P);
    const Eigen::MatrixXd B = jacobian(theta);
    const Eigen::VectorXd step = step_of(B);
    if (!step.allFinite()) break;
    theta += step;
    // Within what a face can do (fapkit/fap/human_range.h), and unidirectional FAPs do
    // not go negative.
    for (int c = 0; c < K; ++c) theta(kPose + c) = std::clamp(theta(kPose + c), lo[c], hi[c]);
    // Converged when no vertex moves by more than a hundredth of a pixel (at this level).
    const Eigen::VectorXd moved = B.topRows(2 * n) * step;
    if (moved.cwiseAbs().maxCoeff() * s < o.converged_px) break;
  }
  return rms;
}

void ModelTracker::Impl::make_membrane(const FaceModel& model) {
  std::vector<Eigen::Triplet<double>> t;
  for (const auto& [u, v] : mesh_edges(model.triangles))
    for (int c = 0; c < 2; ++c) {
      const int a = 2 * u + c, b = 2 * v + c;
      t.emplace_back(a, a, 1.0);
      t.emplace_back(b, b, 1.0);
      t.emplace_back(a, b, -1.0);
      t.emplace_back(b, a, -1.0);
    }
  for (int i = 0; i < 2 * n; ++i) t.emplace_back(i, i, 0.05);  // and weakly to 0
  membrane.resize(2 * n, 2 * n);
  membrane.setFromTriplets(t.begin(), t.end());
}

// The 2N × 2N system of the offsets, lower triangle: H_P's vertex blocks (the vertex
// pairs sharing a triangle: the membrane's pattern too), the membrane, the pull to the
// last frame's offsets on the diagonal.
Eigen::SparseMatrix<double> ModelTracker::Impl::local_system(double stiff, double still) const {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(4 * blocks.size());
  for (const auto& [u, v] : blocks)
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) {
        const int r = 2 * v + b, c = 2 * u + a;  // v ≥ u: below the diagonal
        if (u == v && r < c) continue;
        t.emplace_back(r, c, HP(r, c) + stiff * membrane.coeff(r, c) + (r == c ? still : 0.0));
      }
  Eigen::SparseMatrix<double> A(2 * n, 2 * n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

double ModelTracker::Impl::refine_local(const Level& lv, int iterations,
                                        const Points2& local_before) {
  Residuals rs;
  double rms = 0;
  const auto N2 = static_cast<Eigen::Index>(2 * n);
  for (int it = 0; it < iterations; ++it) {
    const Points2 P = tracked();
    residuals(lv, 0, P, rs);
    const double mad = median_abs(rs.res, rs.valid);
    if (!std::isfinite(mad)) return mad;
    rms = accumulate(samples[0], rs, o.tukey_c * std::max(1.4826 * mad, 0.5));
    add_pulls(0, P);
    const double curvature = HP.diagonal().head(N2).mean();
    const double stiff = o.local_stiffness * curvature, still = o.local_temporal * curvature;
    Eigen::VectorXd d(N2), since(N2);
    for (int v = 0; v < n; ++v)
      for (int c = 0; c < 2; ++c)
        d(2 * v + c) = local(v, c), since(2 * v + c) = local(v, c) - local_before(v, c);
    const Eigen::SparseMatrix<double> A = local_system(stiff, still);
    if (!local_pattern_known) local_solver.analyzePattern(A), local_pattern_known = true;
    local_solver.factorize(A);
    if (local_solver.info() != Eigen::Success) break;
    const Eigen::VectorXd step =
        -local_solver.solve(gP.head(N2) + stiff * (membrane * d) + still * since);
    if (!step.allFinite()) break;
    for (int v = 0; v < n; ++v) local(v, 0) += step(2 * v), local(v, 1) += step(2 * v + 1);
    if (step.cwiseAbs().maxCoeff() < o.converged_px) break;
  }
  return rms;
}

ModelTracker::ModelTracker(const FaceModel& model, const FittedFace& init,
                           const cv::Mat& first_grey, const TrackOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.o = options;
  m.n = model.vertex_count();
  m.neutral = init.positions.leftCols(2);
  m.center = m.neutral.colwise().mean().transpose();
  // Deformation columns: the FAPs encode solves for, on this fitted face, in pixels.
  const FaceModel fitted = init.as_model(model);
  const FaceAnimator animator(fitted);
  std::vector<Eigen::VectorXd> cols, depth_cols;
  for (const int fap : observable_faps(model)) {
    if (!animator.has_field(fap)) continue;
    const Vertices& f = animator.field(fap);  // y-up image frame, pixels per FAP unit
    Eigen::VectorXd c(2 * m.n);
    for (int v = 0; v < m.n; ++v) c(2 * v) = f(v, 0), c(2 * v + 1) = -f(v, 1);
    const double peak = c.cwiseAbs().maxCoeff();
    if (!(peak > 0)) continue;
    m.faps.push_back(fap);
    m.peak.push_back(peak);
    cols.push_back(c / peak);
    depth_cols.push_back(f.col(2) / peak);
  }
  m.K = static_cast<int>(cols.size());
  for (int k = 0; k < m.K; ++k) {  // θ is in units of each field's peak
    const HumanRange r = human_range(m.faps[k]);
    m.lo.push_back(fap_info(m.faps[k]).bidirectional ? r.lo * m.peak[k] : 0.0);
    m.hi.push_back(r.hi * m.peak[k]);
  }
  for (int k = 0; k < m.K; ++k)
    for (int j = 0; j < m.K; ++j) {
      const int a = m.faps[k], b = m.faps[j];
      // the inner lip corners' FAPs (6, 7, 12, 13) and the outer's (53, 54, 59, 60)
      if ((a == 6 || a == 7 || a == 12 || a == 13) && b == a + 47)
        m.twins.push_back({k, j, m.o.lip_coupling, false});
      // the upper lids (19, 20) and the lower (21, 22)
      if ((a == 19 || a == 21) && b == a + 1) m.twins.push_back({k, j, m.o.lid_coupling, true});
    }
  m.fields.resize(2 * m.n, m.K);
  m.depth_fields.resize(m.n, m.K);
  for (int k = 0; k < m.K; ++k) m.fields.col(k) = cols[k], m.depth_fields.col(k) = depth_cols[k];
  m.depth = init.positions.col(2);
  m.center_z = m.depth.mean();
  m.light_scale =
      std::max(1.0, std::sqrt((m.neutral.rowwise() - m.center.transpose()).squaredNorm() /
                              static_cast<double>(m.n)));
  m.theta = Eigen::VectorXd::Zero(m.dims());
  Level levels[kLevels];
  make_levels(first_grey, region_of(m.neutral, first_grey.size(), 8), levels);
  m.find_slit(model);
  m.build_samples(levels, model);
  m.find_slit_samples();
  m.find_lip_pairs(model, levels[0]);
  m.find_corners(model, levels[0]);
  m.local = Points2::Zero(m.n, 2);
  if (m.o.local_iterations > 0) m.make_membrane(model);
  if (m.samples[0].size() < 100)
    throw Error("the fitted face covers too little textured image to track (" +
                std::to_string(m.samples[0].size()) + " samples)");
}

ModelTracker::~ModelTracker() = default;

Points2 ModelTracker::update(const cv::Mat& grey, double* residual, bool* lost,
                             const std::vector<std::pair<int, Eigen::Vector2d>>* anchors,
                             const std::vector<std::pair<int, Eigen::Vector2d>>* landmarks,
                             double noise_px, double trust, bool* overruled,
                             std::optional<Points2>* alone) {
  Impl& m = *impl_;
  const Eigen::VectorXd before = m.theta;
  const Points2 local_before = m.local;
  // Only the face and a margin for its motion since the last frame.
  const Eigen::VectorXd start =
      m.previous.size() == m.theta.size()
          ? Eigen::VectorXd(m.theta + m.o.velocity * (m.theta - m.previous))
          : m.theta;
  const cv::Rect roi = region_of(m.shape(start), grey.size(), m.o.search_margin);
  if (roi.width < 16 || roi.height < 16) {  // the face has left the image: held where it was
    if (lost) *lost = true;
    if (residual) *residual = 0;
    return m.tracked();
  }
  Level levels[kLevels];
  make_levels(grey, roi, levels);
  const auto solve = [&](bool pulled) {
    m.theta = before, m.local = local_before;
    m.anchors = pulled && anchors ? *anchors : std::vector<std::pair<int, Eigen::Vector2d>>{};
    m.landmarks = pulled && landmarks ? *landmarks : std::vector<std::pair<int, Eigen::Vector2d>>{};
    m.landmark_noise_px = std::max(noise_px, 0.25);
    m.landmark_trust = trust;
    // Start where the face would be at the last frame's speed (the photometric terms stay).
    m.theta.head(m.photo()) = start.head(m.photo());
    double rms = 0;
    for (int l = kLevels - 1; l >= 0; --l) {
      if (l == 0) m.measure_lips(levels[0], m.shape(m.theta));
      if (l == 0) m.measure_corners(levels[0], m.shape(m.theta));
      rms = m.align(levels[l], l, m.o.iterations);
    }
    if (m.o.local_iterations > 0 && std::isfinite(rms)) {
      const double refined = m.refine_local(levels[0], m.o.local_iterations, local_before);
      if (std::isfinite(refined)) rms = refined;
    }
    // Not the face any more (a black frame, a cut, a hand over all of it): the light it
    // would take is implausible or nothing matches.
    const double gain = 1 + m.theta(m.photo());
    const bool gone = !(gain > 0.5 && gain < 2 && rms < m.o.lost_residual) || !m.theta.allFinite();
    return std::pair{rms, gone};
  };
  auto [rms, gone] = solve(true);
  // A second solve on the appearance alone: where the pulled face is not seen; where asked
  // (`alone`), to measure the landmarks against; and, once their measured noise has
  // risen (trust below ½), where the pull lifts the residual well above the usual (1.5 ×
  // and 2 grey levels). Kept where the pulled face is lost, or, for a distrusted source,
  // where it matches the image twice as well.
  const bool pulled = (anchors && !anchors->empty()) || (landmarks && !landmarks->empty());
  const bool distrusted = trust < 0.5;
  constexpr double kRise = 2;  // grey levels: a rise above the usual worth a second look
  const bool risen =
      m.usual_rms > 0 && rms > std::max(m.o.anchor_residual * m.usual_rms, m.usual_rms + kRise);
  if (overruled) *overruled = false;
  if (pulled && (gone || alone || (distrusted && risen))) {
    const Eigen::VectorXd theta_pulled = m.theta;
    const Points2 local_pulled = m.local;
    const auto [alone_rms, alone_gone] = solve(false);
    if (alone && !alone_gone) *alone = m.tracked();
    if (!alone_gone && (gone || (distrusted && alone_rms < 0.5 * rms))) {
      rms = alone_rms, gone = false;
      if (overruled) *overruled = true;
    } else {
      m.theta = theta_pulled, m.local = local_pulled;
    }
  }
  if (gone)
    m.theta = before, m.local = local_before;  // held where it was
  else
    m.usual_rms = m.usual_rms > 0 ? 0.95 * m.usual_rms + 0.05 * rms : rms;
  m.previous = before;
  if (lost) *lost = gone;
  if (residual) *residual = rms;
  return m.tracked();
}

Eigen::Vector3d ModelTracker::head() const {
  // θ rotates in the image frame (y down, z towards the camera); MPEG-4's model frame has
  // y up. Mirroring y turns R_z(a) into R_z(−a) and R_x(a) into R_x(−a), keeps R_y(a).
  const Eigen::VectorXd& th = impl_->theta;
  return {-th(5), th(4), -th(3)};
}

void ModelTracker::reset(const std::vector<std::pair<int, Eigen::Vector2d>>& anchors) {
  Impl& m = *impl_;
  if (anchors.size() < 2) return;
  // target − c = t + (1 + ρ) (X − c) + σ (−(X − c).y, (X − c).x): linear in t, ρ, σ.
  Eigen::MatrixXd A(2 * anchors.size(), 4);
  Eigen::VectorXd b(2 * anchors.size());
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    const Eigen::Vector2d x = m.neutral.row(anchors[i].first).transpose() - m.center;
    const Eigen::Vector2d y = anchors[i].second - m.center;
    A.row(2 * i) << 1, 0, x.x(), -x.y();
    A.row(2 * i + 1) << 0, 1, x.y(), x.x();
    b(2 * i) = y.x() - x.x();
    b(2 * i + 1) = y.y() - x.y();
  }
  const Eigen::Vector4d pose = A.colPivHouseholderQr().solve(b);
  // (1 + ρ, σ) = scale (cos roll, sin roll); the head faces the camera.
  m.theta.head<Impl::kPose>() << pose(0), pose(1), std::hypot(1 + pose(2), pose(3)) - 1,
      std::atan2(pose(3), 1 + pose(2)), 0, 0;
  m.theta.segment(Impl::kPose, m.K).setZero();
  m.local.setZero();
  m.previous.resize(0);  // no speed to carry over
}

}  // namespace fapkit
