// Tracking on synthetic sequences with known ground truth.
#include "fapkit/vision/track.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "error_message.h"
#include "fapkit/analysis/dataset.h"
#include "fapkit/analysis/encode.h"
#include "fapkit/analysis/head_pose.h"
#include "fapkit/analysis/synthesis.h"
#include "fapkit/base/error.h"
#include "fapkit/face/model_io.h"
#include "fapkit/fap/human_range.h"
#include "fapkit/pipeline/synth.h"
#include "fapkit/player/renderer.h"
#include "fapkit/vision/fit.h"
#include "fapkit/vision/landmarks.h"

namespace fapkit {
namespace {

namespace fs = std::filesystem;

// One person performing one expression over `frames` frames, in a folder of its own per
// process (ctest runs each test in its own process, in parallel).
fs::path synth_one(const std::string& name, const std::string& expression, int frames) {
  const fs::path dir = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  pipeline::SynthOptions o;
  o.dir = dir.string();
  o.persons = 1;
  o.expressions = {expression};
  o.outlier_share = 0;
  o.min_frames = o.max_frames = frames;
  pipeline::run_synth(o);
  return dir;
}

// The fitted face's renderer with its photo as texture and background (the full head).
std::unique_ptr<Renderer> photo_renderer(const FittedFace& face) {
  const cv::Mat photo = cv::imread(face.image);
  if (photo.empty()) throw Error("cannot read " + face.image);
  RenderOptions ro;
  ro.width = ro.image_width = face.image_width;
  ro.height = ro.image_height = face.image_height;
  const FaceModel model = face.as_model(builtin_face());
  auto r = std::make_unique<Renderer>(model, ro);
  r->set_background(
      background_without_face(photo, face.photo_uvs(), model.triangles));  // as play does
  r->set_texture(photo, face.photo_uvs());
  return r;
}

// A stream applied to the fitted face and drawn by `renderer` into `folder` as PNG frames.
fs::path play_to_frames(const FapStream& stream, const FittedFace& face, Renderer& renderer,
                        const fs::path& folder) {
  const Animation a = apply_stream(stream, builtin_face(), face);
  fs::create_directories(folder);
  for (std::size_t f = 0; f < a.frames.size(); ++f) {
    char file[32];
    std::snprintf(file, sizeof file, "frame_%05zu.png", f);
    cv::imwrite((folder / file).string(), renderer.render(pixels_to_up(a.frames[f])));
  }
  return folder;
}

class TrackTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { dir_ = synth_one("fapkit_track_test", "surprise", 24); }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
};
fs::path TrackTest::dir_;

// The model-based tracker (the default) from the true fit: within half a pixel at the
// last frame (the issue's figure), better than KLT + deformation, which is about as good
// as plain KLT; and encode of its track gives back the FAPs the truth gives.
TEST_F(TrackTest, ModelBasedFollowsTheGroundTruth) {
  const Dataset d = read_dataset(dir_ / "manifest.json");
  ASSERT_EQ(d.items.size(), 1u);
  const fs::path seq = d.root / d.items[0].id;
  const FittedFace init = read_fitted_face_file(seq / "fitted_truth.json");
  const DynamicModel truth = read_dynamic_model_file(seq / "truth.json");
  auto run = [&](TrackMethod method, bool deform) {
    FrameSource frames((seq / "frames").string());
    TrackOptions o;
    o.method = method;
    o.deform = deform;
    // synth draws the control mesh as it is: the tracker takes the flat triangles it drew.
    // (On the smooth surface the inner lower lip comes back −16 of 0, the jaw's drop 687.)
    o.smooth_surface = false;
    TrackSummary summary;
    DynamicModel m = track(frames, builtin_face(), init, o, &summary);
    EXPECT_TRUE(summary.warnings.empty());
    EXPECT_EQ(m.frames.size(), truth.frames.size());
    return m;
  };
  const DynamicModel model = run(TrackMethod::Model, true);
  const auto e_model = tracking_error(model, truth);
  const auto e_klt = tracking_error(run(TrackMethod::Klt, true), truth);
  const auto e_plain = tracking_error(run(TrackMethod::Klt, false), truth);
  EXPECT_NEAR(e_model[0], 0, 1e-3);  // frame 0 is the fitted neutral
  // The jaw drops tens of pixels.
  EXPECT_GT((truth.frames.back() - truth.frames.front()).rowwise().norm().maxCoeff(), 20);
  EXPECT_LE(e_model.back(), 0.5);
  EXPECT_LT(e_model.back(), e_klt.back());
  // The deformation places the nodes KLT loses; on this one sequence, where the textured
  // lips keep plain KLT on them, it may cost a little, never much.
  EXPECT_LE(e_klt.back(), 1.25 * e_plain.back());
  const FapStream from_track = encode_dynamic_model(model, builtin_face());
  const FapStream from_truth = encode_dynamic_model(truth, builtin_face());
  // Jaw and brows within 10 %; the inner lip and the lid, which border the mouth's and
  // the eye's openings rather than textured skin, within 20 % (KLT misses by ~50 %).
  for (auto [fap, share] :
       std::vector<std::pair<int, double>>{{3, 0.1}, {31, 0.1}, {33, 0.1}, {19, 0.2}}) {
    const double want = from_truth.frames.back().get(fap);
    EXPECT_NEAR(from_track.frames.back().get(fap), want, share * std::abs(want) + 5)
        << fap_info(fap).name;
  }
  // The inner lower lip rides on the jaw (surprise moves it by no FAP of its own): within
  // 2 % of the jaw's drop (measured 8 of 720).
  EXPECT_NEAR(from_track.frames.back().get(5), from_truth.frames.back().get(5),
              0.02 * std::abs(from_truth.frames.back().get(3)));
}

// Anger presses the lips together past contact (FAPs 4 and 5): one lip slides over the
// other, and the tracker must not compare the lip behind with the one in front. From the
// true fit: FAP 4 (the upper lip, behind) 48 of the truth's 76 (37 % off), FAP 5 within
// half — a lower lip pressed up 3 px stretches a texture of vertical furrows, which the
// image hardly shows.
TEST(TrackPressedLips, FollowTheTruth) {
  const fs::path dir = synth_one("fapkit_lips_test", "anger", 16);
  const fs::path seq = dir / "p00_anger";
  const FittedFace init = read_fitted_face_file(seq / "fitted_truth.json");
  const DynamicModel truth = read_dynamic_model_file(seq / "truth.json");
  FrameSource frames((seq / "frames").string());
  TrackOptions o;
  o.smooth_surface = false;  // synth's flat triangles (on the smooth surface FAP 4 is 36)
  const DynamicModel model = track(frames, builtin_face(), init, o);
  const FapStream from_track = encode_dynamic_model(model, builtin_face());
  const FapStream from_truth = encode_dynamic_model(truth, builtin_face());
  for (auto [fap, share] : {std::pair{4, 0.4}, std::pair{5, 0.5}}) {
    const double want = from_truth.frames.back().get(fap), got = from_track.frames.back().get(fap);
    EXPECT_GT(std::abs(want), 40) << "the lips press";
    EXPECT_NEAR(got, want, share * std::abs(want)) << fap_info(fap).name;
  }
  fs::remove_all(dir);
}

// Head motion alone (the issue's figure): FAPs 48–50 ramped to ±0.15 rad, each alone and
// all together, played on a fitted face (its photo as texture and background, the full
// head), tracked and encoded. The head comes back as FAPs 48–50 within 5 % of the played
// angles, and no expression FAP moves by more than a few tens of units on any frame.
TEST(TrackHeadPose, ComesBackAsFaps48To50NotAsExpression) {
  const fs::path dir = synth_one("fapkit_head_pose_test", "joy", 2);
  const fs::path seq = dir / "p00_joy";
  const FittedFace face = read_fitted_face_file(seq / "fitted_truth.json");
  const std::unique_ptr<Renderer> renderer = photo_renderer(face);
  constexpr int kFrames = 16;
  constexpr double kAngle = 15000;  // 0.15 rad
  const std::vector<std::vector<int>> cases = {{48}, {49}, {50}, {48, 49, 50}};
  for (const auto& turned : cases)
    for (const double sign : {1.0, -1.0}) {
      std::string name = "head";
      for (int fap : turned) name += "_" + std::to_string(fap);
      name += sign > 0 ? "_plus" : "_minus";
      FapStream played;
      for (int f = 0; f < kFrames; ++f) {
        FapFrame frame;
        frame.number = f;
        for (int fap : turned)
          frame.set(fap, static_cast<float>(sign * kAngle * f / (kFrames - 1)));
        played.frames.push_back(frame);
      }
      const fs::path frames = play_to_frames(played, face, *renderer, dir / name);
      // KLT follows points, not a pose: the head's rotation is read from its eye corners
      // and nose (fapkit/analysis/head_pose.h). Measured: the moved angles at 0.69–0.84 of
      // the played pitch and yaw (the tracked points lag the turn) and 0.97–1.01 of the
      // roll, the others within 0.04; before, none came back at all.
      {
        FrameSource source(frames.string());
        TrackOptions klt;
        klt.method = TrackMethod::Klt;
        const FapStream s =
            encode_dynamic_model(track(source, builtin_face(), face, klt), builtin_face());
        for (int fap = 48; fap <= 50; ++fap) {
          const bool moved = std::find(turned.begin(), turned.end(), fap) != turned.end();
          EXPECT_NEAR(s.frames.back().get(fap), moved ? sign * kAngle : 0,
                      (moved ? 0.35 : 0.05) * kAngle)
              << "KLT " << name << " FAP " << fap;
        }
      }
      FrameSource source(frames.string());
      const FapStream s = encode_dynamic_model(track(source, builtin_face(), face), builtin_face());
      ASSERT_EQ(s.frames.size(), static_cast<std::size_t>(kFrames));
      for (int fap = 48; fap <= 50; ++fap) {
        const bool moved = std::find(turned.begin(), turned.end(), fap) != turned.end();
        const double want = moved ? sign * kAngle : 0;
        EXPECT_NEAR(s.frames.back().get(fap), want, 0.05 * kAngle) << name << " FAP " << fap;
      }
      double worst = 0;
      int worst_fap = 0;
      for (const FapFrame& f : s.frames)
        for (int fap : observable_faps(builtin_face()))
          if (std::abs(f.get(fap)) > worst) worst = std::abs(f.get(fap)), worst_fap = fap;
      // The issue's ±20. Measured: 19 for the left upper lid at +0.15 rad of pitch with the
      // other two angles (17 alone), ≤ 11 elsewhere, on eyes painted as an almond through
      // the lid points (vision/src/synth.cpp). On the ellipse painted round the pupil before,
      // 14; before the tracker took the face as the smooth surface the player draws
      // (TrackOptions::smooth_surface), 20: the full head's curved lids turned unlike the
      // control mesh's flat triangles. 23 before the lids were coupled
      // (TrackOptions::lid_coupling).
      std::printf("%s: worst expression FAP %d (%s) %.1f\n", name.c_str(), worst_fap,
                  std::string(fap_info(worst_fap).name).c_str(), worst);
      EXPECT_LE(worst, 20) << name << ": " << fap_info(worst_fap).name;
    }
  fs::remove_all(dir);
}

// One side of the face moving alone comes back on that side. A smile on the left (FAPs 12
// and 59 to 250): measured 247 and 250, the right side 0. One upper lid closing by 250: 84,
// the other lid 1 — the lids' pull on their difference (TrackOptions::lid_coupling), as
// strong as the less seen lid's curvature; pulled by the mean of the two, the still lid
// held the wink at 6, and without the pull it is 268. A pull of the lips' left FAPs to
// their right ones (0.3 × the mean curvature) was tried (franck from 8 clicks: the worst
// block 1.36 → 1.27 × the first) and lost the smile (12 at 0): once the corner lags, its
// samples no longer match, the robust weights drop them and the pull takes what is left.
TEST(TrackOneSided, ASmileOrAWinkOnOneSideStaysThere) {
  const fs::path dir = synth_one("fapkit_one_sided_test", "joy", 2);
  const FittedFace face = read_fitted_face_file(dir / "p00_joy" / "fitted_truth.json");
  const std::unique_ptr<Renderer> renderer = photo_renderer(face);
  constexpr int kFrames = 12;
  struct Case {
    std::vector<int> moved;  // to 250
    int other;               // the other side's FAP
    double least;            // of 250
  };
  for (const Case& c : {Case{{12, 59}, 13, 225}, Case{{19}, 20, 60}}) {
    FapStream played;
    for (int f = 0; f < kFrames; ++f) {
      FapFrame frame;
      frame.number = f;
      for (int fap : c.moved) frame.set(fap, 250.f * f / (kFrames - 1));
      played.frames.push_back(frame);
    }
    const fs::path frames =
        play_to_frames(played, face, *renderer, dir / ("fap_" + std::to_string(c.moved[0])));
    FrameSource source(frames.string());
    const FapFrame last =
        encode_dynamic_model(track(source, builtin_face(), face), builtin_face()).frames.back();
    for (int fap : c.moved)
      EXPECT_GE(last.get(fap), c.least) << fap_info(fap).name << " moved alone";
    EXPECT_LE(std::abs(last.get(c.other)), 10) << fap_info(c.other).name << " still";
  }
  fs::remove_all(dir);
}

// Motion no FAP field makes — the outer eye corners drawn 3 px apart, as another face's
// proportions would — rendered on the fitted face (its photo as texture), with a perfect
// landmark track given (track --landmarks): the FAP fields alone cannot put the corners
// there; the per-vertex offsets follow the landmarks.
TEST(TrackLocal, FollowsLandmarksWhereTheFapFieldsCannotGo) {
  const fs::path dir = synth_one("fapkit_local_test", "joy", 2);
  const FittedFace face = read_fitted_face_file(dir / "p00_joy" / "fitted_truth.json");
  const std::unique_ptr<Renderer> renderer = photo_renderer(face);
  const FaceModel& m = builtin_face();
  const int left = m.fdp.at("3.7")[0], right = m.fdp.at("3.12")[0];
  const double sigma = 0.15 * face.scale;
  auto pulled = [&](int v, int corner) {
    const Eigen::Vector2d d = (face.positions.row(v) - face.positions.row(corner)).head<2>();
    return std::exp(-d.squaredNorm() / (2 * sigma * sigma));
  };
  constexpr int kRamp = 10, kFrames = 16;  // 10 frames apart, then held
  LandmarkTrack given;
  std::vector<Points2> truth;
  const fs::path frames = dir / "corners";
  fs::create_directories(frames);
  for (int f = 0; f < kFrames; ++f) {
    const double t = 3.0 * std::min(1.0, f / (kRamp - 1.0));
    Vertices shape = face.positions;
    for (int v = 0; v < m.vertex_count(); ++v)
      shape(v, 0) += t * (pulled(v, left) - pulled(v, right));  // 3.7 is on the image's right
    truth.push_back(shape.leftCols(2));
    char file[32];
    std::snprintf(file, sizeof file, "frame_%05d.png", f);
    cv::imwrite((frames / file).string(), renderer->render(pixels_to_up(shape)));
    // What a perfect landmark tool reports: every mapped point where the FDP point is.
    Landmarks68 lm;
    lm.fill(shape.leftCols(2).colwise().mean().transpose());
    for (const LandmarkFdp& e : landmark_fdp_map())
      if (const auto p = m.fdp_position(e.fdp, shape); p && !e.estimate)
        for (int i : e.landmarks) lm[i] = p->head<2>();
    LandmarkFrame lf;
    lf.number = f + 1;  // OpenFace counts from 1: the first is the video's frame 0
    lf.points = lm;
    given.frames.push_back(lf);
  }
  auto error = [&](int local_iterations) {
    TrackOptions o;
    o.local_iterations = local_iterations;
    o.landmarks = std::make_shared<const LandmarkTrack>(given);
    FrameSource source(frames.string());
    const DynamicModel t = track(source, m, face, o);
    double worst = 0;
    for (int v : {left, right})
      worst = std::max(worst, (t.frames.back().row(v) - truth.back().row(v)).norm());
    return worst;
  };
  const double fields_alone = error(0), with_offsets = error(TrackOptions{}.local_iterations);
  EXPECT_GT(fields_alone, 1.5) << "the FAP fields cannot draw the eye corners apart";
  EXPECT_LT(with_offsets, 0.5 * fields_alone);
  fs::remove_all(dir);
}

// A patch over a fifth of the nodes for five frames: the robust weights keep the face,
// and it is back within a pixel of the truth after the occlusion.
TEST_F(TrackTest, RecoversFromAnOcclusion) {
  const fs::path seq = dir_ / "p00_surprise";
  const FittedFace init = read_fitted_face_file(seq / "fitted_truth.json");
  const DynamicModel truth = read_dynamic_model_file(seq / "truth.json");
  // The leftmost 20 % of the nodes (by x in the neutral), covered by a flat grey box.
  std::vector<double> xs;
  for (Eigen::Index v = 0; v < init.positions.rows(); ++v) xs.push_back(init.positions(v, 0));
  std::sort(xs.begin(), xs.end());
  const double x_cut = xs[xs.size() / 5];
  double y0 = 1e9, y1 = -1e9;
  for (Eigen::Index v = 0; v < init.positions.rows(); ++v)
    if (init.positions(v, 0) <= x_cut)
      y0 = std::min(y0, init.positions(v, 1)), y1 = std::max(y1, init.positions(v, 1));
  const fs::path occluded = dir_ / "occluded";
  fs::create_directories(occluded);
  for (const auto& e : fs::directory_iterator(seq / "frames")) {
    cv::Mat img = cv::imread(e.path().string());
    const int k = std::stoi(e.path().stem().string().substr(6));
    if (k >= 8 && k < 13)
      cv::rectangle(img, cv::Point(0, static_cast<int>(y0) - 10),
                    cv::Point(static_cast<int>(x_cut) + 4, static_cast<int>(y1) + 10),
                    cv::Scalar(90, 110, 140), cv::FILLED);
    cv::imwrite((occluded / e.path().filename()).string(), img);
  }
  FrameSource frames(occluded.string());
  const auto e = tracking_error(track(frames, builtin_face(), init), truth);
  ASSERT_EQ(e.size(), 24u);
  EXPECT_LT(*std::max_element(e.begin() + 8, e.begin() + 13), 3.0) << "held through the occlusion";
  for (std::size_t f = 13; f < e.size(); ++f) EXPECT_LE(e[f], 1.0) << "frame " << f;
}

// A head turned from the light darkens on one side (franck: the far cheek at 0.85 of the
// near one): the same sequence with a shade across the face that deepens to ±20 % at its
// sides by the last frame. The light's slopes take it; with gain and bias alone, the
// shading gradient reads as motion. Measured on the last frame: 0.10 px from the truth,
// against 0.58 px with gain and bias alone.
TEST_F(TrackTest, AShadeAcrossTheFaceIsLightNotMotion) {
  const fs::path seq = dir_ / "p00_surprise";
  const FittedFace init = read_fitted_face_file(seq / "fitted_truth.json");
  const DynamicModel truth = read_dynamic_model_file(seq / "truth.json");
  const double x0 = init.positions.col(0).minCoeff(), x1 = init.positions.col(0).maxCoeff();
  const fs::path shaded = dir_ / "shaded";
  fs::create_directories(shaded);
  for (const auto& e : fs::directory_iterator(seq / "frames")) {
    cv::Mat img = cv::imread(e.path().string());
    const int k = std::stoi(e.path().stem().string().substr(6));
    const double depth = 0.2 * k / 23.0;
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const double u = std::clamp((2 * x - x0 - x1) / (x1 - x0), -1.0, 1.0);
        cv::Vec3b& px = img.at<cv::Vec3b>(y, x);
        for (int c = 0; c < 3; ++c) px[c] = cv::saturate_cast<uchar>(px[c] * (1 - depth * u));
      }
    cv::imwrite((shaded / e.path().filename()).string(), img);
  }
  FrameSource frames(shaded.string());
  const auto e = tracking_error(track(frames, builtin_face(), init), truth);
  ASSERT_EQ(e.size(), 24u);
  EXPECT_LE(*std::max_element(e.begin(), e.end()), 0.25);
}

// A landmark source that keeps disagreeing with the image — every point a quarter of the
// inter-ocular distance off, as dlib reads a drawn face — on a sequence the appearance
// tracks to a pixel: the detector's measured noise takes its weight, and a frame it would
// drag is solved on the appearance alone. Measured: 0.10 px on the last frame, none lost;
// pulled as a trusted detector, the same points (35 px off) lost the face on 23 of the 24
// frames and left it 4.2 px off.
TEST_F(TrackTest, ALandmarkSourceThatKeepsDisagreeingCannotDragTheFace) {
  const fs::path seq = dir_ / "p00_surprise";
  const FittedFace init = read_fitted_face_file(seq / "fitted_truth.json");
  const DynamicModel truth = read_dynamic_model_file(seq / "truth.json");
  const FaceModel& m = builtin_face();
  auto landmarks_of = [&](const Points2& shape) {
    Vertices v = Vertices::Zero(shape.rows(), 3);
    v.leftCols(2) = shape;
    Landmarks68 lm;
    lm.fill(shape.colwise().mean().transpose());
    for (const LandmarkFdp& e : landmark_fdp_map())
      if (const auto p = m.fdp_position(e.fdp, v); p && !e.estimate)
        for (int i : e.landmarks) lm[i] = p->head<2>();
    return lm;
  };
  const double iod = interocular(landmarks_of(truth.frames[0]));
  const Eigen::Vector2d off(0.15 * iod, 0.20 * iod);  // 0.25 of the inter-ocular distance
  LandmarkTrack given;
  for (std::size_t f = 0; f < truth.frames.size(); ++f) {
    Landmarks68 lm = landmarks_of(truth.frames[f]);
    for (auto& p : lm) p += off;
    LandmarkFrame lf;
    lf.number = static_cast<int>(f);
    lf.points = lm;
    given.frames.push_back(lf);
  }
  TrackOptions o;
  o.landmarks = std::make_shared<const LandmarkTrack>(given);
  FrameSource frames((seq / "frames").string());
  TrackSummary summary;
  const DynamicModel t = track(frames, m, init, o, &summary);
  EXPECT_EQ(std::count_if(t.lost.begin(), t.lost.end(), [](const auto& l) { return l[0]; }), 0);
  const auto e = tracking_error(t, truth);
  std::printf("last frame: mean error %.2f px, the landmarks %.1f px off\n", e.back(), off.norm());
  EXPECT_LT(e.back(), 1.0) << "mean error on the last frame (px), the landmarks " << off.norm()
                           << " px off";
}

// The mean residual is over the frames the face was seen in: black frames after seven
// good ones leave it where it was (counted as 0 they halved it: 0.58 -> 0.27).
TEST_F(TrackTest, MeanResidualIgnoresLostFrames) {
  const fs::path seq = dir_ / "p00_surprise";
  const FittedFace init = read_fitted_face_file(seq / "fitted_truth.json");
  auto residual = [&](int black) {
    const fs::path frames = dir_ / ("residual_" + std::to_string(black));
    fs::create_directories(frames);
    cv::Mat img;
    for (int k = 0; k < 7 + black; ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05d.png", k);
      if (k < 7)
        img = cv::imread((seq / "frames" / name).string());
      else
        img.setTo(cv::Scalar::all(0));
      cv::imwrite((frames / name).string(), img);
    }
    FrameSource source(frames.string());
    TrackSummary summary;
    track(source, builtin_face(), init, {}, &summary);
    return summary.mean_residual;
  };
  const double good = residual(0), with_black = residual(7);
  EXPECT_GT(good, 0);
  EXPECT_NEAR(with_black, good, 0.05 * good);
}

TEST_F(TrackTest, DynamicModelRoundTripsThroughJson) {
  const DynamicModel truth = read_dynamic_model_file(dir_ / "p00_surprise" / "truth.json");
  const DynamicModel back = read_dynamic_model(write_dynamic_model(truth, &builtin_face()));
  ASSERT_EQ(back.frames.size(), truth.frames.size());
  EXPECT_TRUE(back.frames.back().isApprox(truth.frames.back(), 1e-3));
  EXPECT_EQ(back.expression, "surprise");
}

TEST_F(TrackTest, ReportsDuplicatedAndBlackFrames) {
  const fs::path src = dir_ / "p00_surprise" / "frames";
  const fs::path odd = dir_ / "odd";
  fs::create_directories(odd);
  fs::copy_file(src / "frame_00000.png", odd / "a0.png");
  fs::copy_file(src / "frame_00000.png", odd / "a1.png");
  cv::imwrite((odd / "a2.png").string(), cv::Mat(480, 640, CV_8UC3, cv::Scalar(0, 0, 0)));
  const FittedFace face = read_fitted_face_file(dir_ / "p00_surprise" / "fitted_truth.json");
  for (const TrackMethod method : {TrackMethod::Model, TrackMethod::Klt}) {
    FrameSource frames(odd.string());
    TrackSummary s;
    TrackOptions o;
    o.method = method;
    const DynamicModel m = track(frames, builtin_face(), face, o, &s);
    ASSERT_EQ(s.warnings.size(), 3u);
    EXPECT_NE(s.warnings[0].find("a1.png: same as the previous frame"), std::string::npos)
        << s.warnings[0];
    EXPECT_NE(s.warnings[1].find("a2.png: black frame"), std::string::npos) << s.warnings[1];
    EXPECT_NE(s.warnings[2].find(method == TrackMethod::Model
                                     ? "a2.png: the face is not seen; held where it was"
                                     : "a2.png: every node lost"),
              std::string::npos)
        << s.warnings[2];
    // Held where it was: the black frame's shape is the one before it.
    EXPECT_LT((m.frames[2] - m.frames[1]).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(Track, ErrorIsEquationOne) {
  DynamicModel a, b;
  Points2 p(2, 2), q(2, 2);
  p << 0, 0, 10, 10;
  q << 3, 4, 10, 10;
  a.frames = {p};
  b.frames = {q};
  EXPECT_DOUBLE_EQ(tracking_error(a, b)[0], 2.5);  // (5 + 0) / 2
}

TEST(Track, BadInputsAreNamed) {
  EXPECT_THROW(FrameSource("/nonexistent/video.mp4"), Error);
  const fs::path empty =
      fs::temp_directory_path() / ("fapkit_empty_frames_" + std::to_string(::getpid()));
  fs::create_directories(empty);
  EXPECT_THROW(FrameSource(empty.string()), Error);
  fs::remove_all(empty);
  FittedFace f;
  f.positions.resize(3, 3);
  EXPECT_THROW(check_matches(f, builtin_face(), "x.json"), Error);
  EXPECT_THROW(read_fitted_face(
                   R"({"format":"fapkit.fitted","version":1,"image_size":[0,0],"positions":[]})"),
               Error);
  EXPECT_THROW(read_dynamic_model(R"({"format":"fapkit.track","frames":[{"positions":[[1]]}]})"),
               Error);
}

// The track reader streams the file (no JSON document): each malformed part is named, and
// what it does not know (other tools' members, the "fdp" it writes for them) is skipped.
TEST(TrackFile, StreamingReaderNamesWhatIsWrongAndSkipsWhatItDoesNotKnow) {
  auto message = [](const std::string& text) {
    return test::message_of([&] { read_dynamic_model(text, "t.json"); });
  };
  const std::string head = R"({"format":"fapkit.track","version":1,"frames":[)";
  EXPECT_EQ(message("[1, 2]"),
            "t.json: expected a JSON object with \"format\": \"fapkit.track\" (a file from fapkit "
            "track)");
  EXPECT_EQ(message(R"({"format":"fapkit.fitted","frames":[]})"),
            "t.json: expected a JSON object with \"format\": \"fapkit.track\" (a file from fapkit "
            "track)");
  EXPECT_EQ(message(R"({"format":"fapkit.track"})"),
            "t.json: expected \"frames\": [{\"positions\": …}, …]");
  EXPECT_EQ(message("{\"format\":\"fapkit.track\",\n\"frames\":[\n"),
            "t.json:3: not valid JSON: syntax error while parsing value - unexpected end of input; "
            "expected '[', '{', or a literal");
  EXPECT_EQ(message(head + R"({"positions":[[1,2],[3]]}]})"),
            "t.json: frame 0: position 1 needs [x, y]");
  EXPECT_EQ(message(R"({"format":"fapkit.track","frames":[1]})"),
            "t.json: frame 0: expected an object {\"positions\": …}");
  EXPECT_EQ(message(R"({"format":"fapkit.track","frames":[{"positions":5}]})"),
            "t.json: frame 0: \"positions\" must be an array");
  EXPECT_EQ(message(head + R"({"positions":[[1,2,3]]}]})"),
            "t.json: frame 0: position 0 needs [x, y]");
  EXPECT_EQ(message(head + R"({"positions":[[1,null]]}]})"),
            "t.json: frame 0: position 0 is not a pixel position (|v| < 1e7)");
  EXPECT_EQ(message(head + R"({"positions":[[1,2]]},{"positions":[]}]})"),
            "t.json: frame 1 has 0 nodes, frame 0 has 1");
  EXPECT_EQ(message(head + R"({"positions":[[1,2]],"lost":[0,1]}]})"),
            "t.json: frame 0: lost flags do not match the nodes");
  EXPECT_EQ(message(head + R"({"positions":[[1,2]],"head":[0,9,0]}]})"),
            "t.json: frame 0: \"head\" angles are radians within ±π");
  EXPECT_EQ(message(head + R"({"positions":[[1,2]],"head":[0,0.1,0]},{"positions":[[1,2]]}]})"),
            "t.json: frame 1: \"head\" is missing (frame 0 has it)");
  EXPECT_EQ(message(R"({"format":"fapkit.track","fps":0,"frames":[]})"),
            "t.json: fps must be within 0..10000");
  EXPECT_EQ(message(R"({"format":"fapkit.track","model":3,"frames":[]})"),
            "t.json: unexpected JSON content at \"model\": expected a string");
  // Sizes and frame numbers are whole or refused: [640.5, 480] was 640, 1e30 an overflow.
  EXPECT_EQ(message(R"({"format":"fapkit.track","image_size":[640.5,480],"frames":[]})"),
            "t.json: \"image_size\": expected whole numbers within ±2^31, found 640.5");
  EXPECT_EQ(message(R"({"format":"fapkit.track","anchored":[0,1e30],"frames":[]})"),
            "t.json: \"anchored\": expected whole numbers within ±2^31, found 1e+30");
  const DynamicModel m = read_dynamic_model(
      R"({"format":"fapkit.track","version":1,"model":"builtin","tool":{"a":[1,{"b":2}]},)"
      R"("image_size":[64,48],"fps":30,"frames":[{"positions":[[1.5,2],[3,4]],"lost":[0,1],)"
      R"("fdp":{"2.1":[1,2]},"extra":[[1]],"head":[0.1,-0.2,0.3],"gaze":[0,0.05]}],)"
      R"("anchored":[0],"interpolated":[]})");
  ASSERT_EQ(m.frames.size(), 1u);
  EXPECT_EQ(m.frames[0], (Points2(2, 2) << 1.5, 2, 3, 4).finished());
  EXPECT_EQ(m.lost[0], (std::vector<unsigned char>{0, 1}));
  EXPECT_EQ(m.image_width, 64);
  EXPECT_EQ(m.image_height, 48);
  EXPECT_EQ(m.fps, 30);
  EXPECT_EQ(m.head.at(0), Eigen::Vector3d(0.1, -0.2, 0.3));
  EXPECT_EQ(m.gaze.at(0), Eigen::Vector2d(0, 0.05));
  EXPECT_EQ(m.anchored, std::vector<int>{0});
  EXPECT_TRUE(m.interpolated.empty());
}

}  // namespace
}  // namespace fapkit

namespace fapkit {
namespace {

TEST(FrameSource, ReportsDroppedAndOutOfOrderFrames) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("fapkit_frames_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const cv::Mat img(48, 64, CV_8UC3, cv::Scalar(90, 90, 90));
  for (const char* n : {"f9.png", "f10.png", "f11.png", "f14.png"})
    cv::imwrite((dir / n).string(), img);
  FrameSource frames(dir.string());
  ASSERT_EQ(frames.warnings().size(), 2u);
  EXPECT_NE(frames.warnings()[0].find("order of their numbers"), std::string::npos)
      << frames.warnings()[0];
  EXPECT_NE(frames.warnings()[1].find("f14.png: 2 frame(s) missing"), std::string::npos)
      << frames.warnings()[1];
  cv::Mat f;
  ASSERT_TRUE(frames.next(f));
  EXPECT_EQ(frames.current_name(), "f9.png");  // by number: 9, 10, 11, 14
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fapkit

namespace fapkit {
namespace {

// dlib's detector on a rendered synthetic face: a face, 27 FDP correspondences, the eye
// corners near the truth (dlib sees the synthetic face about 0.16 of the inter-ocular
// distance off; real faces, 0.035); anchoring pulls a face placed 40 px off back onto it.
class LandmarkTest : public TrackTest {};

TEST_F(LandmarkTest, DlibFindsTheSyntheticFaceAndAnchoringRecoversABadStart) {
  if (!fs::exists(kDefaultLandmarkModel))
    GTEST_SKIP() << "needs " << kDefaultLandmarkModel
                 << " (Debian package libdlib-data); absent, so skipped";
  const fs::path seq = dir_ / "p00_surprise";
  const DynamicModel truth = read_dynamic_model_file(seq / "truth.json");
  const LandmarkDetector detector;
  const cv::Mat first = cv::imread((seq / "frames" / "frame_00000.png").string());
  const auto lm = detector.detect(first);
  ASSERT_TRUE(lm.has_value()) << "dlib finds no face in the synthetic frame";
  const auto clicks = landmarks_to_correspondences(*lm, builtin_face());
  EXPECT_EQ(clicks.size(), 39u);  // every entry of landmark_fdp_map: the model has them all
  const double iod = interocular(*lm);
  EXPECT_GT(iod, 100);
  for (const Correspondence& c : clicks)
    if (c.fdp == "3.7" || c.fdp == "3.12") {
      const Eigen::Vector2d want = truth.frames[0].row(builtin_face().fdp.at(c.fdp)[0]).transpose();
      EXPECT_LT((c.pixel - want).norm(), 0.25 * iod)
          << c.fdp;  // measured 0.16: the synthetic face is odd to dlib
    }

  // A start 40 px to the right of the face: without anchoring it stays off; with it,
  // the tracker is re-initialised on the detection and ends near the truth.
  FittedFace off = read_fitted_face_file(seq / "fitted_truth.json");
  off.positions.col(0).array() += 40;
  TrackOptions o;
  FrameSource a((seq / "frames").string());
  const std::vector<double> e_plain = tracking_error(track(a, builtin_face(), off, o), truth);
  o.landmark_model = kDefaultLandmarkModel;
  o.anchor_every = 5;
  FrameSource b((seq / "frames").string());
  TrackSummary summary;
  const DynamicModel anchored = track(b, builtin_face(), off, o, &summary);
  const std::vector<double> e_anchored = tracking_error(anchored, truth);
  // At the first anchoring (frame 5) the face comes back from 40 px to dlib's placement
  // of it (19.6 px: dlib sees this synthetic face, brows and lids raised, far off); by
  // the apex the plain track has slid halfway back by itself (20.1 px) and the anchored
  // one holds at 21.0.
  EXPECT_GT(e_plain[5], 35);
  EXPECT_LT(e_anchored[5], 0.5 * e_plain[5]);
  EXPECT_LT(e_anchored.back(), 1.1 * e_plain.back());
  EXPECT_GE(summary.reinitialised, 1);
  EXPECT_FALSE(anchored.anchored.empty());
  // With landmarks in the objective the head is read from the tracked eye corners and
  // nose, as `import` reads a tool's landmarks (not the tracker's own pose).
  const std::vector<Eigen::Vector3d> from_nodes =
      head_from_nodes(anchored.frames, off.positions, builtin_face());
  ASSERT_EQ(anchored.head.size(), from_nodes.size());
  for (std::size_t f = 0; f < from_nodes.size(); ++f)
    EXPECT_LT((anchored.head[f] - from_nodes[f]).norm(), 1e-9) << "frame " << f;
  EXPECT_EQ(read_dynamic_model(write_dynamic_model(anchored, nullptr)).anchored, anchored.anchored);
}

// A broad smile on a fitted face with its photo, the full head drawing the folds it makes
// (the nasolabial line darkens beside each corner as it rises): the mouth's corners stay
// where the lips meet, within 2.5 px of their 18 px of motion. Measured 1.5 and 1.8 px;
// without the corners' search (the line between the lips followed to its end,
// track_model_lips.cpp) 0.45 and 1.4: on this synthetic photo the search costs up to a
// pixel. It is kept for real faces, where the template lets a smiling corner ride up the
// cheek's fold: franck from 8 clicks, frames 3600–4200, the corner 8.4 0.083 of the
// inter-ocular distance off face-api's without it, 0.049 with it (docs/figures.md).
TEST(TrackMouthCorners, ASmileKeepsTheCornersOnTheLips) {
  const fs::path dir = synth_one("fapkit_corner_test", "joy", 2);
  const FittedFace face = read_fitted_face_file(dir / "p00_joy" / "fitted_truth.json");
  const std::unique_ptr<Renderer> renderer = photo_renderer(face);
  constexpr int kFrames = 12;
  FapStream played;
  for (int f = 0; f < kFrames; ++f) {
    FapFrame frame;
    frame.number = f;
    const float k = static_cast<float>(f) / (kFrames - 1);
    for (int fap : {12, 13, 59, 60}) frame.set(fap, 300 * k);
    for (int fap : {6, 7, 53, 54}) frame.set(fap, 150 * k);
    for (int fap : {41, 42}) frame.set(fap, 200 * k);
    played.frames.push_back(frame);
  }
  const Animation truth = apply_stream(played, builtin_face(), face);
  FrameSource source(play_to_frames(played, face, *renderer, dir / "smile").string());
  const DynamicModel m = track(source, builtin_face(), face);
  for (const char* corner : {"8.3", "8.4"}) {
    const int v = builtin_face().fdp.at(corner)[0];
    const double moved =
        (truth.frames.back().row(v) - truth.frames.front().row(v)).head<2>().norm();
    const double off = (m.frames.back().row(v) - truth.frames.back().row(v).head<2>()).norm();
    EXPECT_GT(moved, 15) << corner;
    EXPECT_LT(off, 2.5) << corner << " of " << moved << " px";
  }
  fs::remove_all(dir);
}

// Real video (scripts/fetch-real-media.sh DIR; FAPKIT_MEDIA=DIR): on franck.mp4's smooth
// lower face some combinations of FAPs are unseen; none may run away (before the prior
// pulled towards rest, the chin and inner lips were 10⁵ px off within 100 frames).
TEST(TrackRealVideo, NoNodeLeavesFrancksFace) {
  const char* media = std::getenv("FAPKIT_MEDIA");
  const fs::path video = media ? fs::path(media) / "franck.mp4" : fs::path();
  if (!media || !fs::exists(video) || !fs::exists(kDefaultLandmarkModel))
    GTEST_SKIP() << "needs FAPKIT_MEDIA=DIR with franck.mp4 (scripts/fetch-real-media.sh DIR) "
                    "and libdlib-data";
  const fs::path dir = fs::temp_directory_path() / ("fapkit_franck_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  FrameSource all(video.string());
  cv::Mat frame;
  for (int k = 0; k < 120 && all.next(frame); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", k);
    cv::imwrite((dir / name).string(), frame);
  }
  const cv::Mat first = cv::imread((dir / "frame_00000.png").string());
  const auto lm = LandmarkDetector().detect(first);
  ASSERT_TRUE(lm.has_value());
  const FittedFace face = fit_face(
      builtin_face(), landmarks_to_correspondences(*lm, builtin_face()), first.cols, first.rows);
  FrameSource frames(dir.string());
  const DynamicModel m = track(frames, builtin_face(), face);
  ASSERT_EQ(m.frames.size(), 120u);
  const double iod = interocular(*lm);
  double worst = 0;
  for (const Points2& f : m.frames)
    worst = std::max(worst, (f - m.frames[0]).rowwise().norm().maxCoeff());
  EXPECT_LT(worst, iod) << "a node moved further than the inter-ocular distance";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fapkit
