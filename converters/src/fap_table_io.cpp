#include "fapkit/converters/fap_table_io.h"

#include <charconv>
#include <cmath>

#include "csv.h"
#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"
#include "fapkit/base/limits.h"
#include "fapkit/base/text.h"
#include "fapkit/face/json_document.h"
#include "fapkit/fap/fap_io.h"

namespace fapkit {
namespace {

constexpr const char* kVisemeFields[] = {"viseme_select1", "viseme_select2", "viseme_blend",
                                         "viseme_def"};
constexpr const char* kExpressionFields[] = {"expression_select1", "expression_intensity1",
                                             "expression_select2", "expression_intensity2",
                                             "init_face",          "expression_def"};

int* viseme_field(Viseme& v, int i) {
  int* f[] = {&v.select1, &v.select2, &v.blend, &v.def};
  return f[i];
}
int* expression_field(Expression& e, int i) {
  int* f[] = {&e.select1, &e.intensity1, &e.select2, &e.intensity2, &e.init_face, &e.def};
  return f[i];
}

}  // namespace

std::string write_fap_csv(const FapStream& s) {
  std::string out = "# name: " + s.name + "\n# fps: ";
  append_number(out, s.fps);
  out += "\nframe";
  for (const char* f : kVisemeFields) out += std::string(",") + f;
  for (const char* f : kExpressionFields) out += std::string(",") + f;
  for (int fap = 3; fap <= kNumFaps; ++fap) out += "," + std::string(fap_info(fap).name);
  out += '\n';
  for (const FapFrame& f : s.frames) {
    append_number(out, f.number);
    Viseme v = f.viseme;
    for (int i = 0; i < 4; ++i) {
      out += ',';
      if (f.has(1)) append_number(out, *viseme_field(v, i));
    }
    Expression e = f.expression;
    for (int i = 0; i < 6; ++i) {
      out += ',';
      if (f.has(2)) append_number(out, *expression_field(e, i));
    }
    for (int fap = 3; fap <= kNumFaps; ++fap) {
      out += ',';
      if (f.has(fap)) append_number(out, f.get(fap));
    }
    out += '\n';
  }
  return out;
}

FapStream read_fap_csv(std::string_view text, std::string_view source) {
  FapStream s;
  csv::Lines lines(text, source);
  const std::string& src = lines.source();
  bool header_seen = false;
  constexpr std::size_t kColumns = 1 + 4 + 6 + (kNumFaps - 2);
  while (lines.next()) {
    const std::int64_t line_no = lines.line_number();
    std::string_view line = lines.line();
    if (line.front() == '#') {
      line = csv::trim(line.substr(1));
      if (line.starts_with("name:")) s.name = std::string(csv::trim(line.substr(5)));
      if (line.starts_with("fps:")) {
        if (!csv::parse_number(csv::trim(line.substr(4)), s.fps) || !(s.fps > 0))
          throw Error("expected fps > 0", src, line_no);
      }
      continue;
    }
    const std::vector<std::string_view>& cells = lines.cells();
    if (cells.size() != kColumns)
      throw Error("expected " + std::to_string(kColumns) + " columns, found " +
                      std::to_string(cells.size()),
                  src, line_no);
    if (!header_seen) {
      if (cells[0] != "frame")
        throw Error("expected the header row 'frame,viseme_select1,…'", src, line_no);
      lines.set_header({cells.begin(), cells.end()});
      header_seen = true;
      continue;
    }
    check_frames(static_cast<std::int64_t>(s.frames.size()) + 1, src, line_no);
    FapFrame f;
    f.number = lines.whole(0);
    auto group = [&](std::size_t first, int n, auto field_of, int fap) {
      int present = 0;
      for (int i = 0; i < n; ++i) present += !cells[first + i].empty();
      if (present == 0) return;
      if (present != n)
        throw Error("FAP " + std::to_string(fap) + ": fill all its fields or none", src, line_no);
      f.mask.set(fap - 1);
      for (int i = 0; i < n; ++i)
        *field_of(i) = static_cast<int>(lines.number(first + i, -1e9, 1e9, "a field value"));
    };
    group(
        1, 4, [&](int i) { return viseme_field(f.viseme, i); }, 1);
    group(
        5, 6, [&](int i) { return expression_field(f.expression, i); }, 2);
    for (int fap = 3; fap <= kNumFaps; ++fap) {
      const std::size_t column = 11 + fap - 3;
      if (!cells[column].empty())
        f.set(fap, static_cast<float>(lines.number(column, -1e9, 1e9, "a FAP value")));
    }
    s.frames.push_back(f);
  }
  if (!header_seen) throw Error("no header row 'frame,…' found", src);
  return s;
}

std::string write_fap_json(const FapStream& s) {
  nlohmann::ordered_json j = json_document("fapkit.fap");
  j["name"] = s.name;
  j["fps"] = s.fps;
  auto& frames = j["frames"] = nlohmann::ordered_json::array();
  for (const FapFrame& f : s.frames) {
    nlohmann::ordered_json jf;
    jf["number"] = f.number;
    if (f.has(1)) {
      Viseme v = f.viseme;
      for (int i = 0; i < 4; ++i) jf["viseme"][kVisemeFields[i]] = *viseme_field(v, i);
    }
    if (f.has(2)) {
      Expression e = f.expression;
      for (int i = 0; i < 6; ++i) jf["expression"][kExpressionFields[i]] = *expression_field(e, i);
    }
    auto& faps = jf["faps"] = nlohmann::ordered_json::object();
    for (int fap = 3; fap <= kNumFaps; ++fap)
      if (f.has(fap)) faps[std::string(fap_info(fap).name)] = f.get(fap);
    frames.push_back(std::move(jf));
  }
  return j.dump(1) + "\n";
}

FapStream read_fap_json(std::string_view text, std::string_view source) {
  return read_json_document<FapStream>(
      text, source, "fapkit.fap", "",
      [&](const nlohmann::json& j, FapStream& s, const std::string& src) {
        s.name = j.value("name", "");
        s.fps = read_fps(j, src);
        check_frames(static_cast<std::int64_t>(j.at("frames").size()), src);
        for (const auto& jf : j.at("frames")) {
          FapFrame f;
          const std::string frame = "frame " + std::to_string(s.frames.size());
          f.number = jf.contains("number") ? read_whole(jf["number"], frame + ": number", src)
                                           : static_cast<std::int64_t>(s.frames.size());
          // The FAP 1 and 2 fields: integers within ±1e9, as the .fap reader takes them.
          auto field = [&](const char* group, const char* name) {
            const auto& g = jf[group];
            if (!g.is_object() || !g.contains(name)) return 0;
            const std::int64_t v = read_whole(g[name], frame + ": " + name, src);
            if (std::abs(v) > 1'000'000'000)
              throw Error(frame + ": " + name + ": expected an integer within ±1e9, found " +
                              g[name].dump(),
                          src);
            return static_cast<int>(v);
          };
          if (jf.contains("viseme")) {
            f.mask.set(0);
            for (int i = 0; i < 4; ++i)
              *viseme_field(f.viseme, i) = field("viseme", kVisemeFields[i]);
          }
          if (jf.contains("expression")) {
            f.mask.set(1);
            for (int i = 0; i < 6; ++i)
              *expression_field(f.expression, i) = field("expression", kExpressionFields[i]);
          }
          if (jf.contains("faps")) {
            for (const auto& [name, value] : jf["faps"].items()) {
              const FapInfo* info = find_fap(name);
              if (!info || info->number < 3)
                throw Error(frame + ": unknown FAP '" + name + "'", src);
              const double v = value.is_number() ? value.get<double>() : NAN;
              if (!(std::abs(v) <= 1e9))  // as the .fap reader; a float holds it
                throw Error(frame + ": FAP '" + name + "': expected a number within ±1e9, found " +
                                value.dump(),
                            src);
              f.set(info->number, static_cast<float>(v));
            }
          }
          s.frames.push_back(f);
        }
      });
}

FapStream read_fap_any(const std::filesystem::path& path, const FapReadOptions& options) {
  const std::string ext = path.extension().string();
  if (ext == ".csv") return read_fap_csv(read_file(path), path.string());
  if (ext == ".json") return read_fap_json(read_file(path), path.string());
  return read_fap_file(path, options);
}

void write_fap_any(const std::filesystem::path& path, const FapStream& stream) {
  const std::string ext = path.extension().string();
  if (ext == ".csv") return write_file_atomic(path, write_fap_csv(stream));
  if (ext == ".json") return write_file_atomic(path, write_fap_json(stream));
  if (ext == ".fap") return write_fap_file(path, stream);
  throw Error("unknown output format '" + ext + "' (expected .fap, .csv or .json)", path.string());
}

}  // namespace fapkit
