// Bring your own tracker: OpenFace CSVs and 68-point tracks written from the synthetic
// population's ground truth, imported, and taken through the rest of the method.
#include "fapkit/pipeline/import.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <tuple>

#include "error_message.h"
#include "fapkit/analysis/dataset.h"
#include "fapkit/analysis/encode.h"
#include "fapkit/base/file_io.h"
#include "fapkit/converters/landmark_formats.h"
#include "fapkit/face/action_units.h"
#include "fapkit/face/animate.h"
#include "fapkit/face/model_io.h"
#include "fapkit/fap/tables.h"
#include "fapkit/pipeline/analyze.h"
#include "fapkit/pipeline/landmarks.h"
#include "fapkit/pipeline/synth.h"
#include "truth_landmarks.h"

namespace fapkit {
namespace {

namespace fs = std::filesystem;

// An OpenFace track of a truth file, as a perfect OpenFace would write it: frames numbered
// from 1, the landmarks on the truth's FDP points, the AU intensities of the truth's FAPs
// (the AU table inverted).
LandmarkTrack openface_of(const DynamicModel& truth, const FaceModel& model) {
  const LandmarkTrack aus = action_units_from_faps(encode_dynamic_model(truth, model));
  LandmarkTrack t;
  t.fps = truth.fps;
  for (std::size_t f = 0; f < truth.frames.size(); ++f) {
    LandmarkFrame lf;
    lf.number = static_cast<std::int64_t>(f) + 1;
    lf.time_s = static_cast<double>(f) / truth.fps;
    lf.confidence = 0.98;
    lf.points = test::truth_landmarks(truth.frames[f], model);
    lf.action_units = aus.frames[f].action_units;
    t.frames.push_back(lf);
  }
  return t;
}

class ImportRun : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fapkit_import_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);  // kept to look at when a figure is missed
  }
  fs::path dir_;
};

// The figure of the issue: import → encode reaches what the truth analysis reaches, per
// expression (within a point, and ≤ 10 %), and no FAP flips its sign. Measured on 20
// persons × 6 expressions: anger 4.6 → 4.3 %, disgust 5.7 → 5.6, fear 1.8 → 1.8, joy
// 6.2 → 6.2, sadness 3.3 → 3.0, surprise 7.0 → 7.1. (On the demo's 10 persons the truth
// itself gives surprise 10.5 % — its median person performs it at 1.1× the prototype —
// and the import 10.8 %; the other five are within 0.6 points of the truth there too.)
TEST_F(ImportRun, OpenFaceCsvsOfTheTruthRoundTripLikeTheTruthItself) {
  pipeline::SynthOptions so;
  so.dir = (dir_ / "data").string();
  so.persons = 20;
  so.width_px = 320;
  so.height_px = 240;
  so.texture_size_px = 128;
  pipeline::run_synth(so);
  const fs::path manifest = fs::path(so.dir) / "manifest.json";
  pipeline::AnalyzeOptions truth_run;
  truth_run.manifest = manifest;
  truth_run.out = dir_ / "truth";
  const pipeline::AnalyzeSummary truth = pipeline::run_analyze(truth_run);

  Dataset d = read_dataset(manifest);
  const FaceModel& model = builtin_face();
  fs::create_directories(d.root / "imported");
  for (DatasetItem& item : d.items) {
    const DynamicModel t = read_dynamic_model_file(d.root / item.truth);
    const fs::path csv = d.root / "imported" / (item.id + ".csv");
    write_file_atomic(csv, write_openface_csv(openface_of(t, model), /*full=*/true));
    pipeline::ImportOptions io;
    io.input = csv.string();
    io.output = (d.root / "imported" / (item.id + ".json")).string();
    io.expression = item.expression;
    io.person = item.person;
    const pipeline::ImportSummary s = pipeline::run_import(io);
    ASSERT_EQ(s.report.frames, static_cast<int>(t.frames.size()));
    ASSERT_EQ(s.report.interpolated, 0);
    EXPECT_NEAR(s.fps, so.fps, 1e-9) << "from OpenFace's timestamps";
    item.track = "imported/" + item.id + ".json";
  }
  const fs::path imported_manifest = d.root / "imported.json";
  write_dataset(imported_manifest, d);
  pipeline::AnalyzeOptions ao;
  ao.manifest = imported_manifest;
  ao.out = dir_ / "imported_out";
  const pipeline::AnalyzeSummary imported = pipeline::run_analyze(ao);
  ASSERT_EQ(imported.from_truth, 0);
  ASSERT_EQ(imported.expressions.size(), 6u);
  for (std::size_t e = 0; e < imported.expressions.size(); ++e) {
    const pipeline::ExpressionResult& r = imported.expressions[e];
    SCOPED_TRACE(r.analysis.expression);
    ASSERT_TRUE(r.has_prototype);
    std::printf("%-9s truth %4.1f %%  imported %4.1f %%  flipped %d\n",
                r.analysis.expression.c_str(),
                100 * truth.expressions[e].round_trip.mean_relative_error,
                100 * r.round_trip.mean_relative_error, r.round_trip.flipped);
    const double want = truth.expressions[e].round_trip.mean_relative_error;
    EXPECT_NEAR(r.round_trip.mean_relative_error, want, 0.01);
    EXPECT_LE(r.round_trip.mean_relative_error, 0.10);
    EXPECT_EQ(r.round_trip.flipped, 0);
  }
}

}  // namespace
}  // namespace fapkit

namespace fapkit {
namespace {

// The neutral landmarks of a synthetic person, moved as a head moves in the image: each
// frame rolled by `roll` radians about the face's centre, scaled and shifted.
Landmarks68 moved(const Landmarks68& l, double roll, double scale, Eigen::Vector2d shift) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : l) c += p;
  c /= 68.0;
  // Image y points down: a roll to the face's own right turns the image clockwise… seen
  // from the camera it is a rotation by −roll in the y-down frame.
  const Eigen::Rotation2Dd r(-roll);
  Landmarks68 out;
  for (std::size_t i = 0; i < 68; ++i) out[i] = c + shift + scale * (r * (l[i] - c));
  return out;
}

// The 68 landmarks of the model's face turned by (pitch, yaw, roll) radians, as FAPs 48–50
// turn it, seen at 90 px per model unit about (320, 240).
Landmarks68 turned_landmarks(const FaceAnimator& animator, const Eigen::Vector3d& angles) {
  FapFrame pose;
  for (int i = 0; i < 3; ++i) pose.set(48 + i, static_cast<float>(angles(i) * 1e5));
  const Vertices v = animator.shape(pose);
  Points2 turned(v.rows(), 2);
  turned.col(0) = (320 + 90 * v.col(0).array()).matrix();
  turned.col(1) = (240 - 90 * v.col(1).array()).matrix();
  return test::truth_landmarks(turned, animator.model());
}

// Head pose and gaze written as OpenFace's columns come back as FAPs 48–50 and 23–26
// within 2 %; the head's turn (its landmarks seen turned), roll, scale and shift in the
// image do not read as expression.
TEST_F(ImportRun, HeadPoseAndGazeBecomeTheirFapsAndHeadMotionIsNoExpression) {
  const FaceModel& model = builtin_face();
  const FaceAnimator animator(model);
  LandmarkTrack t;
  t.fps = 30;
  const int n = 31;
  for (int f = 0; f < n; ++f) {
    const double a = static_cast<double>(f) / (n - 1);  // 0 → 1
    LandmarkFrame lf;
    lf.number = f + 1;
    lf.time_s = f / 30.0;
    const double roll = 0.15 * a;
    lf.head = Eigen::Vector3d(-0.1 * a, 0.3 * a, roll);  // pitch up, yaw left, roll right
    // The landmarks of the model turned by that pose (as a tool sees a turning head),
    // then zoomed and shifted in the image.
    lf.points = moved(turned_landmarks(animator, *lf.head), 0, 1 + 0.2 * a, {25 * a, -12 * a});
    lf.gaze = Eigen::Vector2d(0.2 * a, -0.05 * a);  // eyes left and up
    t.frames.push_back(lf);
  }
  const fs::path csv = dir_ / "pose.csv";
  fs::create_directories(dir_);
  write_file_atomic(csv, write_openface_csv(t, /*full=*/true));
  pipeline::ImportOptions io;
  io.input = csv.string();
  io.output = (dir_ / "pose.json").string();
  const pipeline::ImportSummary s = pipeline::run_import(io);
  EXPECT_TRUE(s.has_head);
  EXPECT_TRUE(s.has_gaze);
  EncodeOptions at_30;
  at_30.fps = 30;
  const FapStream faps = encode_dynamic_model(read_dynamic_model_file(io.output), model, at_30);
  ASSERT_EQ(faps.frames.size(), static_cast<std::size_t>(n));
  const FapFrame& last = faps.frames.back();
  const std::pair<int, double> want[] = {{48, -10000}, {49, 30000}, {50, 15000}, {23, 20000},
                                         {24, 20000},  {25, -5000}, {26, -5000}};
  for (const auto& [fap, value] : want) {
    ASSERT_TRUE(last.has(fap)) << fap;
    EXPECT_NEAR(last.get(fap), value, 0.02 * std::abs(value)) << "FAP " << fap;
  }
  // The expression FAPs of a still face turned, zoomed and moved about the image: near 0
  // (a FAP unit is about 0.1 px here). Measured at the last frame (17° of yaw): at most 43
  // for the FAPs the landmarks see (the upper lip's outer midpoints and the lids), and 68
  // for the chin boss (FAP 18), which no landmark sees and the spring mesh places; read
  // without the head's angles, the same turn gives up to 251.
  for (int fap : observable_faps(model))
    EXPECT_LE(std::abs(last.get(fap)), fap == 18 ? 80 : 50)
        << "FAP " << fap << " " << fap_info(fap).name;
}

// A 68-point track carries no pose (dlib, face-api): the head's rotation comes from the
// nose and eye corners on the fitted face, so a turning head still reads as FAPs 48–50
// and not as expression.
TEST_F(ImportRun, AHeadTurnInLandmarksWithoutAPoseBecomesFaps48To50) {
  const FaceModel& model = builtin_face();
  const FaceAnimator animator(model);
  LandmarkTrack t;
  t.fps = 25;
  const int n = 31;
  const Eigen::Vector3d end(-0.1, 0.25, 0.1);  // pitch up, yaw left, roll right (radians)
  for (int f = 0; f < n; ++f) {
    LandmarkFrame lf;
    lf.number = f;
    lf.points = turned_landmarks(animator, end * f / (n - 1));
    t.frames.push_back(lf);
  }
  fs::create_directories(dir_);
  const fs::path file = dir_ / "turn.landmarks.json";
  write_file_atomic(file, write_landmarks_json(t));
  pipeline::ImportOptions io;
  io.source = pipeline::LandmarkSource::Landmarks;
  io.input = file.string();
  io.output = (dir_ / "turn.json").string();
  const pipeline::ImportSummary s = pipeline::run_import(io);
  EXPECT_TRUE(s.has_head);
  EXPECT_TRUE(s.report.head_from_landmarks);
  EncodeOptions at_25;
  at_25.fps = 25;
  const FapStream faps = encode_dynamic_model(read_dynamic_model_file(io.output), model, at_25);
  ASSERT_EQ(faps.frames.size(), static_cast<std::size_t>(n));
  const FapFrame& last = faps.frames.back();
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(last.get(48 + i), end(i) * 1e5, 0.05 * std::abs(end(i)) * 1e5) << "FAP " << 48 + i;
  // The expression FAPs stay near 0, as with OpenFace's pose above (measured: at most 56,
  // the chin boss no landmark sees); read without the estimated pose, the same turn makes
  // expressions of up to 213.
  DynamicModel without = read_dynamic_model_file(io.output);
  without.head.clear();
  const FapFrame unposed = encode_dynamic_model(without, model, at_25).frames.back();
  double posed_worst = 0, unposed_worst = 0;
  for (int fap : observable_faps(model)) {
    EXPECT_LE(std::abs(last.get(fap)), fap == 18 ? 80 : 50)
        << "FAP " << fap << " " << fap_info(fap).name;
    posed_worst = std::max(posed_worst, std::abs(static_cast<double>(last.get(fap))));
    unposed_worst = std::max(unposed_worst, std::abs(static_cast<double>(unposed.get(fap))));
  }
  EXPECT_GT(unposed_worst, 3 * posed_worst);
}

// Frames OpenFace did not find the face in, found with low confidence, or skipped, are
// placed between their neighbours and flagged.
TEST_F(ImportRun, UnconfidentAndMissingFramesAreInterpolatedAndFlagged) {
  const FaceModel& model = builtin_face();
  const Points2 neutral_px = test::frontal_pixels(model);
  const Landmarks68 neutral = test::truth_landmarks(neutral_px, model);
  LandmarkTrack t;
  for (int f : {0, 1, 2, 3, 5, 6}) {  // frame 4 skipped
    LandmarkFrame lf;
    lf.number = f;
    lf.points = moved(neutral, 0, 1, {2.0 * f, 0});
    if (f == 0) lf.success = false;          // before the first confident frame: held
    if (f == 2) lf.confidence = 0.3;         // low: between 1 and 3
    if (f == 5) (*lf.points)[62].y() = 1e4;  // nonsense, but success 0
    if (f == 5) lf.success = false;
    t.frames.push_back(lf);
  }
  LandmarkImportReport report;
  const DynamicModel m = track_from_landmarks(t, model, "builtin", {}, nullptr, &report);
  EXPECT_EQ(report.frames, 7);
  EXPECT_EQ(report.neutral_frame, 1);
  EXPECT_EQ(m.interpolated, (std::vector<int>{0, 2, 4, 5}));
  for (int f : m.interpolated)
    EXPECT_TRUE(std::all_of(m.lost[f].begin(), m.lost[f].end(), [](unsigned char l) { return l; }));
  // The shift is taken out with the head motion (keep_head_motion off): every frame is
  // the neutral; with it kept, the interpolated frames lie between their neighbours.
  for (const Points2& p : m.frames) EXPECT_LT((p - m.frames[0]).cwiseAbs().maxCoeff(), 1e-6);
  LandmarkImportOptions keep;
  keep.keep_head_motion = true;
  const DynamicModel k = track_from_landmarks(t, model, "builtin", keep);
  const auto x = [&](int f) { return k.frames[f](model.fdp.at("2.2")[0], 0); };
  EXPECT_NEAR(x(0), x(1), 1e-6);      // held before the first measured frame
  EXPECT_NEAR(x(2) - x(1), 2, 1e-6);  // 2 px a frame, as measured around it
  EXPECT_NEAR(x(4) - x(3), 2, 1e-6);  // 3 → 6 over three frames
  EXPECT_NEAR(x(5) - x(3), 4, 1e-6);
}

}  // namespace
}  // namespace fapkit

namespace fapkit {
namespace {

// Hostile landmark files: frame numbers that overflow the timeline or leave far more to
// interpolate than the file holds are refused at once, naming the file (INT64_MIN and
// INT64_MAX crashed; 0 and 200000 took 12 s and 2.7 GB); an output that is the input, or
// a frame rate that is not one, is refused before anything is written.
TEST_F(ImportRun, HostileFramesOutputsAndRatesAreRefused) {
  fs::create_directories(dir_);
  const Landmarks68 face =
      test::truth_landmarks(test::frontal_pixels(builtin_face()), builtin_face());
  auto file = [&](const std::string& name, std::vector<std::int64_t> numbers) {
    LandmarkTrack t;
    for (std::int64_t n : numbers) {
      LandmarkFrame f;
      f.number = n;
      f.points = face;
      t.frames.push_back(f);
    }
    const fs::path p = dir_ / name;
    write_file_atomic(p, write_landmarks_json(t));
    return p.string();
  };
  pipeline::ImportOptions io;
  io.source = pipeline::LandmarkSource::Landmarks;
  io.output = (dir_ / "hostile.track.json").string();
  // Frame numbers past ±2⁵³ are refused as they are read (read_whole), as in a CSV; those
  // within it that leave too much to interpolate, by the import.
  for (const auto& [name, numbers, says] :
       std::vector<std::tuple<std::string, std::vector<std::int64_t>, std::string>>{
           {"extremes.json", {INT64_MIN, INT64_MAX}, ": entry 0: frame: expected a whole number"},
           {"wide.json", {-(std::int64_t{1} << 53), std::int64_t{1} << 53}, ": frame numbers "},
           {"gap.json", {0, 200000}, ": frame numbers "}}) {
    io.input = file(name, numbers);
    const std::string m = test::message_of([&] { pipeline::run_import(io); });
    EXPECT_EQ(m.rfind(io.input + says, 0), 0u) << m;
    EXPECT_FALSE(fs::exists(io.output));
  }
  io.input = file("ok.json", {0, 1, 2});
  const std::string before = read_file(io.input);
  pipeline::ImportOptions same = io;
  same.output = io.input;
  EXPECT_EQ(test::message_of([&] { pipeline::run_import(same); }),
            io.input + ": the output would overwrite " + io.input);
  EXPECT_EQ(read_file(io.input), before);
  same = io;
  same.fitted = io.output;
  EXPECT_EQ(test::message_of([&] { pipeline::run_import(same); }),
            io.output + ": --fitted would overwrite " + io.output);
  for (double fps : {-5.0, std::nan(""), 1e6}) {
    pipeline::ImportOptions rate = io;
    rate.fps = fps;
    EXPECT_NE(test::message_of([&] { pipeline::run_import(rate); }).find("--fps must be"),
              std::string::npos);
  }
  EXPECT_FALSE(fs::exists(io.output));
}

// dlib's landmarks through a synthetic surprise, written by `fapkit landmarks`, read back by
// `import --landmarks`: the format has a writer and a reader, and the jaw drop comes out.
TEST_F(ImportRun, DlibLandmarksOfAVideoImportAndEncode) {
  if (!fs::exists(kDefaultLandmarkModel))
    GTEST_SKIP() << "needs " << kDefaultLandmarkModel
                 << " (Debian package libdlib-data); absent, so skipped";
  pipeline::SynthOptions so;
  so.dir = (dir_ / "data").string();
  so.persons = 1;
  so.expressions = {"surprise"};
  so.outlier_share = 0;
  pipeline::run_synth(so);
  pipeline::LandmarksOptions lo;
  lo.video = (dir_ / "data" / "p00_surprise" / "frames").string();
  lo.output = (dir_ / "surprise.landmarks.json").string();
  const pipeline::LandmarksSummary ls = pipeline::run_landmarks(lo);
  ASSERT_GT(ls.frames, 10);
  EXPECT_EQ(ls.found, ls.frames) << "dlib finds the synthetic face in every frame";
  EXPECT_EQ(ls.detections, (ls.frames + 9) / 10);  // every 10th frame, the box between
  pipeline::ImportOptions io;
  io.input = lo.output;
  io.source = pipeline::LandmarkSource::Landmarks;
  io.output = (dir_ / "surprise.track.json").string();
  io.fitted = (dir_ / "surprise.fitted.json").string();
  const pipeline::ImportSummary s = pipeline::run_import(io);
  EXPECT_EQ(s.report.frames, ls.frames);
  // The video's size comes with the landmarks: the track and the fitted face are the
  // video's, so resynth and track take that face (a guess from the landmarks' extent was
  // not: 427×390 for a 400×300 clip).
  const DynamicModel m = read_dynamic_model_file(io.output);
  EXPECT_EQ(m.image_width, so.width_px);
  EXPECT_EQ(m.image_height, so.height_px);
  const FittedFace fitted = read_fitted_face_file(io.fitted);
  EXPECT_EQ(fitted.image_width, so.width_px);
  EXPECT_EQ(fitted.image_height, so.height_px);
  const FapStream faps = encode_dynamic_model(m, builtin_face());
  double jaw = 0;
  for (const FapFrame& f : faps.frames) jaw = std::max<double>(jaw, f.get(3));
  // The prototype opens the jaw by 450; dlib on a synthetic face sees a good part of it.
  EXPECT_GT(jaw, 150) << "open_jaw";
}

}  // namespace
}  // namespace fapkit
