#include "fapkit/app/analyze_run.h"

#include <chrono>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>

#include "fapkit/analysis/encode.h"
#include "fapkit/analysis/fit.h"
#include "fapkit/face/model_io.h"
#include "fapkit/fap/error.h"
#include "fapkit/fap/fap_io.h"
#include "fapkit/fap/file_io.h"
#include "fapkit/player/sinks.h"

namespace fs = std::filesystem;

namespace fapkit {
namespace {

constexpr double kNominalEs = 100;  // pixels per normalised x unit (ES0 = 100 px)

}  // namespace

DynamicModel to_nominal(const NormalizedModel& m) {
  DynamicModel d;
  d.sequence = m.id;
  d.expression = m.expression;
  d.person = "representative";
  d.fps = 25;
  d.image_width = 640;
  d.image_height = 480;
  for (const Points2& f : m.frames) {
    Points2 p(f.rows(), 2);
    p.col(0) = (320 + kNominalEs * f.col(0).array()).matrix();
    p.col(1) =
        (170 - kNominalEs * m.aspect * f.col(1).array()).matrix();  // ENS0 + MNS0 = aspect ES0
    d.frames.push_back(p);
    d.lost.emplace_back(static_cast<std::size_t>(f.rows()), 0);
  }
  return d;
}

AnalyzeRunSummary run_analyze(const AnalyzeRunOptions& o, const Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  const Dataset d = read_dataset(o.manifest);
  if (d.items.empty())
    throw Error("the manifest lists no items: nothing to analyse", o.manifest.string());
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) throw Error("cannot create the output folder", o.out.string());
  AnalyzeRunSummary summary;
  std::map<std::string, std::vector<NormalizedModel>> classes;
  std::map<std::string, std::vector<bool>> planted;
  std::map<std::string, FaceModel> topologies;  // by model spec
  std::map<std::string, std::string> model_of;  // by expression class: the model of its first item
  // Progress counts the items, then the expression classes (known from the manifest).
  std::set<std::string> expressions;
  for (const DatasetItem& item : d.items) expressions.insert(item.expression);
  const int total = static_cast<int>(d.items.size() + expressions.size());
  int done = 0;
  for (const DatasetItem& item : d.items) {
    std::string file = item.track;
    if (file.empty()) {
      file = item.truth;
      ++summary.from_truth;
    }
    if (file.empty())
      throw Error("item '" + item.id + "' has neither a track nor a truth file",
                  o.manifest.string());
    DynamicModel m = read_dynamic_model_file(d.root / file);
    if (m.sequence.empty()) m.sequence = item.id;
    m.expression = item.expression;
    m.person = item.person;
    auto topo = topologies.find(m.model);
    if (topo == topologies.end())
      topo = topologies.emplace(m.model, load_face_model(m.model)).first;
    if (!m.frames.empty() && m.frames[0].rows() != topo->second.vertex_count())
      throw Error("has " + std::to_string(m.frames[0].rows()) + " nodes, its model '" + m.model +
                      "' has " + std::to_string(topo->second.vertex_count()),
                  (d.root / file).string());
    const auto [cls, first] = model_of.try_emplace(item.expression, m.model);
    const FaceModel& class_model = topologies.at(cls->second);
    if (class_model.triangles != topo->second.triangles)
      throw Error("class '" + item.expression + "' mixes face models of different topologies ('" +
                      cls->second + "' and, in item '" + item.id + "', '" + m.model +
                      "'): the models of one class must share one",
                  o.manifest.string());
    classes[item.expression].push_back(normalize(m, topo->second));
    planted[item.expression].push_back(item.outlier);
    ++summary.models;
    if (progress) progress(++done, total);
  }
  nlohmann::ordered_json report;
  report["format"] = "fapkit.analysis";
  report["version"] = 1;
  report["alpha"] = o.analysis.alpha;
  auto& jexpr = report["expressions"] = nlohmann::ordered_json::array();
  std::ostringstream csv, md, notes, rt;
  csv << "expression,models,trimmed,mad_untrimmed,mad_trimmed,objective_exact,objective_greedy,"
         "objective_set_median\n";
  md << "| expression | models | trimmed | MAD (no trimming) | MAD (trimmed) | eq. 7 exact | eq. 7 "
        "greedy |\n"
        "|---|---|---|---|---|---|---|\n";
  for (auto& [expression, models] : classes) {
    const FaceModel& topology = topologies.at(model_of.at(expression));
    ExpressionResult r;
    r.analysis = analyze_class(models, o.analysis);
    for (const auto& m : models) r.ids.push_back(m.id);
    for (int i : r.analysis.trimmed_models) r.trimmed_ids.push_back(models[i].id);
    for (std::size_t i = 0; i < models.size(); ++i)
      if (planted[expression][i]) r.planted_outliers.push_back(models[i].id);
    const fs::path dir = o.out / expression;
    fs::create_directories(dir, ec);
    r.representative = dir / "representative.json";
    const DynamicModel nominal = to_nominal(r.analysis.median);
    write_file_atomic(r.representative, write_dynamic_model(nominal, &topology));
    EncodeOptions eo;
    eo.fps = o.fps;
    eo.duration_s = o.duration_s;
    FapStream stream = encode_normalized(r.analysis.median, topology, eo);
    stream.name = expression;
    r.fap = o.out / (expression + ".fap");
    write_fap_file(r.fap, stream);
    if (const fs::path proto = d.root / d.prototypes / (expression + ".fap");
        !d.prototypes.empty() && fs::exists(proto)) {
      r.has_prototype = true;
      r.round_trip = compare_with_prototype(stream, read_fap_file(proto));
      rt << "\n### " << expression << ": mean |peak − prototype| / |prototype| "
         << std::lround(100 * r.round_trip.mean_relative_error) << " %, " << r.round_trip.flipped
         << " flipped\n\n| FAP | name | prototype | representative | error "
            "|\n|---|---|---|---|---|\n";
      for (const FapComparison& c : r.round_trip.faps)
        rt << "| " << c.fap << " | " << fap_info(c.fap).name << " | " << c.prototype << " | "
           << c.peak << " | " << std::lround(100 * c.relative_error) << " %"
           << (c.flipped ? " (flipped)" : "") << " |\n";
    }
    // Fig. 5: the representative's frames as wireframes.
    cv::Mat strip;
    for (const Points2& f : nominal.frames) {
      const cv::Mat canvas(480, 640, CV_8UC3, cv::Scalar(255, 255, 255));
      cv::Mat tile = draw_wireframe(canvas, topology, f)(cv::Rect(160, 0, 320, 480)).clone();
      strip = strip.empty() ? tile : (cv::hconcat(strip, tile, strip), strip);
    }
    cv::putText(strip, expression + " (generalized median, 5 frames)", {10, 24},
                cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
    r.picture = o.out / (expression + "_frames.png");
    write_image(r.picture, strip);

    const ClassAnalysis& a = r.analysis;
    char line[512];
    std::snprintf(line, sizeof line, "%s,%d,%zu,%.5f,%.5f,%.6f,%.6f,%.6f\n", expression.c_str(),
                  a.models, a.trimmed_models.size(), a.mad_untrimmed, a.mad, a.objective_exact,
                  a.objective_greedy, a.objective_set_median);
    csv << line;
    char mad[32] = "n/a";
    if (!std::isnan(a.mad)) std::snprintf(mad, sizeof mad, "%.4f", a.mad);
    std::snprintf(line, sizeof line, "| %s | %d | %zu | %.4f | %s | %.5f | %.5f |\n",
                  expression.c_str(), a.models, a.trimmed_models.size(), a.mad_untrimmed, mad,
                  a.objective_exact, a.objective_greedy);
    md << line;
    if (!a.note.empty()) notes << "\n" << expression << ": " << a.note << ".\n";
    jexpr.push_back({{"expression", expression},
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
                     {"representative", fs::relative(r.representative, o.out).string()}});
    summary.expressions.push_back(std::move(r));
    if (progress) progress(++done, total);
  }
  md << "\nMAD: eq. (8), in normalised units (x per ES0, y per ENS0 + MNS0); trimming α = "
     << o.analysis.alpha << " per displacement set (eq. 6).\n"
     << notes.str();
  write_file_atomic(o.out / "dispersion.csv", csv.str());
  write_file_atomic(o.out / "dispersion.md", md.str());
  write_file_atomic(o.out / "analysis.json", report.dump(1) + "\n");
  if (!rt.str().empty())
    write_file_atomic(o.out / "roundtrip.md",
                      "# Round trip: representatives against the prototypes\n\nPeak = the signed "
                      "value of largest "
                      "magnitude over the stream.\n" +
                          rt.str());
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace fapkit
