#include "fapkit/face/model_io.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <set>

#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"
#include "fapkit/base/limits.h"
#include "fapkit/face/json_document.h"

namespace fapkit {

extern const char kBuiltinFaceJson[];

namespace {

const char* region_name(Region r) {
  return r == Region::Eye ? "eye" : r == Region::Lip ? "lip" : "skin";
}

// The eye opening of a model whose pupil is a patch of vertices (Candide-3's iris corners):
// the outline of the triangles that touch them, from the eye corner `start` (the first of
// the FDP points' loop: the left eye's inner corner, the right eye's outer one), the lower
// lid first. Candide-3's is 8 vertices (corners, lid centres and the lids' quarter points
// FAPs 19–22 move at 0.75); the 4 FDP points alone make a diamond that cuts the upper
// lid's triangles off the opening and the iris off the eye. Empty when the outline is not
// one closed loop through `start`.
std::vector<int> opening_around(const FaceModel& m, const char* pupil, int start) {
  const auto it = m.fdp.find(pupil);
  if (start < 0 || it == m.fdp.end() || it->second.size() < 2) return {};
  const std::set<int> iris(it->second.begin(), it->second.end());
  std::vector<Triangle> patch;  // the triangles that touch the pupil
  std::copy_if(
      m.triangles.begin(), m.triangles.end(), std::back_inserter(patch),
      [&](const Triangle& t) { return iris.count(t[0]) || iris.count(t[1]) || iris.count(t[2]); });
  std::map<int, std::vector<int>> next;  // outline vertex → its outline neighbours
  for (const auto& [e, ts] : edge_triangles(patch))
    if (ts.size() == 1) next[e.first].push_back(e.second), next[e.second].push_back(e.first);
  if (!next.count(start)) return {};
  for (const auto& [v, ns] : next)
    if (ns.size() != 2) return {};
  const auto& first = next[start];
  std::vector<int> out = {start};
  int prev = start;
  int at = m.vertices(first[0], 1) < m.vertices(first[1], 1) ? first[0] : first[1];
  while (at != start) {
    if (out.size() > next.size()) return {};
    out.push_back(at);
    const auto& ns = next[at];
    const int to = ns[0] == prev ? ns[1] : ns[0];
    prev = at;
    at = to;
  }
  return out.size() == next.size() ? out : std::vector<int>{};
}

// Mouth and eye loops from the FDP points, for models that do not list them.
void derive_loops(FaceModel& m) {
  auto single = [&](const char* name) {
    auto it = m.fdp.find(name);
    return it != m.fdp.end() && it->second.size() == 1 ? it->second[0] : -1;
  };
  auto loop = [&](std::initializer_list<const char*> names) {
    std::vector<int> out;
    for (const char* n : names) {
      const int v = single(n);
      if (v < 0) return std::vector<int>{};
      out.push_back(v);
    }
    return out;
  };
  if (m.mouth_loop.empty())
    m.mouth_loop = loop({"2.4", "2.6", "2.2", "2.7", "2.5", "2.9", "2.3", "2.8"});
  if (m.eye_loops.empty()) {
    const std::vector<std::pair<const char*, std::vector<int>>> eyes = {
        {"3.5", loop({"3.11", "3.3", "3.7", "3.1"})}, {"3.6", loop({"3.12", "3.4", "3.8", "3.2"})}};
    for (const auto& [pupil, corners] : eyes) {
      std::vector<int> l = corners.empty() ? corners : opening_around(m, pupil, corners[0]);
      if (l.empty()) l = corners;
      if (!l.empty()) m.eye_loops.push_back(l);
    }
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------
// fapkit JSON

namespace {

// "drivers" ({"3": [[vertex, weight], …]}) and "units" ({"3": [[vertex, dx, dy, dz], …]}):
// what each FAP moves.
void read_drivers(const nlohmann::json& j, FaceModel& m, const std::string& src) {
  auto fap_key = [&](const std::string& key) {
    int fap = 0;
    auto [end, ec] = std::from_chars(key.data(), key.data() + key.size(), fap);
    if (ec != std::errc() || end != key.data() + key.size() || fap < 3 || fap > kNumFaps)
      throw Error("drivers/units key '" + key + "' is not a FAP number 3..68", src);
    return fap;
  };
  if (j.contains("drivers"))
    for (const auto& [key, list] : j["drivers"].items()) {
      const int fap = fap_key(key);
      for (const auto& d : list) {
        if (d.size() != 2) throw Error("a driver is [vertex, weight]", src);
        m.drives[fap].push_back({read_index(d[0], "driver", src),
                                 read_finite(d[1], "driver", src) * fap_direction(fap)});
      }
    }
  if (j.contains("units")) {
    m.has_animation_units = true;
    for (const auto& [key, list] : j["units"].items()) {
      const int fap = fap_key(key);
      for (const auto& d : list) {
        if (d.size() != 4) throw Error("a unit entry is [vertex, dx, dy, dz]", src);
        m.drives[fap].push_back({read_index(d[0], "unit", src),
                                 {read_finite(d[1], "unit", src), read_finite(d[2], "unit", src),
                                  read_finite(d[3], "unit", src)}});
      }
    }
  }
}

// `limited`: false for fapkit's own embedded model, which the user's limits do not cover.
FaceModel parse_face_json(std::string_view text, std::string_view source, bool limited) {
  FaceModel model = read_json_document<FaceModel>(
      text, source, "fapkit.face", "",
      [&](const nlohmann::json& j, FaceModel& m, const std::string& src) {
        if (j.value("version", 0) != 1)
          throw Error("unsupported fapkit.face version (expected 1)", src);
        m.name = j.value("name", "");
        const auto& vs = j.at("vertices");
        if (limited) check_vertices(static_cast<std::int64_t>(vs.size()), src);
        m.vertices = read_points<3>(vs, "vertex", src);
        for (const auto& t : j.at("triangles")) {
          if (t.size() != 3) throw Error("a triangle needs 3 vertex indices", src);
          m.triangles.push_back({read_index(t[0], "triangle", src),
                                 read_index(t[1], "triangle", src),
                                 read_index(t[2], "triangle", src)});
        }
        if (j.contains("uvs"))
          for (const auto& uv : j["uvs"]) {
            if (uv.size() != 2) throw Error("a UV needs 2 coordinates", src);
            m.uvs.emplace_back(read_finite(uv[0], "uv", src), read_finite(uv[1], "uv", src));
          }
        if (j.contains("regions"))
          for (const auto& r : j["regions"]) {
            const std::string s = r.is_string() ? r.get<std::string>() : r.dump();
            if (s != "eye" && s != "skin" && s != "lip")
              throw Error("unknown region '" + s + "' (expected skin, eye or lip)", src);
            m.regions.push_back(s == "eye" ? Region::Eye : s == "lip" ? Region::Lip : Region::Skin);
          }
        if (j.contains("fdp"))
          for (const auto& [name, list] : j["fdp"].items()) {
            if (!find_fdp(name)) throw Error("unknown FDP point '" + name + "'", src);
            m.fdp[name] = read_indices(list, "fdp " + name, src);
          }
        if (j.contains("fdp_extra"))
          for (const auto& [name, p] : j["fdp_extra"].items()) {
            if (p.size() != 3) throw Error("fdp_extra " + name + " needs 3 coordinates", src);
            m.fdp_extra[name] = {read_finite(p[0], "fdp_extra", src),
                                 read_finite(p[1], "fdp_extra", src),
                                 read_finite(p[2], "fdp_extra", src)};
          }
        if (j.contains("mouth_loop"))
          m.mouth_loop = read_indices(j["mouth_loop"], "mouth_loop", src);
        if (j.contains("eye_loops"))
          for (const auto& loop : j["eye_loops"])
            m.eye_loops.push_back(read_indices(loop, "eye_loops", src));
        if (j.contains("anchors")) m.anchors = read_indices(j["anchors"], "anchors", src);
        read_drivers(j, m, src);
        if (j.value("units_are_drivers", false)) m.has_animation_units = false;
        if (j.contains("eyeball_radius"))
          m.eyeball_radius = read_finite(j["eyeball_radius"], "eyeball_radius", src);
      });
  derive_loops(model);
  model.validate(std::string(source));
  return model;
}

}  // namespace

FaceModel read_face_json(std::string_view text, std::string_view source) {
  return parse_face_json(text, source, true);
}

std::string write_face_json(const FaceModel& m) {
  nlohmann::ordered_json j = json_document("fapkit.face");
  j["name"] = m.name;
  auto& vs = j["vertices"] = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < m.vertices.rows(); ++i)
    vs.push_back({m.vertices(i, 0), m.vertices(i, 1), m.vertices(i, 2)});
  if (!m.uvs.empty()) {
    auto& uvs = j["uvs"] = nlohmann::ordered_json::array();
    for (const auto& uv : m.uvs) uvs.push_back({uv.x(), uv.y()});
  }
  auto& ts = j["triangles"] = nlohmann::ordered_json::array();
  for (const Triangle& t : m.triangles) ts.push_back({t[0], t[1], t[2]});
  if (!m.regions.empty()) {
    auto& rs = j["regions"] = nlohmann::ordered_json::array();
    for (Region r : m.regions) rs.push_back(region_name(r));
  }
  auto& fdp = j["fdp"] = nlohmann::ordered_json::object();
  for (const auto& [name, list] : m.fdp) fdp[name] = list;
  if (!m.fdp_extra.empty()) {
    auto& fx = j["fdp_extra"] = nlohmann::ordered_json::object();
    for (const auto& [name, p] : m.fdp_extra) fx[name] = {p.x(), p.y(), p.z()};
  }
  j["mouth_loop"] = m.mouth_loop;
  j["eye_loops"] = m.eye_loops;
  j["anchors"] = m.anchors;
  // Drives are written as full vectors ("units"); that keeps any model exact.
  auto& units = j["units"] = nlohmann::ordered_json::object();
  for (const auto& [fap, ds] : m.drives) {
    auto& list = units[std::to_string(fap)] = nlohmann::ordered_json::array();
    for (const FapDrive& d : ds)
      list.push_back({d.vertex, d.per_unit.x(), d.per_unit.y(), d.per_unit.z()});
  }
  if (!m.has_animation_units) j["units_are_drivers"] = true;
  j["eyeball_radius"] = m.eyeball_radius;
  return j.dump() + "\n";
}

const FaceModel& builtin_face() {
  static const FaceModel model = parse_face_json(kBuiltinFaceJson, "builtin_face.json", false);
  return model;
}

// ---------------------------------------------------------------------------------------
// Candide-3 .wfm

namespace {

class LineCursor {
 public:
  LineCursor(std::string_view text, std::string source) : text_(text), source_(std::move(source)) {}

  // The next line that is neither blank nor a comment; comments passed over are kept
  // in comments(). False at the end.
  bool next(std::string_view& line) {
    comments_.clear();
    while (pos_ < text_.size()) {
      std::size_t nl = text_.find('\n', pos_);
      if (nl == std::string_view::npos) nl = text_.size();
      std::string_view l = text_.substr(pos_, nl - pos_);
      pos_ = nl + 1;
      ++line_no_;
      while (!l.empty() && (l.back() == '\r' || l.back() == ' ' || l.back() == '\t'))
        l.remove_suffix(1);
      std::size_t i = 0;
      while (i < l.size() && (l[i] == ' ' || l[i] == '\t')) ++i;
      l.remove_prefix(i);
      if (l.empty()) continue;
      if (l.front() == '#') {
        l.remove_prefix(1);
        while (!l.empty() && l.front() == ' ') l.remove_prefix(1);
        comments_.push_back(l);
        continue;
      }
      line = l;
      return true;
    }
    return false;
  }
  const std::vector<std::string_view>& comments() const { return comments_; }
  [[noreturn]] void fail(const std::string& what) const { throw Error(what, source_, line_no_); }
  const std::string& source() const { return source_; }
  std::int64_t line_no() const { return line_no_; }
  std::size_t bytes_left() const { return pos_ < text_.size() ? text_.size() - pos_ : 0; }

  std::vector<double> numbers(std::string_view line, std::size_t expected, const char* what) const {
    std::vector<double> out;
    const char* p = line.data();
    const char* end = p + line.size();
    while (p < end) {
      while (p < end && (*p == ' ' || *p == '\t')) ++p;
      if (p == end) break;
      double v = 0;
      auto [q, ec] = std::from_chars(p, end, v);
      if (ec != std::errc() || !std::isfinite(v) || (q < end && *q != ' ' && *q != '\t'))
        fail(std::string("expected ") + what);
      out.push_back(v);
      p = q;
    }
    if (out.size() != expected)
      fail(std::string("expected ") + what + " (" + std::to_string(expected) + " numbers), found " +
           std::to_string(out.size()));
    return out;
  }

  int count(std::string_view line, const char* what, int max) const {
    const auto v = numbers(line, 1, what);
    if (v[0] < 0 || v[0] != std::floor(v[0]) || v[0] > max)
      fail(std::string("expected ") + what + " (an integer 0.." + std::to_string(max) + ")");
    return static_cast<int>(v[0]);
  }

 private:
  std::string_view text_;
  std::string source_;
  std::size_t pos_ = 0;
  std::int64_t line_no_ = 0;
  std::vector<std::string_view> comments_;
};

bool section(const std::vector<std::string_view>& comments, std::string_view prefix) {
  for (std::string_view c : comments)
    if (c.starts_with(prefix)) return true;
  return false;
}

// "FAP 3 open_jaw", "FAP10 raise_b_lip_lm" → 3, 10; 0 for anything else.
int unit_fap(const std::vector<std::string_view>& comments) {
  for (std::string_view c : comments) {
    if (!c.starts_with("FAP")) continue;
    c.remove_prefix(3);
    while (!c.empty() && c.front() == ' ') c.remove_prefix(1);
    int fap = 0;
    auto [end, ec] = std::from_chars(c.data(), c.data() + c.size(), fap);
    if (ec == std::errc() && fap >= 3 && fap <= kNumFaps) return fap;
  }
  return 0;
}

// The .wfm itself: vertices, faces, animation units. Its errors name the .wfm.
FaceModel read_candide_mesh(std::string_view wfm, std::string_view wfm_source) {
  FaceModel m;
  m.name = "candide3";
  LineCursor in(wfm, std::string(wfm_source));
  std::string_view line;
  if (!in.next(line) || !section(in.comments(), "VERTEX"))
    in.fail("expected the '# VERTEX LIST:' section first");
  const int nv = in.count(line, "a vertex count", std::numeric_limits<int>::max() / 4);
  check_vertices(nv, in.source(), in.line_no());
  // Allocate only what the rest of the file can hold ("x y z\n" is 6 bytes at least).
  if (static_cast<std::size_t>(nv) > in.bytes_left() / 6)
    in.fail("file ends inside the vertex list");
  m.vertices.resize(nv, 3);
  for (int i = 0; i < nv; ++i) {
    if (!in.next(line)) in.fail("file ends inside the vertex list");
    const auto v = in.numbers(line, 3, "a vertex 'x y z'");
    m.vertices.row(i) << v[0], v[1], v[2];
  }
  if (!in.next(line) || !section(in.comments(), "FACE"))
    in.fail("expected the '# FACE LIST:' section");
  const int nf = in.count(line, "a face count", std::numeric_limits<int>::max() / 4);
  for (int i = 0; i < nf; ++i) {
    if (!in.next(line)) in.fail("file ends inside the face list");
    const auto f = in.numbers(line, 3, "a face 'a b c'");
    Triangle t;
    for (int k = 0; k < 3; ++k) {
      if (f[k] < 0 || f[k] >= nv || f[k] != std::floor(f[k]))
        in.fail("face vertex index outside 0.." + std::to_string(nv - 1));
      t[k] = static_cast<int>(f[k]);
    }
    m.triangles.push_back(t);
  }
  // Animation units: per unit, '#' name lines, a count, then 'index dx dy dz' lines.
  if (in.next(line) && section(in.comments(), "ANIMATION UNITS")) {
    const int nu = in.count(line, "an animation unit count", 10000);
    for (int u = 0; u < nu; ++u) {
      if (!in.next(line)) in.fail("file ends inside the animation units");
      const int fap = unit_fap(in.comments());
      const int n = in.count(line, "the unit's vertex count", nv);
      for (int i = 0; i < n; ++i) {
        if (!in.next(line)) in.fail("file ends inside an animation unit");
        const auto d = in.numbers(line, 4, "'index dx dy dz'");
        if (d[0] < 0 || d[0] >= nv || d[0] != std::floor(d[0]))
          in.fail("unit vertex index outside 0.." + std::to_string(nv - 1));
        if (fap) m.drives[fap].push_back({static_cast<int>(d[0]), {d[1], d[2], d[3]}});
      }
    }
  }
  // Shape units, parameters, texture and global motion follow; fapkit does not use them.

  // Quirks (reference/FORMATS.md): FAP 18 moves the chin opposite to MPEG-4.
  if (auto it = m.drives.find(18); it != m.drives.end())
    for (FapDrive& d : it->second) d.per_unit = -d.per_unit;
  m.has_animation_units = !m.drives.empty();
  // Winding is inconsistent: orient every triangle counter-clockwise seen from the front.
  for (Triangle& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices.row(t[0]), b = m.vertices.row(t[1]),
                          c = m.vertices.row(t[2]);
    if ((b - a).cross(c - a).z() < 0) std::swap(t[1], t[2]);
  }

  return m;
}

// Candide's open_jaw (FAP 3) lowers the chin alone, so a dropped jaw leaves the mouth shut
// and stretches the chin. The jaw carries the lower lip and the chin, as on the built-in
// face (scripts/gen_builtin_face.py, the same shares): 2.1 still moves by the FAP's value,
// the lower lip by most of it.
void carry_lower_lip_on_jaw(FaceModel& m) {
  static constexpr std::pair<std::string_view, double> kJawCarries[] = {
      {"2.10", 1.0}, {"2.11", 0.8}, {"2.12", 0.8}, {"2.3", 0.8}, {"2.8", 0.75},
      {"2.9", 0.75}, {"8.2", 0.85}, {"8.7", 0.75}, {"8.8", 0.75}};
  const auto jaw = m.drives.find(3);
  if (jaw == m.drives.end()) return;
  for (const auto& [point, share] : kJawCarries) {
    const auto it = m.fdp.find(point);
    if (it == m.fdp.end()) continue;
    for (int v : it->second)
      if (std::none_of(jaw->second.begin(), jaw->second.end(),
                       [&](const FapDrive& d) { return d.vertex == v; }))
        jaw->second.push_back({v, share * fap_direction(3)});
  }
}

// The FDP map beside it, then what depends on the map; the model validated as a whole.
void add_candide_fdp_map(FaceModel& m, std::string_view fdp_tsv, std::string_view wfm_source,
                         std::string_view tsv_source) {
  const int nv = static_cast<int>(m.vertices.rows());
  std::string_view line;
  // FDP map: a TSV with a header naming the columns `fdp` and `candide3_vertex`.
  LineCursor tsv(fdp_tsv, std::string(tsv_source));
  if (!tsv.next(line)) tsv.fail("empty FDP map");
  auto split = [](std::string_view l) {
    std::vector<std::string_view> cells;
    std::size_t b = 0;
    while (true) {
      const std::size_t t = l.find('\t', b);
      cells.push_back(l.substr(b, t == std::string_view::npos ? l.npos : t - b));
      if (t == std::string_view::npos) return cells;
      b = t + 1;
    }
  };
  const auto header = split(line);
  std::size_t col_fdp = header.size(), col_vertex = header.size();
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == "fdp") col_fdp = i;
    if (header[i] == "candide3_vertex" || header[i] == "vertex") col_vertex = i;
  }
  if (col_fdp == header.size() || col_vertex == header.size())
    tsv.fail("expected a header row with columns 'fdp' and 'candide3_vertex'");
  while (tsv.next(line)) {
    const auto cells = split(line);
    if (cells.size() <= std::max(col_fdp, col_vertex)) tsv.fail("row has too few columns");
    const std::string name(cells[col_fdp]);
    if (!find_fdp(name)) tsv.fail("unknown FDP point '" + name + "'");
    std::string_view vs = cells[col_vertex];
    if (vs == "n/a" || vs.empty()) continue;
    std::vector<int> list;
    while (!vs.empty()) {
      int v = -1;
      auto [end, ec] = std::from_chars(vs.data(), vs.data() + vs.size(), v);
      if (ec != std::errc() || v < 0 || v >= nv)
        tsv.fail("expected vertex indices 0.." + std::to_string(nv - 1) + " separated by '/'");
      list.push_back(v);
      vs.remove_prefix(static_cast<std::size_t>(end - vs.data()));
      if (!vs.empty()) {
        if (vs.front() != '/') tsv.fail("expected '/' between vertex indices");
        vs.remove_prefix(1);
      }
    }
    m.fdp[name] = list;
  }
  derive_loops(m);
  carry_lower_lip_on_jaw(m);
  // The skull: the top of the forehead (this share of the height) does not move with
  // expressions; Candide's top rows are the hairline and above.
  constexpr double kSkullBand = 0.12;
  const double top = m.vertices.col(1).maxCoeff(), bottom = m.vertices.col(1).minCoeff();
  for (int v = 0; v < nv; ++v)
    if (m.vertices(v, 1) > top - kSkullBand * (top - bottom)) m.anchors.push_back(v);
  // UVs: the frontal projection, normalised.
  const Eigen::RowVector3d lo = m.vertices.colwise().minCoeff(),
                           hi = m.vertices.colwise().maxCoeff();
  for (int v = 0; v < nv; ++v)
    m.uvs.emplace_back((m.vertices(v, 0) - lo.x()) / (hi.x() - lo.x()),
                       (m.vertices(v, 1) - lo.y()) / (hi.y() - lo.y()));
  if (m.fdp.count("3.5") && m.fdp.count("3.6")) {
    // An adult eyeball's radius (12 mm) over the mean inter-pupil distance (63 mm).
    constexpr double kEyeballRadiusPerEyeDistance = 0.19;
    m.eyeball_radius =
        kEyeballRadiusPerEyeDistance * (*m.fdp_position("3.5") - *m.fdp_position("3.6")).norm();
    // Candide's eyeball units (FAPs 23–26) translate the iris corners by α per AU;
    // scale them by the eyeball radius so that value × AU is an angle.
    for (int fap = 23; fap <= 26; ++fap)
      if (auto it = m.drives.find(fap); it != m.drives.end())
        for (FapDrive& d : it->second) d.per_unit *= m.eyeball_radius;
  }
  m.validate(std::string(wfm_source));
}

}  // namespace

FaceModel read_candide(std::string_view wfm, std::string_view fdp_tsv, std::string_view wfm_source,
                       std::string_view tsv_source) {
  FaceModel m = read_candide_mesh(wfm, wfm_source);
  add_candide_fdp_map(m, fdp_tsv, wfm_source, tsv_source);
  return m;
}

FaceModel load_face_model(const std::string& spec, const std::filesystem::path& fdp_map) {
  if (spec.empty() || spec == "builtin") return builtin_face();
  const std::filesystem::path path(spec);
  const std::string ext = path.extension().string();
  if (ext == ".json") return read_face_json(read_file(path), path.string());
  if (ext == ".wfm") {
    std::filesystem::path map = fdp_map;
    if (map.empty()) map = path.parent_path() / (path.stem().string() + "_fdp.tsv");
    // The model first: a broken .wfm is reported as itself, not as a missing map.
    FaceModel m = read_candide_mesh(read_file(path), path.string());
    add_candide_fdp_map(m, read_file(map), path.string(), map.string());
    return m;
  }
  throw Error("unknown model format '" + ext + "' (expected builtin, .json or .wfm)", spec);
}

}  // namespace fapkit
