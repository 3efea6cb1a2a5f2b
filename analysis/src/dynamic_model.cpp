#include "fapkit/analysis/dynamic_model.h"

#include <cmath>

#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"
#include "fapkit/base/limits.h"
#include "fapkit/base/text.h"
#include "fapkit/face/json_document.h"

namespace fapkit {

namespace {

// The frames are most of a track file (10 000 frames: 40 MB), so they are written straight
// into the text rather than through a JSON document (10× faster); the envelope and the
// strings go through nlohmann for its escaping.
class FrameWriter {
 public:
  explicit FrameWriter(std::string& out) : out_(out) {}
  // v to 1/1000, as json_rounded, printed without a floating-point conversion.
  void number(double v) {
    auto q = static_cast<long long>(std::llround(v * 1000));
    if (q < 0) out_ += '-', q = -q;
    append_number(out_, q / 1000);
    if (int frac = static_cast<int>(q % 1000)) {
      char digits[4] = {'.', static_cast<char>('0' + frac / 100),
                        static_cast<char>('0' + frac / 10 % 10),
                        static_cast<char>('0' + frac % 10)};
      int n = 4;
      while (digits[n - 1] == '0') --n;
      out_.append(digits, static_cast<std::size_t>(n));
    }
  }
  void pair(double x, double y) {
    out_ += '[';
    number(x);
    out_ += ',';
    number(y);
    out_ += ']';
  }
  // Radians to 1e-6 (a tenth of the FAPs' angle unit).
  template <typename Vec>
  void angles(const Vec& v) {
    out_ += '[';
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      if (i) out_ += ',';
      append_number(out_, std::round(v(i) * 1e6) / 1e6 + 0.0);
    }
    out_ += ']';
  }
  void key(const char* k) {
    out_ += ",\"";
    out_ += k;
    out_ += "\":";
  }

 private:
  std::string& out_;
};

}  // namespace

std::string write_dynamic_model(const DynamicModel& m, const FaceModel* model) {
  nlohmann::ordered_json j = json_document("fapkit.track");
  j["model"] = m.model;
  j["person"] = m.person;
  j["expression"] = m.expression;
  j["sequence"] = m.sequence;
  j["fps"] = m.fps;
  j["image_size"] = {m.image_width, m.image_height};
  if (!m.anchored.empty()) j["anchored"] = m.anchored;
  if (!m.interpolated.empty()) j["interpolated"] = m.interpolated;
  if (!m.measured.empty()) j["measured"] = m.measured;
  if (!m.depth.empty()) {
    std::vector<double> z;
    for (double d : m.depth) z.push_back(std::round(d * 1e3) / 1e3 + 0.0);
    j["depth"] = z;
  }
  std::string out = j.dump();
  out.pop_back();  // the closing brace: the frames follow
  out += ",\"frames\":[";
  out.reserve(out.size() + m.frames.size() * (m.frames.empty() ? 0 : 40 * m.frames[0].rows()));
  std::vector<std::pair<std::string, const std::vector<int>*>> fdp;
  if (model)
    for (const auto& [name, vs] : model->fdp) fdp.emplace_back(nlohmann::json(name).dump(), &vs);
  FrameWriter w(out);
  for (std::size_t f = 0; f < m.frames.size(); ++f) {
    const Points2& p = m.frames[f];
    out += f ? ",{\"positions\":[" : "{\"positions\":[";
    for (Eigen::Index i = 0; i < p.rows(); ++i) {
      if (i) out += ',';
      w.pair(p(i, 0), p(i, 1));
    }
    out += ']';
    if (f < m.lost.size()) {
      w.key("lost");
      out += '[';
      for (std::size_t i = 0; i < m.lost[f].size(); ++i) {
        if (i) out += ',';
        out += m.lost[f][i] ? '1' : '0';
      }
      out += ']';
    }
    if (model) {
      w.key("fdp");
      out += '{';
      for (std::size_t k = 0; k < fdp.size(); ++k) {
        double x = 0, y = 0;
        for (int v : *fdp[k].second) x += p(v, 0), y += p(v, 1);
        const auto n = static_cast<double>(fdp[k].second->size());
        if (k) out += ',';
        out += fdp[k].first;
        out += ':';
        w.pair(x / n, y / n);
      }
      out += '}';
    }
    if (f < m.head.size()) w.key("head"), w.angles(m.head[f]);
    if (f < m.gaze.size()) w.key("gaze"), w.angles(m.gaze[f]);
    out += '}';
  }
  return out + "]}\n";
}

namespace {

// fapkit.track files are read as a stream of JSON events (nlohmann's SAX interface): the
// frames, nearly all of a file (10 000 frames: 40 MB), go straight into the model without
// a JSON document, which would cost 25× their size in small allocations. Unknown members
// and "fdp" (written for other tools) are skipped.
class TrackReader : public nlohmann::json_sax<nlohmann::json> {
 public:
  explicit TrackReader(std::string source) : src_(std::move(source)) {}

  DynamicModel finish() {
    check_format();
    if (!saw_frames_) throw Error("expected \"frames\": [{\"positions\": …}, …]", src_);
    if (m_.frames.empty()) throw Error("the track has no frames", src_);
    for (const int v : m_.measured)
      if (v < 0 || v >= m_.node_count())
        throw Error("\"measured\" names node " + std::to_string(v) + " of " +
                        std::to_string(m_.node_count()),
                    src_);
    if (!m_.depth.empty() && static_cast<int>(m_.depth.size()) != m_.node_count())
      throw Error("\"depth\" has " + std::to_string(m_.depth.size()) + " values, the frames " +
                      std::to_string(m_.node_count()) + " nodes",
                  src_);
    return std::move(m_);
  }

  bool null() override { return scalar(std::nan("")); }
  bool boolean(bool v) override { return scalar(v ? 1 : 0); }
  bool number_integer(number_integer_t v) override { return scalar(static_cast<double>(v)); }
  bool number_unsigned(number_unsigned_t v) override { return scalar(static_cast<double>(v)); }
  bool number_float(number_float_t v, const string_t&) override { return scalar(v); }
  bool binary(binary_t&) override { return scalar(0); }
  bool string(string_t& v) override {
    if (skip_ || skip_next_) return skipped();
    if (path_.size() != 1) return wrong("a number");
    const std::string& k = key_[0];
    if (k == "format")
      format_ = v;
    else if (k == "model")
      m_.model = v;
    else if (k == "person")
      m_.person = v;
    else if (k == "expression")
      m_.expression = v;
    else if (k == "sequence")
      m_.sequence = v;
    else
      return wrong(k == "fps" || k == "version" ? "a number" : "an array");
    return true;
  }
  bool start_object(std::size_t) override { return open('{'); }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open('['); }
  bool end_array() override { return close(); }
  bool key(string_t& k) override {
    if (skip_) return true;
    key_[path_.size() - 1] = k;
    if (path_.size() == 1 && k == "frames") {
      check_format();
      saw_frames_ = true;
    }
    // Skipped values: members this reader does not know, and "fdp".
    const bool known = path_.size() == 1
                           ? k == "format" || k == "version" || k == "model" || k == "person" ||
                                 k == "expression" || k == "sequence" || k == "fps" ||
                                 k == "image_size" || k == "frames" || k == "anchored" ||
                                 k == "interpolated" || k == "measured" || k == "depth"
                           : k == "positions" || k == "lost" || k == "head" || k == "gaze";
    if (!known) skip_next_ = true;
    return true;
  }
  bool parse_error(std::size_t byte, const std::string&,
                   const nlohmann::detail::exception& e) override {
    throw Error("not valid JSON: " + json_words(e), src_, json_line(text, byte));
  }
  std::string_view text;  // what is parsed: the parse error's line

 private:
  // Where the reader is: the open containers ('{' or '['), the key of each open object,
  // and the index within each open array.
  bool open(char c) {
    if (skip_ || skip_next_) {
      skip_next_ = false;
      ++skip_;
      return true;
    }
    if (path_.empty() && c != '{') throw format_error();
    if (path_.size() == 2 && top() == "frames") {  // a frame
      if (c != '{') throw Error(frame() + ": expected an object {\"positions\": …}", src_);
      positions_.clear();
      lost_.clear();
      has_lost_ = false;
      angles_[0].clear();
      angles_[1].clear();
    }
    path_.push_back(c);
    key_.emplace_back();
    index_.push_back(0);
    if (in_positions() && path_.size() == 5) pair_ = 0;
    if (path_.size() == 2) numbers_.clear();
    return true;
  }

  bool close() {
    if (skip_) {
      if (--skip_ == 0) advance();
      return true;
    }
    if (in_positions() && path_.size() == 5 && pair_ != 2)
      throw Error(frame() + ": position " + std::to_string(index_[3]) + " needs [x, y]", src_);
    if (path_.size() == 3 && top() == "frames") end_frame();
    if (path_.size() == 2 && top() == "image_size") {
      if (numbers_.size() != 2) throw Error("\"image_size\" is [width, height]", src_);
      const std::vector<int> size = to_ints(numbers_, "image_size");
      check_image_size(size[0], size[1], src_);
      m_.image_width = size[0];
      m_.image_height = size[1];
    }
    if (path_.size() == 2 && (top() == "anchored" || top() == "interpolated"))
      (top() == "anchored" ? m_.anchored : m_.interpolated) = to_ints(numbers_, top());
    if (path_.size() == 2 && top() == "depth") m_.depth = numbers_;
    if (path_.size() == 2 && top() == "measured") m_.measured = to_ints(numbers_, "measured");
    if (path_.size() == 4 && in_frame_member("lost")) has_lost_ = true;
    path_.pop_back();
    key_.pop_back();
    index_.pop_back();
    advance();
    return true;
  }

  // One value (a number) at the current place.
  bool skipped() {
    if (!skip_) skip_next_ = false, advance();
    return true;
  }

  bool scalar(double v) {
    if (skip_ || skip_next_) return skipped();
    const std::size_t d = path_.size();
    if (d == 0) throw format_error();
    if (d == 1) {
      const std::string& k = key_[0];
      if (k == "fps") {
        m_.fps = v;
        if (!(v > 0) || v > 1e4) throw Error("fps must be within 0..10000", src_);
      } else if (k != "version") {
        return wrong(k == "frames" || k == "image_size" || k == "anchored" || k == "interpolated" ||
                             k == "measured" || k == "depth"
                         ? "an array"
                         : "a string");
      }
    } else if (d == 2 && (top() == "image_size" || top() == "anchored" || top() == "interpolated" ||
                          top() == "measured" || top() == "depth")) {
      if (top() == "image_size" && numbers_.size() >= 2)
        throw Error("\"image_size\" is [width, height]", src_);
      if (top() == "depth" && !(std::abs(v) < 1e7))
        throw Error("\"depth\" holds finite depths in pixels", src_);
      numbers_.push_back(v);
    } else if (d == 5 && in_positions()) {
      if (pair_ >= 2 || !(std::abs(v) < 1e7))
        throw Error(frame() + ": position " + std::to_string(index_[3]) +
                        (pair_ >= 2 ? " needs [x, y]" : " is not a pixel position (|v| < 1e7)"),
                    src_);
      point_[pair_++] = v;
      if (pair_ == 2) positions_.push_back(point_);
    } else if (d == 4 && in_frame_member("lost")) {
      lost_.push_back(v != 0);
    } else if (d == 4 && (in_frame_member("head") || in_frame_member("gaze"))) {
      if (!std::isfinite(v) || std::abs(v) > 3.1416)
        throw Error(frame() + ": \"" + key_[2] + "\" angles are radians within ±π", src_);
      angles_[key_[2] == "gaze"].push_back(v);
    } else if (d == 2 && top() == "frames") {
      throw Error(frame() + ": expected an object {\"positions\": …}", src_);
    } else if (d == 3 && top() == "frames") {
      throw Error(frame() + ": \"" + key_[2] + "\" must be an array", src_);
    } else {
      return wrong(d == 4 && in_positions() ? "[x, y]" : "an array");
    }
    advance();
    return true;
  }

  void end_frame() {
    const std::size_t f = m_.frames.size();
    check_frames(static_cast<std::int64_t>(f) + 1, src_);
    Points2 p(static_cast<Eigen::Index>(positions_.size()), 2);
    for (std::size_t i = 0; i < positions_.size(); ++i)
      p.row(static_cast<Eigen::Index>(i)) << positions_[i][0], positions_[i][1];
    if (!m_.frames.empty() && p.rows() != m_.frames[0].rows())
      throw Error(frame() + " has " + std::to_string(p.rows()) + " nodes, frame 0 has " +
                      std::to_string(m_.frames[0].rows()),
                  src_);
    if (has_lost_ && lost_.size() != positions_.size())
      throw Error(frame() + ": lost flags do not match the nodes", src_);
    if (!has_lost_) lost_.assign(positions_.size(), 0);
    add_angles<3>("head", angles_[0], m_.head, f);
    add_angles<2>("gaze", angles_[1], m_.gaze, f);
    m_.frames.push_back(std::move(p));
    m_.lost.push_back(lost_);
  }

  // A frame's "head" or "gaze" angles: in every frame or in none.
  template <int N>
  void add_angles(const char* key, const std::vector<double>& a,
                  std::vector<Eigen::Matrix<double, N, 1>>& out, std::size_t f) {
    if (a.empty()) {
      if (!out.empty())
        throw Error(frame() + ": \"" + key + "\" is missing (frame 0 has it)", src_);
      return;
    }
    if (out.size() != f) throw Error(frame() + ": \"" + key + "\" only from here on", src_);
    if (a.size() != N)
      throw Error(frame() + ": \"" + key + "\" needs " + std::to_string(N) + " angles", src_);
    out.push_back(Eigen::Map<const Eigen::Matrix<double, N, 1>>(a.data()));
  }

  void check_format() const {
    if (format_ != "fapkit.track") throw format_error();
  }
  Error format_error() const {
    return Error(
        "expected a JSON object with \"format\": \"fapkit.track\" (a file from fapkit track)",
        src_);
  }
  bool wrong(const char* expected) const {
    std::string where;
    for (const std::string& k : key_)
      if (!k.empty()) where += (where.empty() ? "" : ".") + k;
    throw Error("unexpected JSON content at \"" + where + "\": expected " + expected, src_);
  }

  void advance() {
    if (!path_.empty() && path_.back() == '[') ++index_.back();
  }
  const std::string& top() const { return key_[0]; }
  bool in_positions() const {
    return path_.size() >= 5 && top() == "frames" && key_[2] == "positions";
  }
  bool in_frame_member(const char* k) const {
    return path_.size() >= 4 && top() == "frames" && key_[2] == k;
  }
  std::string frame() const { return "frame " + std::to_string(m_.frames.size()); }
  // Frame and vertex numbers, a size: whole and within an int, or an error naming `key`
  // (2.5 was 2, 1e30 a float-to-int overflow).
  std::vector<int> to_ints(const std::vector<double>& v, const std::string& key) const {
    std::vector<int> out;
    out.reserve(v.size());
    for (double x : v) {
      if (!(x == std::floor(x)) || !(std::abs(x) <= 2147483647.0)) {
        std::string found;
        append_number(found, x);
        throw Error("\"" + key + "\": expected whole numbers within ±2^31, found " + found, src_);
      }
      out.push_back(static_cast<int>(x));
    }
    return out;
  }

  std::string src_;
  DynamicModel m_;
  std::string format_;
  bool saw_frames_ = false;
  std::vector<char> path_;
  std::vector<std::string> key_;
  std::vector<std::size_t> index_;
  int skip_ = 0;                 // depth inside a skipped value
  bool skip_next_ = false;       // the next value is skipped
  std::vector<double> numbers_;  // image_size, anchored, interpolated
  std::vector<std::array<double, 2>> positions_;
  std::array<double, 2> point_{};
  int pair_ = 0;
  std::vector<unsigned char> lost_;
  bool has_lost_ = false;
  std::array<std::vector<double>, 2> angles_;  // head, gaze
};

}  // namespace

DynamicModel read_dynamic_model(std::string_view text, std::string_view source) {
  TrackReader reader{std::string(source)};
  reader.text = text;
  nlohmann::json::sax_parse(text, &reader);
  return reader.finish();
}

DynamicModel read_dynamic_model_file(const std::filesystem::path& path) {
  return read_dynamic_model(read_file(path), path.string());
}

}  // namespace fapkit
