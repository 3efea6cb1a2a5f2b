// An independent judge of rendered faces: face-api's detector and expression classifier
// (npm @vladmandic/face-api, trained on photographs of real faces; fapkit's fitter and
// tracker use dlib, never this), run headless by node on scripts/judge/face-judge.cjs.
// scripts/install-deps.sh installs it into build/node. The demo's report and the tests ask
// it what a played expression reads as; where it is not installed they say so and go on.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "fapkit/fap/stream.h"

namespace fapkit {

struct FaceJudgement {
  bool found = false;                         // a face detected
  std::map<std::string, double> expressions;  // face-api's 7 classes → probability
};

// Why the judge cannot run here ("" when it can): node or face-api missing. The script is
// FAPKIT_FACE_JUDGE when set, else the source tree's scripts/judge/face-judge.cjs.
std::string face_judge_missing();

// One judgement per image (PNG or JPEG), in order. Throws Failure when the judge fails.
std::vector<FaceJudgement> judge_faces(const std::vector<std::filesystem::path>& images);

// face-api's class for a basic expression (anger → angry, joy → happy, …); "" otherwise.
std::string face_api_class(const std::string& expression);

// What the judgements of one expression's frames say: the class with the highest mean
// probability over the frames where a face was found, and the expected class's mean.
struct ExpressionVerdict {
  std::string expected;  // face-api's class for the expression
  std::string read;      // the class read ("" when no face was found)
  double p_expected = 0, p_read = 0;
  int found = 0, judged = 0;  // frames with a face; frames judged
  std::map<std::string, double> mean;
  bool recognized() const { return !read.empty() && read == expected; }
};
ExpressionVerdict expression_verdict(const std::string& expression,
                                     const std::vector<FaceJudgement>& judgements);

// The apex of a stream: the frames whose largest |value| of an expression FAP (3–22, 31–47
// and 51–68: what deforms the face; head rotation 48–50 and the eyeballs' turns, thrusts
// and pupils 23–30, angles and dilations in other units, left out) is at least `share` of
// the stream's largest.
std::vector<int> apex_frames(const FapStream& stream, double share = 0.8);

}  // namespace fapkit
