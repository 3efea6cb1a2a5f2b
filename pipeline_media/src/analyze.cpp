#include "fapkit/pipeline/analyze.h"

#include <chrono>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>

#include "fapkit/analysis/dataset.h"
#include "fapkit/analysis/encode.h"
#include "fapkit/vision/fit.h"
#include "fapkit/face/model_io.h"
#include "fapkit/base/error.h"
#include "fapkit/fap/fap_io.h"
#include "fapkit/base/file_io.h"
#include "fapkit/base/output_plan.h"
#include "fapkit/player/sinks.h"

namespace fs = std::filesystem;

namespace fapkit::pipeline {
namespace {

// The dataset's models, normalised, by expression class.
struct Classes {
  std::map<std::string, std::vector<NormalizedModel>> models;
  std::map<std::string, std::vector<bool>> planted;  // the manifest's outlier flags
  std::map<std::string, FaceModel> topologies;       // by model spec
  std::map<std::string, std::string> model_of;       // by class: the model of its first item
  Dataset dataset;
};

// Reads one item's track (or, without one, its truth) and files it under its class.
void add_item(const DatasetItem& item, const AnalyzeOptions& o, Classes& c,
              AnalyzeSummary& summary) {
  std::string file = item.track;
  if (file.empty()) {
    file = item.truth;
    ++summary.from_truth;
  }
  if (file.empty())
    throw Error("item '" + item.id + "' has neither a track nor a truth file", o.manifest.string());
  const fs::path path = c.dataset.root / file;
  DynamicModel m = read_dynamic_model_file(path);
  if (m.sequence.empty()) m.sequence = item.id;
  m.expression = item.expression;
  m.person = item.person;
  auto topo = c.topologies.find(m.model);
  if (topo == c.topologies.end())
    topo = c.topologies.emplace(m.model, load_face_model(m.model)).first;
  if (!m.frames.empty() && m.frames[0].rows() != topo->second.vertex_count())
    throw Error("has " + std::to_string(m.frames[0].rows()) + " nodes, its model '" + m.model +
                    "' has " + std::to_string(topo->second.vertex_count()),
                path.string());
  const auto cls = c.model_of.try_emplace(item.expression, m.model).first;
  if (c.topologies.at(cls->second).triangles != topo->second.triangles)
    throw Error("class '" + item.expression + "' mixes face models of different topologies ('" +
                    cls->second + "' and, in item '" + item.id + "', '" + m.model +
                    "'): the models of one class must share one",
                o.manifest.string());
  c.models[item.expression].push_back(normalize(m, topo->second));
  c.planted[item.expression].push_back(item.outlier);
  ++summary.models;
}

// Fig. 5: the representative's frames as wireframes, side by side.
cv::Mat frames_strip(const DynamicModel& nominal, const FaceModel& topology,
                     const std::string& expression) {
  constexpr int kTileWidthPx = kNominalWidthPx / 2;  // the face's half of the nominal frame
  cv::Mat strip;
  for (const Points2& f : nominal.frames) {
    const cv::Mat canvas(kNominalHeightPx, kNominalWidthPx, CV_8UC3, cv::Scalar(255, 255, 255));
    const cv::Rect face_part((kNominalWidthPx - kTileWidthPx) / 2, 0, kTileWidthPx,
                             kNominalHeightPx);
    cv::Mat tile = draw_wireframe(canvas, topology, f)(face_part).clone();
    strip = strip.empty() ? tile : (cv::hconcat(strip, tile, strip), strip);
  }
  cv::putText(strip, expression + " (generalized median, 5 frames)", {10, 24},
              cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
  return strip;
}

// The text reports, filled one expression at a time.
struct Reports {
  nlohmann::ordered_json json;
  std::ostringstream csv, md, notes, round_trip;
};

void report_round_trip(const std::string& expression, const FapRoundTrip& r, Reports& out) {
  out.round_trip << "\n### " << expression << ": mean |peak − prototype| / |prototype| "
                 << std::round(1000 * r.mean_relative_error) / 10 << " %, " << r.flipped
                 << " flipped\n\n| FAP | name | prototype | representative | error "
                    "|\n|---|---|---|---|---|\n";
  for (const FapComparison& c : r.faps)
    out.round_trip << "| " << c.fap << " | " << fap_info(c.fap).name << " | " << c.prototype
                   << " | " << c.peak << " | " << std::lround(100 * c.relative_error) << " %"
                   << (c.flipped ? " (flipped)" : "") << " |\n";
}

void report_dispersion(const ExpressionResult& r, const fs::path& out_dir, Reports& out) {
  const ClassAnalysis& a = r.analysis;
  const std::string& expression = a.expression;
  char line[512];
  std::snprintf(line, sizeof line, "%s,%d,%zu,%.5f,%.5f,%.6f,%.6f,%.6f\n", expression.c_str(),
                a.models, a.trimmed_models.size(), a.mad_untrimmed, a.mad, a.objective_exact,
                a.objective_greedy, a.objective_set_median);
  out.csv << line;
  char mad[32] = "n/a";
  if (!std::isnan(a.mad)) std::snprintf(mad, sizeof mad, "%.4f", a.mad);
  std::snprintf(line, sizeof line, "| %s | %d | %zu | %.4f | %s | %.5f | %.5f |\n",
                expression.c_str(), a.models, a.trimmed_models.size(), a.mad_untrimmed, mad,
                a.objective_exact, a.objective_greedy);
  out.md << line;
  if (!a.note.empty()) out.notes << "\n" << expression << ": " << a.note << ".\n";
  out.json["expressions"].push_back(
      {{"expression", expression},
       {"models", a.models},
       {"ids", r.ids},
       {"trimmed", r.trimmed_ids},
       {"planted_outliers", r.planted_outliers},
       {"mad_untrimmed", a.mad_untrimmed},
       {"mad", a.mad},
       {"objective_exact", a.objective_exact},
       {"objective_greedy", a.objective_greedy},
       {"objective_set_median", a.objective_set_median},
       {"note", a.note},
       {"fap", r.fap.filename().string()},
       {"picture", r.picture.filename().string()},
       {"representative", fs::relative(r.representative, out_dir).string()}});
}

// One class: its analysis, representative, stream, picture and round trip.
ExpressionResult analyse_expression(const std::string& expression,
                                    const std::vector<NormalizedModel>& models, const Classes& c,
                                    const AnalyzeOptions& o, Reports& reports) {
  const FaceModel& topology = c.topologies.at(c.model_of.at(expression));
  ExpressionResult r;
  r.analysis = analyze_class(models, o.analysis);
  for (const auto& m : models) r.ids.push_back(m.id);
  for (int i : r.analysis.trimmed_models) r.trimmed_ids.push_back(models[i].id);
  for (std::size_t i = 0; i < models.size(); ++i)
    if (c.planted.at(expression)[i]) r.planted_outliers.push_back(models[i].id);
  const fs::path dir = o.out / expression;
  make_output_folder(dir);
  r.representative = dir / "representative.json";
  const DynamicModel nominal = to_nominal(r.analysis.median);
  write_file_atomic(r.representative, write_dynamic_model(nominal, &topology));
  fapkit::EncodeOptions eo;
  eo.fps = o.fps;
  eo.duration_s = o.duration_s;
  FapStream stream = encode_normalized(r.analysis.median, topology, eo);
  stream.name = expression;
  r.fap = o.out / (expression + ".fap");
  write_fap_file(r.fap, stream);
  const Dataset& d = c.dataset;
  if (const fs::path proto = d.root / d.prototypes / (expression + ".fap");
      !d.prototypes.empty() && fs::exists(proto)) {
    r.has_prototype = true;
    r.round_trip = compare_with_prototype(stream, read_fap_file(proto));
    report_round_trip(expression, r.round_trip, reports);
  }
  r.picture = o.out / (expression + "_frames.png");
  write_image(r.picture, frames_strip(nominal, topology, expression));
  report_dispersion(r, o.out, reports);
  return r;
}

void write_reports(const AnalyzeOptions& o, Reports& r) {
  r.md << "\nMAD: eq. (8), in normalised units (x per ES0, y per ENS0 + MNS0); trimming α = "
       << o.analysis.alpha << " per displacement set (eq. 6).\n"
       << r.notes.str();
  write_file_atomic(o.out / "dispersion.csv", r.csv.str());
  write_file_atomic(o.out / "dispersion.md", r.md.str());
  write_file_atomic(o.out / "analysis.json", r.json.dump(1) + "\n");
  if (!r.round_trip.str().empty())
    write_file_atomic(o.out / "roundtrip.md",
                      "# Round trip: representatives against the prototypes\n\nPeak = the signed "
                      "value of largest magnitude over the stream.\n" +
                          r.round_trip.str());
}

}  // namespace

DynamicModel to_nominal(const NormalizedModel& m) {
  DynamicModel d;
  d.sequence = m.id;
  d.expression = m.expression;
  d.person = "representative";
  d.fps = 25;
  d.image_width = kNominalWidthPx;
  d.image_height = kNominalHeightPx;
  for (const Points2& f : m.frames) {
    Points2 p(f.rows(), 2);
    p.col(0) = (kNominalCentreXPx + kNominalEs0Px * f.col(0).array()).matrix();
    // y is normalised by ENS0 + MNS0 = aspect × ES0.
    p.col(1) = (kNominalEyeLineYPx - kNominalEs0Px * m.aspect * f.col(1).array()).matrix();
    d.frames.push_back(p);
    d.lost.emplace_back(static_cast<std::size_t>(f.rows()), 0);
  }
  return d;
}

AnalyzeSummary run_analyze(const AnalyzeOptions& o, const Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  if (!(o.analysis.alpha >= 0 && o.analysis.alpha < 1))
    throw Error("--alpha must be within [0, 1)");
  Classes c;
  c.dataset = read_dataset(o.manifest);
  if (c.dataset.items.empty())
    throw Error("the manifest lists no items: nothing to analyse", o.manifest.string());
  make_output_folder(o.out);
  AnalyzeSummary summary;
  // Progress counts the items, then the expression classes (known from the manifest).
  std::set<std::string> expressions;
  for (const DatasetItem& item : c.dataset.items) expressions.insert(item.expression);
  const int total = static_cast<int>(c.dataset.items.size() + expressions.size());
  int done = 0;
  for (const DatasetItem& item : c.dataset.items) {
    add_item(item, o, c, summary);
    if (progress) progress(++done, total);
  }
  Reports reports;
  reports.json = {{"format", "fapkit.analysis"},
                  {"version", 1},
                  {"alpha", o.analysis.alpha},
                  {"expressions", nlohmann::ordered_json::array()}};
  reports.csv << "expression,models,trimmed,mad_untrimmed,mad_trimmed,objective_exact,"
                 "objective_greedy,objective_set_median\n";
  reports.md << "| expression | models | trimmed | MAD (no trimming) | MAD (trimmed) | eq. 7 "
                "exact | eq. 7 greedy |\n|---|---|---|---|---|---|---|\n";
  for (const auto& [expression, models] : c.models) {
    summary.expressions.push_back(analyse_expression(expression, models, c, o, reports));
    if (progress) progress(++done, total);
  }
  write_reports(o, reports);
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace fapkit::pipeline
