// The tolerant `.fap` reader. Rules (../shared/reference/FORMATS.md): `#` lines are
// comments anywhere; tokens split on any whitespace, CR included; the header is
// optional; the FAP 1/FAP 2 layout is decided from the number of tokens on the value
// line; values may be floats; a value line with the wrong number of tokens is an error.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <istream>
#include <iterator>
#include <limits>
#include <sstream>

#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"
#include "fapkit/base/limits.h"
#include "fapkit/fap/fap_io.h"

namespace fapkit {
namespace {

constexpr bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

// A line's whitespace-separated tokens, one at a time.
struct TokenCursor {
  const char* p;
  const char* end;
  explicit TokenCursor(std::string_view line) : p(line.data()), end(line.data() + line.size()) {}
  // Moves to the next token's first character; false at the end of the line.
  bool next() {
    while (p < end && is_space(*p)) ++p;
    return p < end;
  }
  // The token that starts at `start`, with p moved past it.
  std::string_view finish(const char* start) {
    while (p < end && !is_space(*p)) ++p;
    return {start, static_cast<std::size_t>(p - start)};
  }
};

// Splits one line into whitespace-separated tokens, reusing `tokens`' storage.
void tokenize(std::string_view line, std::vector<std::string_view>& tokens) {
  tokens.clear();
  for (TokenCursor c(line); c.next();) tokens.push_back(c.finish(c.p));
}

// A number token: integers take a fast path, anything else goes through from_chars.
bool parse_number(std::string_view t, double& out) {
  const char* p = t.data();
  const char* end = p + t.size();
  if (p < end && *p == '+') ++p;
  bool negative = false;
  const char* digits = p;
  if (p < end && *p == '-') {
    negative = true;
    ++p;
  }
  std::int64_t v = 0;
  const char* q = p;
  while (q < end && q - p < 15 && static_cast<unsigned>(*q - '0') < 10) v = v * 10 + (*q++ - '0');
  if (q == end && q > p) {
    out = static_cast<double>(negative ? -v : v);
    return true;
  }
  auto [stop, ec] = std::from_chars(digits, end, out);
  return ec == std::errc() && stop == end && std::isfinite(out);
}

class Reader {
 public:
  Reader(std::string_view text, std::string_view source, const FapReadOptions& options,
         FapReadReport& report)
      : text_(text), source_(source), options_(options), report_(report) {}

  FapStream run() {
    FapStream stream;
    stream.name.clear();
    bool have_mask = false;
    std::int64_t mask_line = 0;
    FapMask mask;
    while (next_line()) {
      if (have_mask) {
        check_frames(static_cast<std::int64_t>(stream.frames.size()) + 1, source_, line_no_);
        stream.frames.push_back(parse_values(mask));
        have_mask = false;
        continue;
      }
      if (fast_mask(mask)) {
        have_mask = true;
        mask_line = line_no_;
        continue;
      }
      tokenize_line();
      if (tokens_.size() >= kNumFaps || looks_like_short_mask()) {
        mask = parse_mask();  // a mask, or a clear error about its bits
        have_mask = true;
        mask_line = line_no_;
      } else if (!report_.had_header && stream.frames.empty() && looks_like_header()) {
        parse_header(stream);
      } else {
        skip_stray_line();
      }
    }
    if (!report_.had_header && stream.frames.empty()) {
      if (first_skipped_ > 0)
        throw Error(
            "expected a header '<version> <name> <fps> <frames>' or a mask line of 68 bits, found "
            "'" +
                first_skipped_text_ + "'",
            std::string(source_), first_skipped_);
      throw Error("empty: no header and no frames", std::string(source_));
    }
    if (have_mask)
      throw Error("mask line without a value line after it (truncated file?)", std::string(source_),
                  mask_line);
    if (report_.had_header &&
        report_.declared_frames != static_cast<std::int64_t>(stream.frames.size()))
      report_.warnings.push_back("header declares " + std::to_string(report_.declared_frames) +
                                 " frames, the file has " + std::to_string(stream.frames.size()));
    report_.numbering = detect_numbering(stream);
    return stream;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(what, std::string(source_), line_no_);
  }

  // Splits the current line into tokens_ (once per line).
  void tokenize_line() {
    if (!tokenized_) tokenize(line_, tokens_);
    tokenized_ = true;
  }

  // Advances to the next line that is neither blank nor a comment.
  bool next_line() {
    while (pos_ < text_.size()) {
      std::size_t nl = text_.find('\n', pos_);
      if (nl == std::string_view::npos) nl = text_.size();
      line_ = text_.substr(pos_, nl - pos_);
      pos_ = nl + 1;
      ++line_no_;
      std::size_t i = 0;
      while (i < line_.size() && is_space(line_[i])) ++i;
      if (i == line_.size() || line_[i] == '#') continue;
      tokenized_ = false;
      return true;
    }
    return false;
  }

  // Three or more 0/1 tokens: a mask, perhaps cut short (a lone 0 or 1 is a stray line).
  bool looks_like_short_mask() const {
    return tokens_.size() >= 3 &&
           std::all_of(tokens_.begin(), tokens_.end(),
                       [](std::string_view t) { return t == "0" || t == "1"; });
  }

  // A line that starts like "2.1 name 25 100": a version number, at least 3 tokens.
  bool looks_like_header() const {
    double version = 0;
    return tokens_.size() >= 3 && parse_number(tokens_[0], version) && version >= 1 && version < 4;
  }

  // Neither a header, a mask nor a value line where a frame should start: a lone number,
  // a timestamp, a stray word. Skipped with a warning (an error in strict mode).
  void skip_stray_line() {
    std::string text(line_.substr(0, 40));
    std::erase(text, '\r');
    if (line_.size() > 40) text += "…";
    if (options_.strict)
      fail("expected a header, a mask line of 68 bits or a value line, found '" + text + "'");
    if (first_skipped_ == 0) {
      first_skipped_ = line_no_;
      first_skipped_text_ = text;
    }
    report_.skipped_lines.push_back(line_no_);
    report_.warnings.push_back("line " + std::to_string(line_no_) +
                               ": skipped, neither a header, a mask nor a value line: '" + text +
                               "'");
  }

  // "<version> <name…> <fps> <nframes>": first token the version, last two fps and
  // frame count, everything between (spaces included) the name.
  void parse_header(FapStream& stream) {
    if (tokens_.size() < 3)
      fail("expected a header '<version> <name> <fps> <frames>' or a mask of 68 bits");
    double version = 0;
    if (!parse_number(tokens_[0], version) || version < 1 || version >= 4)
      fail("expected a version number such as 2.1 at the start of the header, found '" +
           std::string(tokens_[0]) + "'");
    report_.had_header = true;
    report_.version = std::string(tokens_[0]);
    double fps = 0, frames = 0;
    const std::string_view fps_token = tokens_[tokens_.size() - 2];
    const std::string_view count_token = tokens_.back();
    if (!parse_number(fps_token, fps) || !(fps >= kMinFapFps) || fps > kMaxFapFps)
      fail("expected a frame rate within 0.01..1e6 as the header's second-to-last field, found '" +
           std::string(fps_token) + "'");
    if (!parse_number(count_token, frames) || frames < 0 || frames != std::floor(frames) ||
        frames > 9e15)
      fail("expected a frame count (integer ≥ 0) as the header's last field, found '" +
           std::string(count_token) + "'");
    stream.fps = fps;
    report_.declared_frames = static_cast<std::int64_t>(frames);
    if (tokens_.size() > 3) {
      const char* b = tokens_[1].data();
      const char* e = tokens_[tokens_.size() - 3].data() + tokens_[tokens_.size() - 3].size();
      stream.name.assign(b, e);
      // CR is never part of a name (FORMATS.md: drop CR), wherever a writer left one.
      std::erase(stream.name, '\r');
    }
    // Reserve for the frames that can fit in what is left of the text, no more.
    const std::size_t fit = (text_.size() - std::min(pos_, text_.size())) / (2 * kNumFaps) + 1;
    stream.frames.reserve(
        std::min<std::size_t>(fit, static_cast<std::size_t>(std::min<double>(frames, 1e7))));
  }

  // The standard "b b b … b" layout, one character per bit, nothing after: the hot path.
  bool fast_mask(FapMask& mask) const {
    std::string_view l = line_;
    while (!l.empty() && is_space(l.back())) l.remove_suffix(1);
    if (l.size() != 2 * kNumFaps - 1) return false;
    mask.reset();
    for (int i = 0; i < kNumFaps; ++i) {
      const char c = l[2 * i];
      if (!((c == '0' || c == '1') && (i + 1 == kNumFaps || l[2 * i + 1] == ' '))) return false;
      if (c == '1') mask.set(i);
    }
    return true;
  }

  FapMask parse_mask() {
    tokenize_line();
    if (tokens_.size() < kNumFaps)
      fail("expected a mask line of 68 bits (0 or 1), found " + std::to_string(tokens_.size()) +
           " tokens");
    FapMask mask;
    for (int i = 0; i < kNumFaps; ++i) {
      const std::string_view t = tokens_[i];
      if (t == "1") {
        mask.set(i);
      } else if (t != "0") {
        fail("expected mask bit 0 or 1 for FAP " + std::to_string(i + 1) + ", found '" +
             std::string(t) + "'");
      }
    }
    if (tokens_.size() > kNumFaps && !warned_long_mask_) {
      warned_long_mask_ = true;
      report_.warnings.push_back("line " + std::to_string(line_no_) + ": mask of " +
                                 std::to_string(tokens_.size()) +
                                 " tokens; tokens past the 68th ignored");
    }
    return mask;
  }

  // Scans the current line into nums_, parsing as it goes (the hot path: no token
  // list). A token that is not a finite number becomes NaN; errors re-tokenize.
  void scan_numbers() {
    nums_.clear();
    for (TokenCursor c(line_); c.next();) {
      // Integer fast path: [-+]digits followed by whitespace or the end.
      const char* q = c.p;
      bool negative = false;
      if (*q == '-' || *q == '+') negative = *q++ == '-';
      std::int64_t v = 0;
      const char* digits = q;
      while (q < c.end && q - digits < 15 && static_cast<unsigned>(*q - '0') < 10)
        v = v * 10 + (*q++ - '0');
      if (q > digits && (q == c.end || is_space(*q))) {
        nums_.push_back(static_cast<double>(negative ? -v : v));
        c.p = q;
        continue;
      }
      double d = 0;
      nums_.push_back(parse_number(c.finish(c.p), d) ? d
                                                     : std::numeric_limits<double>::quiet_NaN());
    }
  }

  std::string token_text(std::size_t i) {
    tokenize(line_, tokens_);
    return i < tokens_.size() ? std::string(tokens_[i]) : std::string();
  }

  int field(std::size_t i, std::string_view what) {
    const double v = nums_[i];
    if (!(v == std::floor(v)) || std::abs(v) > 1e9)
      fail("expected an integer " + std::string(what) + ", found '" + token_text(i) + "'");
    return static_cast<int>(v);
  }

  FapFrame parse_values(const FapMask& mask) {
    scan_numbers();
    FapFrame frame;
    frame.mask = mask;
    const bool f1 = mask.test(0), f2 = mask.test(1);
    const std::size_t others = mask.count() - f1 - f2;
    const std::size_t n = nums_.size();
    const std::size_t extra = n - 1 >= others ? n - 1 - others : 0;
    int n1 = 0, n2 = 0;  // value tokens for FAP 1 and FAP 2
    bool ok = n >= 1 + others;
    if (ok) {
      if (f1 && f2) {
        // (1|4) + (1|6): 2, 5, 7, 10 are each reached one way only.
        struct Split {
          std::size_t extra;
          int n1, n2;
        };
        constexpr Split kSplits[] = {{2, 1, 1}, {5, 4, 1}, {7, 1, 6}, {10, 4, 6}};
        ok = false;
        for (const Split& sp : kSplits)
          if (sp.extra == extra) n1 = sp.n1, n2 = sp.n2, ok = true;
      } else if (f1) {
        ok = extra == 1 || extra == 4;
        n1 = static_cast<int>(extra);
      } else if (f2) {
        ok = extra == 1 || extra == 6;
        n2 = static_cast<int>(extra);
      } else {
        ok = extra == 0;
      }
    }
    if (!ok) {
      std::string expected = std::to_string(1 + others);
      if (f1 || f2) expected += " plus the FAP 1/2 fields";
      fail("expected " + expected + " tokens on the value line (frame number, then " +
           std::to_string(others) + " FAP values), found " + std::to_string(n));
    }
    const double number = nums_[0];
    if (!(number == std::floor(number)) || std::abs(number) > 9e15)
      fail("expected a frame number (integer) at the start of the value line, found '" +
           token_text(0) + "'");
    frame.number = static_cast<std::int64_t>(number);
    std::size_t t = 1;
    if (f1) {
      report_.fap1_fields = n1;
      if (n1 == 4) {
        frame.viseme = {field(t, "viseme_select1"), field(t + 1, "viseme_select2"),
                        field(t + 2, "viseme_blend"), field(t + 3, "viseme_def")};
      } else {
        frame.viseme.select1 = field(t, "viseme value");
      }
      t += n1;
    }
    if (f2) {
      report_.fap2_fields = n2;
      if (n2 == 6) {
        frame.expression = {
            field(t, "expression_select1"),     field(t + 1, "expression_intensity1"),
            field(t + 2, "expression_select2"), field(t + 3, "expression_intensity2"),
            field(t + 4, "init_face"),          field(t + 5, "expression_def")};
      } else {
        frame.expression.select1 = field(t, "expression value");
      }
      t += n2;
    }
    const double scale = options_.values_x20 ? 1.0 / 20 : 1.0;
    for (int i = 2; i < kNumFaps; ++i) {
      if (!mask.test(i)) continue;
      const double v = nums_[t];
      if (!(std::abs(v) <= 1e9))
        fail("expected a number for FAP " + std::to_string(i + 1) + " (" +
             std::string(fap_table()[i].name) + "), found '" + token_text(t) + "'");
      frame.values[i] = static_cast<float>(v * scale);
      ++t;
    }
    return frame;
  }

  static FrameNumbering detect_numbering(const FapStream& s) {
    const auto& f = s.frames;
    if (f.empty()) return FrameNumbering::Empty;
    auto steps_by = [&](std::int64_t start, std::int64_t step) {
      for (std::size_t i = 0; i < f.size(); ++i)
        if (f[i].number != start + static_cast<std::int64_t>(i) * step) return false;
      return true;
    };
    if (steps_by(0, 1)) return FrameNumbering::ZeroBased;
    if (steps_by(1, 1)) return FrameNumbering::OneBased;
    const auto ms = static_cast<std::int64_t>(std::llround(1000.0 / s.fps));
    if (f.size() > 1 && ms > 1 && (steps_by(0, ms) || steps_by(ms, ms)))
      return FrameNumbering::Milliseconds;
    if (f.size() > 1 && steps_by(f[0].number, 0)) return FrameNumbering::Constant;
    return FrameNumbering::Irregular;
  }

  std::string_view text_;
  std::string_view source_;
  const FapReadOptions& options_;
  FapReadReport& report_;
  std::size_t pos_ = 0;
  std::int64_t line_no_ = 0;
  std::string_view line_;
  std::vector<std::string_view> tokens_;
  std::vector<double> nums_;
  bool tokenized_ = false;
  bool warned_long_mask_ = false;
  std::int64_t first_skipped_ = 0;  // line of the first stray line, 0 if none
  std::string first_skipped_text_;
};

}  // namespace

std::string_view to_string(FrameNumbering n) {
  // In the enum's order (fap_io.h).
  constexpr std::string_view kNames[] = {"empty",        "0-based",  "1-based",
                                         "milliseconds", "constant", "irregular"};
  const auto i = static_cast<std::size_t>(n);
  return i < std::size(kNames) ? kNames[i] : "?";
}

FapStream read_fap(std::string_view text, std::string_view source, const FapReadOptions& options,
                   FapReadReport* report) {
  FapReadReport local;
  FapReadReport& r = report ? *report : local;
  r = {};
  return Reader(text, source, options, r).run();
}

FapStream read_fap(std::istream& in, std::string_view source, const FapReadOptions& options,
                   FapReadReport* report) {
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw Error("cannot read", std::string(source));
  return read_fap(text, source, options, report);
}

FapStream read_fap_file(const std::filesystem::path& path, const FapReadOptions& options,
                        FapReadReport* report) {
  const std::string text = read_file(path);
  return read_fap(text, path.string(), options, report);
}

}  // namespace fapkit
