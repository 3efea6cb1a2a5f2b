// End to end: the demo (`fapkit demo --quick`) and what it writes.
#include "fapkit/pipeline/demo.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <sstream>

#include "fapkit/fap/fap_io.h"
#include "fapkit/fap/validate.h"
#include "fapkit/player/face_judge.h"
#include "run_cli.h"
#include "shared_data.h"
#include "strict_fap_reader.h"

namespace fapkit {
namespace {

namespace fs = std::filesystem;

TEST(Demo, QuickRunWritesEverythingTheReportLinks) {
  const fs::path out = fs::temp_directory_path() / ("fapkit_demo_" + std::to_string(::getpid()));
  fs::remove_all(out);
  // With Candide-3 at hand, the guard population too (its table and links are checked below).
  const fs::path candide = test::shared_dir() / "models" / "candide3.wfm";
  const bool guard = fs::exists(candide);
  if (!guard)
    std::printf("note: no guard population: needs %s (../shared/models)\n", candide.c_str());
  // With real media (scripts/fetch-real-media.sh DIR; FAPKIT_MEDIA=DIR), the real-video stage.
  const char* media = std::getenv("FAPKIT_MEDIA");
  const fs::path clip = media ? fs::path(media) / "cap13_edit2.mp4" : fs::path();
  const bool real = media && fs::exists(clip);
  if (!real)
    std::printf("note: no real-video stage: needs FAPKIT_MEDIA=DIR with cap13_edit2.mp4\n");
  pipeline::DemoOptions o;
  o.out = out;
  o.quick = true;
  if (guard) o.guard_model = candide;
  if (real) o.real_video = clip;
  std::vector<std::string> stages;
  const pipeline::DemoSummary summary =
      pipeline::run_demo(o, [&](const std::string& stage, int, int) {
        if (stages.empty() || stages.back() != stage) stages.push_back(stage);
      });
  EXPECT_EQ(summary.sequences, 24);
  EXPECT_EQ(summary.round_trip.size(), 6u);
  std::vector<std::string> expected = {"synth", "fit + track", "analyze"};
  if (guard) expected.insert(expected.end(), {"guard: synth", "guard: fit + track"});
  if (real) expected.insert(expected.end(), {"real video: track", "real video: resynth"});
  expected.push_back("apply + play + export");
  std::erase(stages, "real video: fit");  // (the fit reports no progress of its own)
  EXPECT_EQ(stages, expected);
  EXPECT_EQ(summary.real_video.has_value(), real);
  if (real) {
    // The stream from the video, played on the person's face, beats a still face, and
    // dlib finds the face in every played frame it looked at.
    const pipeline::DemoRealVideo& r = *summary.real_video;
    EXPECT_EQ(r.frames, 765);
    EXPECT_EQ(r.played_found, r.compared);
    EXPECT_LT(r.ratio, 0.85) << r.median << " vs still " << r.still_median;
    for (const char* f : {"resynth.png", "resynth_sheet.png", "resynth.csv", "video.fap"})
      EXPECT_TRUE(fs::exists(out / "real_video" / f)) << f;
  }
  if (guard) {
    // The truth, encoded with Candide-3 itself, gives the prototypes back.
    EXPECT_EQ(summary.guard_round_trip.size(), 6u);
    for (const pipeline::GuardRoundTrip& r : summary.guard_round_trip) {
      SCOPED_TRACE(r.expression);
      EXPECT_LE(r.error_truth, 0.15);
      EXPECT_EQ(r.flipped_truth, 0);
      // Fitted as the README's path fits a person, the built-in face's lids sit on
      // Candide's: fear's and surprise's widened lids come back widened (fitted from the
      // paper's 8 clicks, surprise 71.3 % with both upper lids closing, fear's too). Tracked
      // on the smooth surface with the mouth's corners found where the lips' line ends, joy's
      // corners rise with Candide's: no FAP flips in any expression, joy 20.6 % and surprise
      // 24.2 % on this quick run (the full demo's joy: 75.7 % with 8 FAPs flipped before,
      // 16.8 % and none after).
      EXPECT_EQ(r.flipped_tracked, 0);
      if (r.expression == "surprise") EXPECT_LE(r.error_tracked, 0.35);
      if (r.expression == "joy") EXPECT_LE(r.error_tracked, 0.3);
    }
    EXPECT_TRUE(fs::exists(out / "analysis_guard" / "roundtrip.md"));
  }

  // Six .fap streams that parse and carry motion.
  int faps = 0;
  for (const char* e : {"anger", "disgust", "fear", "joy", "sadness", "surprise"}) {
    SCOPED_TRACE(e);
    test::expect_players_read(out / "analysis" / (std::string(e) + ".fap"));
    const FapStream s = read_fap_file(out / "analysis" / (std::string(e) + ".fap"));
    EXPECT_EQ(s.name, e);
    ASSERT_GT(s.frames.size(), 25u);
    EXPECT_EQ(s.fps, 25);
    float motion = 0;
    for (int fap = 3; fap <= kNumFaps; ++fap)
      motion = std::max(motion, std::abs(s.frames.back().get(fap)));
    EXPECT_GT(motion, 50) << "the representative expression moves";
    ++faps;
    EXPECT_TRUE(fs::file_size(out / "target" / (std::string(e) + ".glb")) > 1000);
    EXPECT_TRUE(fs::file_size(out / "target" / (std::string(e) + ".mp4")) > 1000);
    EXPECT_TRUE(fs::file_size(out / "head" / (std::string(e) + ".mp4")) > 1000);
    EXPECT_TRUE(fs::exists(out / "head" / (std::string(e) + "_sheet.png")));
    // Frames differ over time.
    const cv::Mat first =
        cv::imread((out / "target" / (std::string(e) + "_frames") / "frame_00000.png").string());
    std::vector<fs::path> frames;
    for (const auto& f : fs::directory_iterator(out / "target" / (std::string(e) + "_frames")))
      frames.push_back(f.path());
    std::sort(frames.begin(), frames.end());
    const cv::Mat last = cv::imread(frames.back().string());
    ASSERT_FALSE(first.empty());
    EXPECT_LT(cv::PSNR(first, last), 45) << "the face changes between the first and last frames";
  }
  EXPECT_EQ(faps, 6);
  // encode of a representative writes a .fap that strict players read too.
  const auto enc = test::run_fapkit("encode --track " +
                                    (out / "analysis" / "joy" / "representative.json").string() +
                                    " --duration 1 -o " + (out / "joy_encoded.fap").string());
  ASSERT_EQ(enc.exit_code, 0) << enc.output;
  test::expect_players_read(out / "joy_encoded.fap");

  // index.html links only to files that exist.
  std::ifstream in(out / "index.html");
  std::stringstream html;
  html << in.rdbuf();
  const std::string text = html.str();
  const std::regex link(R"re((?:href|src)="([^"]+)")re");
  int links = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), link); it != std::sregex_iterator();
       ++it) {
    ++links;
    EXPECT_TRUE(fs::exists(out / (*it)[1].str())) << (*it)[1].str();
  }
  EXPECT_GT(links, 30);
  EXPECT_NE(text.find("Table 1"), std::string::npos);
  EXPECT_EQ(text.find("Guard: a population of another model") != std::string::npos, guard);
  EXPECT_EQ(text.find("A real video, end to end") != std::string::npos, real);

  // The classifier's verdict (face-api, fapkit/player/face_judge.h) where it is installed:
  // a face in every judged apex frame of both faces, and at least 5 of the quick run's 6
  // representatives read as their expression on the built-in head (measured: 6 of 6, anger
  // the least sure at 0.71; the full demo's 20 persons read 6 of 6, each at 0.90 or more),
  // and 4 on the target, fitted as `fit --auto` fits a photo (measured: 5 of 6, sadness
  // read as fearful; the full demo 6 of 6, each at 0.64 or more).
  const std::string missing = face_judge_missing();
  EXPECT_EQ(summary.judge_missing, missing);
  if (missing.empty()) {
    ASSERT_EQ(summary.verdicts.size(), 6u);
    int recognized = 0, on_target = 0;
    for (const pipeline::DemoVerdict& v : summary.verdicts) {
      EXPECT_GT(v.head.judged, 0) << v.expression;
      EXPECT_EQ(v.head.found, v.head.judged) << v.expression;
      EXPECT_EQ(v.target.found, v.target.judged) << v.expression;
      recognized += v.head.recognized;
      on_target += v.target.recognized;
    }
    EXPECT_GE(recognized, 5);
    EXPECT_GE(on_target, 4);
    EXPECT_NE(text.find("What an independent classifier reads"), std::string::npos);
  } else {
    std::printf("note: no expression classifier: %s\n", missing.c_str());
    EXPECT_TRUE(summary.verdicts.empty());
    EXPECT_NE(text.find("The expression classifier did not run"), std::string::npos);
  }
  fs::remove_all(out);
}

}  // namespace
}  // namespace fapkit

namespace fapkit {
namespace {

// A run that fails part-way (here: the population's manifest cannot be written, after its
// frames were) reports the file and leaves nothing of its own behind; what was there stays.
TEST(Demo, AFailedRunLeavesNothingBehind) {
  const fs::path out =
      fs::temp_directory_path() / ("fapkit_demo_fail_" + std::to_string(::getpid()));
  fs::remove_all(out);
  fs::create_directories(out / "dataset" / "manifest.json");  // a folder where a file goes
  std::ofstream(out / "mine.txt") << "the user's";
  pipeline::DemoOptions o;
  o.out = out;
  o.quick = true;
  try {
    pipeline::run_demo(o);
    ADD_FAILURE() << "the demo wrote its manifest over a folder";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("manifest.json"), std::string::npos) << e.what();
  }
  std::vector<std::string> left;
  for (const auto& p : fs::recursive_directory_iterator(out))
    left.push_back(fs::relative(p.path(), out).string());
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"dataset", "dataset/manifest.json", "mine.txt"}));
  fs::remove_all(out);
}

}  // namespace
}  // namespace fapkit
