#include "fapkit/analysis/correspondences.h"

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>

#include "fapkit/base/error.h"
#include "fapkit/face/deform.h"
#include "fapkit/face/json_document.h"

namespace fapkit {
Similarity fit_similarity(const std::vector<Eigen::Vector2d>& src,
                          const std::vector<Eigen::Vector2d>& dst) {
  const auto n = static_cast<double>(src.size());
  Eigen::Vector2d ms = Eigen::Vector2d::Zero(), md = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < src.size(); ++i) ms += src[i], md += dst[i];
  ms /= n;
  md /= n;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  double var = 0;
  for (std::size_t i = 0; i < src.size(); ++i) {
    cov += (dst[i] - md) * (src[i] - ms).transpose();
    var += (src[i] - ms).squaredNorm();
  }
  cov /= n;
  var /= n;
  Eigen::JacobiSVD<Eigen::Matrix2d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix2d d = Eigen::Matrix2d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) d(1, 1) = -1;
  Similarity out;
  out.r = svd.matrixU() * d * svd.matrixV().transpose();
  out.s = var > 0 ? (svd.singularValues().asDiagonal() * d).trace() / var : 1;
  out.t = md - out.s * out.r * ms;
  return out;
}

namespace {

// A click resolved to its vertices; the model point is their mean, (x, −y) so that it is
// oriented like the photo (y down).
struct Click {
  std::string name;  // the FDP point, or "vertex N"
  std::vector<int> vertices;
  Eigen::Vector2d model_xy, pixel;
};

std::vector<Click> resolve_clicks(const FaceModel& model,
                                  const std::vector<Correspondence>& clicks) {
  std::vector<Click> cs;
  for (const Correspondence& c : clicks) {
    Click k;
    k.name = c.fdp.empty() ? "vertex " + std::to_string(c.vertex) : c.fdp;
    if (!c.fdp.empty()) {
      auto it = model.fdp.find(c.fdp);
      if (it == model.fdp.end())
        throw Error("model '" + model.name + "' has no FDP point " + c.fdp);
      k.vertices = it->second;
    } else {
      if (c.vertex < 0 || c.vertex >= model.vertex_count())
        throw Error("vertex " + std::to_string(c.vertex) + " is outside 0.." +
                    std::to_string(model.vertex_count() - 1));
      k.vertices = {c.vertex};
    }
    if (!c.pixel.allFinite()) throw Error("correspondence position is not finite");
    Eigen::Vector2d m = Eigen::Vector2d::Zero();
    for (int v : k.vertices) m += Eigen::Vector2d(model.vertices(v, 0), -model.vertices(v, 1));
    k.model_xy = m / static_cast<double>(k.vertices.size());
    k.pixel = c.pixel;
    cs.push_back(k);
  }
  return cs;
}

// The RMS distance of the clicked points of `positions` from their clicks (pixels).
double click_rms(const std::vector<Click>& cs, const Vertices& positions) {
  double sq = 0;
  for (const Click& c : cs) {
    Eigen::Vector2d m = Eigen::Vector2d::Zero();
    for (int v : c.vertices) m += positions.row(v).head<2>().transpose();
    sq += (m / static_cast<double>(c.vertices.size()) - c.pixel).squaredNorm();
  }
  return std::sqrt(sq / static_cast<double>(cs.size()));
}

// A face's points keep their layout in any photo a face is fitted on: turned, tilted or
// expressive, no point lies more than 0.6 of the eye separation from where a similarity of
// all of them puts it (fit --auto's 39 landmark correspondences on the 37 photos of
// scripts/fetch-real-media.sh: at most 0.33, a jaw contour point). Clicks on a line, a mirrored
// face (the model's left eye, 3.5, clicked on the person's right) or a swapped pair do, and the
// deformation would have pulled the mesh through them: a torn face reported as fitted at 0 px.
constexpr double kMaxLayoutOff = 0.6;  // × the eye separation
void check_layout(const FaceModel& model, const std::vector<Click>& cs, const Similarity& sim) {
  if (cs.size() < 3) return;  // two points fix a similarity exactly
  const double es = sim.s * model.fapu().es0;
  if (!(es > 0)) return;
  const Click* worst = nullptr;
  double off = 0;
  for (const Click& c : cs) {
    const double d = (c.pixel - sim(c.model_xy)).norm() / es;
    if (d > off) off = d, worst = &c;
  }
  if (off > kMaxLayoutOff) {
    char d[16];
    std::snprintf(d, sizeof d, "%.2f", off);
    throw Error("the point " + worst->name + " lies " + d +
                " eye separations from where the others put it: the points do not keep a "
                "face's layout (on a line? left and right swapped? 3.5 is the face's own left "
                "eye, on the photo's right)");
  }
}

}  // namespace

FittedFace fit_face(const FaceModel& model, const std::vector<Correspondence>& clicks,
                    int image_width, int image_height, const FitOptions& options,
                    FitSummary* summary) {
  if (clicks.size() < 2) throw Error("fitting needs at least 2 correspondences (5–8 work well)");
  if (image_width <= 0 || image_height <= 0) throw Error("fitting needs the image size");
  const std::vector<Click> cs = resolve_clicks(model, clicks);
  std::vector<Eigen::Vector2d> src, dst;
  for (const Click& c : cs) src.push_back(c.model_xy), dst.push_back(c.pixel);
  const Similarity sim = fit_similarity(src, dst);
  if (!(sim.s > 0) || !std::isfinite(sim.s))
    throw Error("the correspondences do not determine a placement (all at one point?)");
  check_layout(model, cs, sim);

  // Scale pre-processing: the whole model placed by the similarity.
  const int n = model.vertex_count();
  Vertices placed(n, 3);
  for (int v = 0; v < n; ++v) {
    const Eigen::Vector2d p = sim(Eigen::Vector2d(model.vertices(v, 0), -model.vertices(v, 1)));
    placed.row(v) << p.x(), p.y(), sim.s * model.vertices(v, 2);
  }
  // Deformation: the clicked nodes pull the placed mesh onto the clicks (paper §2).
  std::map<int, Eigen::Vector2d> pull_sum;
  std::map<int, int> pull_count;
  double sim_sq = 0;
  for (const Click& c : cs) {
    const Eigen::Vector2d residual = c.pixel - sim(c.model_xy);
    sim_sq += residual.squaredNorm();
    for (int v : c.vertices) {
      pull_sum.try_emplace(v, Eigen::Vector2d::Zero());
      pull_sum[v] += residual;
      ++pull_count[v];
    }
  }
  Vertices rest = placed;
  rest.col(2).setZero();
  std::vector<Pull> pulls;
  Vertices targets(static_cast<Eigen::Index>(pull_sum.size()), 3);
  for (const auto& [v, sum] : pull_sum) {
    targets.row(static_cast<Eigen::Index>(pulls.size())) << sum.x() / pull_count[v],
        sum.y() / pull_count[v], 0;
    pulls.push_back({v, options.pull_weight});
  }
  const Deformer deformer(SpringMesh(rest, model.triangles), pulls);
  const Vertices u = deformer.solve(targets);
  FittedFace out;
  out.image_width = image_width;
  out.image_height = image_height;
  out.scale = sim.s;
  out.positions = placed;
  out.positions.leftCols(2) += u.leftCols(2);
  if (summary) {
    summary->correspondences = static_cast<int>(cs.size());
    summary->similarity_rms_px = std::sqrt(sim_sq / static_cast<double>(cs.size()));
    summary->final_rms_px = click_rms(cs, out.positions);
  }
  return out;
}

std::vector<Correspondence> read_correspondences(std::string_view text, std::string_view source) {
  const std::string src(source);
  nlohmann::json j = parse_json(text, src);
  if (j.is_object() && j.contains("points")) j = j["points"];
  if (!j.is_object()) throw Error("expected an object {\"8.3\": [x, y], \"12\": [x, y], …}", src);
  std::vector<Correspondence> out;
  for (const auto& [key, value] : j.items()) {
    Correspondence c;
    if (key.find('.') != std::string::npos) {
      if (!find_fdp(key)) throw Error("unknown FDP point '" + key + "'", src);
      c.fdp = key;
    } else {
      try {
        std::size_t used = 0;
        c.vertex = std::stoi(key, &used);
        if (used != key.size() || c.vertex < 0) throw std::invalid_argument(key);
      } catch (const std::exception&) {
        throw Error(
            "key '" + key + "' is neither an FDP point (\"8.3\") nor a vertex index (\"12\")", src);
      }
    }
    if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number())
      throw Error("'" + key + "' needs a position [x, y] in pixels", src);
    c.pixel = {value[0].get<double>(), value[1].get<double>()};
    if (!c.pixel.allFinite()) throw Error("'" + key + "' position is not finite", src);
    out.push_back(c);
  }
  if (out.size() < 2) throw Error("needs at least 2 correspondences (5–8 work well)", src);
  return out;
}

std::vector<Correspondence> landmarks_to_correspondences(const Landmarks68& points,
                                                         const FaceModel& model,
                                                         const LipRest& rest) {
  const Landmarks68 read = lips_at_rest(points, rest);
  std::vector<Correspondence> out;
  for (const LandmarkFdp& e : landmark_fdp_map())
    if (model.fdp.count(e.fdp)) out.push_back({e.fdp, -1, landmark_fdp_position(read, e)});
  return out;
}

}  // namespace fapkit
