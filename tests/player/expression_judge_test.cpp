// The six expression profiles, played on the built-in head, judged by an expression
// classifier fapkit does not use: face-api's (npm @vladmandic/face-api, trained on
// photographs of real faces), run headless by scripts/judge/face-judge.cjs. Skips when
// node or the npm packages are absent (scripts/install-deps.sh installs them).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>

#include "fapkit/base/error.h"
#include "fapkit/face/animate.h"
#include "fapkit/face/expression_profiles.h"
#include "fapkit/face/model_io.h"
#include "fapkit/fap/fap_io.h"
#include "fapkit/player/face_judge.h"
#include "fapkit/player/renderer.h"
#include "shared_data.h"

namespace fapkit {
namespace {

namespace fs = std::filesystem;

// Frames on the full head at 512², as `fapkit play` draws them, judged; the verdict per
// expression over the frames given for it.
std::map<std::string, ExpressionVerdict> judge_frames(
    const FaceModel& model, const std::vector<std::pair<std::string, FapFrame>>& frames) {
  const fs::path dir = fs::temp_directory_path() / ("fapkit_judge_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const FaceAnimator animator(model);
  Renderer renderer(model, RenderOptions{});
  std::vector<fs::path> images;
  for (const auto& [expression, f] : frames) {
    images.push_back(dir / (expression + "_" + std::to_string(images.size()) + ".png"));
    EXPECT_TRUE(cv::imwrite(images.back().string(), renderer.render(animator.shape(f))));
  }
  const std::vector<FaceJudgement> judged = judge_faces(images);
  fs::remove_all(dir);
  EXPECT_EQ(judged.size(), images.size());
  std::map<std::string, std::vector<FaceJudgement>> apex;
  for (std::size_t k = 0; k < std::min(images.size(), judged.size()); ++k)
    apex[frames[k].first].push_back(judged[k]);
  std::map<std::string, ExpressionVerdict> out;
  for (const auto& [expression, j] : apex) out[expression] = expression_verdict(expression, j);
  return out;
}

// Each profile at 80, 90 and 100 % of its apex (the apex frames of a played stream).
std::map<std::string, ExpressionVerdict> judge_profiles(const FaceModel& model) {
  std::vector<std::pair<std::string, FapFrame>> frames;
  for (const ExpressionProfile& e : expression_profiles())
    for (double w : {0.8, 0.9, 1.0}) {
      FapFrame f;
      for (const auto& [fap, v] : e.faps) f.set(fap, static_cast<float>(w * v));
      frames.emplace_back(e.name, f);
    }
  return judge_frames(model, frames);
}

std::string readings(const ExpressionVerdict& v) {
  std::string all;
  for (const auto& [cls, p] : v.mean) all += " " + cls + "=" + std::to_string(p).substr(0, 4);
  return all;
}

// On the built-in head: the classifier's mean probability of each expression's class over
// the three apex frames must be its largest and at least 0.6.
TEST(ExpressionJudge, AnIndependentClassifierReadsEachProfileOnTheHead) {
  if (const std::string missing = face_judge_missing(); !missing.empty()) GTEST_SKIP() << missing;
  for (const auto& [name, v] : judge_profiles(builtin_face())) {
    EXPECT_EQ(v.found, 3) << name << ": no face found in some frames";
    EXPECT_EQ(v.read, v.expected) << name << " reads as" << readings(v);
    EXPECT_GE(v.p_expected, 0.6) << name << " reads as" << readings(v);
  }
}

// On Candide-3 (its eye openings the outlines round its irises, no skin spike over their
// bottoms): a face in every frame, and anger, fear, joy and surprise read as themselves
// (measured: angry 0.96, fearful 0.63 with neutral next at 0.19, happy 0.97, surprised
// 1.00). Disgust (angry 0.50, surprised 0.30, disgusted 0.00) and sadness (neutral 0.42,
// sad 0.25, angry 0.24) do not yet: printed, not asserted. Sadness read sad (0.51) under
// the thin brows the atlas had before; Candide's brow moves as one piece, its inner end
// barely rising, and the brow now drawn at a brow's width reads level.
TEST(ExpressionJudge, FourProfilesOfSixReadOnCandide3) {
  if (const std::string missing = face_judge_missing(); !missing.empty()) GTEST_SKIP() << missing;
  const fs::path candide = test::shared_dir() / "models" / "candide3.wfm";
  if (!fs::exists(candide)) GTEST_SKIP() << "needs " << candide << " (../shared/models)";
  for (const auto& [name, v] : judge_profiles(load_face_model(candide.string()))) {
    EXPECT_EQ(v.found, 3) << name << ": no face found in some frames";
    std::printf("note: %s on Candide-3 reads as %s:%s\n", name.c_str(), v.read.c_str(),
                readings(v).c_str());
    if (name != "disgust" && name != "sadness")
      EXPECT_EQ(v.read, v.expected) << name << " reads as" << readings(v);
  }
}

// Other projects' streams (../shared/samples/fap), their apex frames (apex_frames) on the
// built-in head, each read as its expression at 0.6 or more (#27's goal). Measured: Xface's
// joy happy 0.95 (0.38 before the nasolabial folds, 0.80 before the mouth's cavity reached
// its corners), Xface's anger angry 0.65, VREng's anger angry 0.66 and S100_fear fearful
// 0.96. Xface's anger, a shouted line with the mouth wide and the brows down 70 ENS, read
// fearful (0.74, angry 0.16) until the brows were drawn at a brow's width (head_atlas.cpp),
// then angry 0.57 until the open mouth's corners showed the cavity, not skin.
TEST(ExpressionJudge, OtherProjectsStreamsReadOnTheHead) {
  if (const std::string missing = face_judge_missing(); !missing.empty()) GTEST_SKIP() << missing;
  const fs::path samples = test::shared_dir() / "samples" / "fap";
  if (!fs::exists(samples)) GTEST_SKIP() << "needs " << samples << " (../shared/samples)";
  const std::pair<const char*, const char*> streams[] = {{"xface/joy.fap", "joy"},
                                                         {"xface/anger.fap", "anger"},
                                                         {"vreng/anger.fap", "anger"},
                                                         {"vreng/S100_fear.fap", "fear"}};
  for (const auto& [path, expression] : streams) {
    const FapStream s = read_fap_file(samples / path);
    std::vector<std::pair<std::string, FapFrame>> frames;
    for (int f : apex_frames(s)) frames.emplace_back(expression, s.frames[f]);
    const ExpressionVerdict v = judge_frames(builtin_face(), frames).at(expression);
    std::printf("note: %s reads as %s:%s\n", path, v.read.c_str(), readings(v).c_str());
    EXPECT_EQ(v.found, static_cast<int>(frames.size())) << path << ": no face in some frames";
    EXPECT_EQ(v.read, v.expected) << path << " reads as" << readings(v);
    EXPECT_GE(v.p_expected, 0.6) << path << " reads as" << readings(v);
  }
}

// The verdict's arithmetic on known judgements, and the apex of a known stream.
TEST(ExpressionJudge, VerdictAndApexOnKnownAnswers) {
  const std::vector<FaceJudgement> j = {{true, {{"happy", 0.7}, {"neutral", 0.3}}},
                                        {true, {{"happy", 0.5}, {"neutral", 0.5}}},
                                        {false, {}}};
  const ExpressionVerdict v = expression_verdict("joy", j);
  EXPECT_EQ(v.expected, "happy");
  EXPECT_EQ(v.read, "happy");
  EXPECT_NEAR(v.p_expected, 0.6, 1e-12);
  EXPECT_EQ(v.found, 2);
  EXPECT_EQ(v.judged, 3);
  EXPECT_TRUE(v.recognized());
  EXPECT_FALSE(expression_verdict("anger", j).recognized());
  EXPECT_EQ(face_api_class("sadness"), "sad");
  EXPECT_EQ(face_api_class("boredom"), "");

  FapStream s;
  for (float jaw : {0.f, 100.f, 450.f, 500.f, 390.f}) {
    FapFrame f;
    f.set(3, jaw);
    f.set(49, 2000);  // head rotation does not count
    f.set(24, 3000);  // nor the eyeballs' turns
    s.frames.push_back(f);
  }
  EXPECT_EQ(apex_frames(s), (std::vector<int>{2, 3}));
  EXPECT_EQ(apex_frames(s, 0.7), (std::vector<int>{2, 3, 4}));
}

// The judge's pipes: a child that writes 256 KiB to stderr before its answers (more than a
// pipe holds) is read to its end, not waited on for ever; a failing one is reported with
// its message. A stand-in script, through FAPKIT_FACE_JUDGE; needs node.
TEST(ExpressionJudge, AChattyOrFailingJudgeIsReadToTheEnd) {
  if (std::system("node --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "node is not installed";
  const fs::path dir = fs::temp_directory_path() / ("fapkit_judge_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path chatty = dir / "chatty.cjs", failing = dir / "failing.cjs";
  std::ofstream(chatty) << "process.stderr.write('w'.repeat(262144));\n"
                           "for (const f of process.argv.slice(2))\n"
                           "  console.log(JSON.stringify({found: true, expressions: {happy: 0.9, "
                           "neutral: 0.1}}));\n";
  std::ofstream(failing) << "process.stderr.write('no model here\\n'); process.exit(3);\n";
  setenv("FAPKIT_FACE_JUDGE", chatty.c_str(), 1);
  const std::vector<FaceJudgement> j = judge_faces({dir / "a.png", dir / "b.png"});
  ASSERT_EQ(j.size(), 2u);
  EXPECT_TRUE(j[1].found);
  EXPECT_DOUBLE_EQ(j[1].expressions.at("happy"), 0.9);
  setenv("FAPKIT_FACE_JUDGE", failing.c_str(), 1);
  try {
    judge_faces({dir / "a.png"});
    ADD_FAILURE() << "a judge that exits 3 was taken at its word";
  } catch (const Failure& e) {
    EXPECT_NE(std::string(e.what()).find("exited 3: no model here"), std::string::npos) << e.what();
  }
  unsetenv("FAPKIT_FACE_JUDGE");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fapkit
