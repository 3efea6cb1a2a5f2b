// Other trackers' landmark files: OpenFace 2.0 CSV (its header, its spaces, its frame of
// reference), the 68-point CSV and JSON; and every way such a file can be bad.
#include "fapkit/converters/landmark_formats.h"

#include <gtest/gtest.h>

#include <cmath>

#include "error_message.h"
#include "fapkit/base/limits.h"

namespace fapkit {
namespace {

using test::message_of;

// A two-row OpenFace file with the columns import reads, in OpenFace's spacing.
std::string openface_text(const std::string& rows_extra = "", int faces = 1) {
  std::string header =
      "frame, face_id, timestamp, confidence, success, gaze_angle_x, gaze_angle_y, "
      "pose_Tx, pose_Rx, pose_Ry, pose_Rz";
  for (const char* axis : {"x_", "y_"})
    for (int i = 0; i < 68; ++i) header += ", " + std::string(axis) + std::to_string(i);
  header += ", AU06_r, AU12_r, AU06_c\n";
  std::string text = header;
  for (int f = 1; f <= 2; ++f)
    for (int id = 0; id < faces; ++id) {
      std::string row = std::to_string(f) + ", " + std::to_string(id) + ", " +
                        std::to_string((f - 1) * 0.04) + ", 0.98, 1, 0.2, -0.1, 5, 0.05, 0.3, -0.1";
      for (int i = 0; i < 68; ++i) row += ", " + std::to_string(100 + i + 50 * id);
      for (int i = 0; i < 68; ++i) row += ", " + std::to_string(200 + i);
      row += ", 1.5, 3.25, 1\n";
      text += row;
    }
  return text + rows_extra;
}

TEST(OpenFaceCsv, ReadsLandmarksPoseGazeAndActionUnitsInMpeg4Sense) {
  const LandmarkTrack t = read_openface_csv(openface_text(), "of.csv");
  ASSERT_EQ(t.frames.size(), 2u);
  EXPECT_DOUBLE_EQ(t.fps, 25);  // timestamps 0.04 s apart
  const LandmarkFrame& f = t.frames[1];
  EXPECT_EQ(f.number, 2);
  EXPECT_DOUBLE_EQ(f.confidence, 0.98);
  EXPECT_TRUE(f.success);
  ASSERT_TRUE(f.points && f.head && f.gaze);
  EXPECT_EQ((*f.points)[67], Eigen::Vector2d(167, 267));
  // OpenFace's camera frame (x right, y down, z away): pitch Rx, yaw −Ry, roll −Rz.
  EXPECT_EQ(*f.head, Eigen::Vector3d(0.05, -0.3, 0.1));
  EXPECT_EQ(*f.gaze, Eigen::Vector2d(0.2, -0.1));
  EXPECT_DOUBLE_EQ(f.action_units[4], 1.5);    // AU06
  EXPECT_DOUBLE_EQ(f.action_units[8], 3.25);   // AU12
  EXPECT_TRUE(std::isnan(f.action_units[0]));  // no AU01 column
}

TEST(OpenFaceCsv, ChoosesAFaceAndSaysWhichThereAre) {
  const std::string two = openface_text("", 2);
  EXPECT_EQ(message_of([&] { read_openface_csv(two, "of.csv"); }),
            "of.csv: holds faces 0, 1: choose one (--face-id)");
  const LandmarkTrack t = read_openface_csv(two, "of.csv", 1);
  ASSERT_EQ(t.frames.size(), 2u);
  EXPECT_EQ((*t.frames[0].points)[0], Eigen::Vector2d(150, 200));
  EXPECT_EQ(message_of([&] { read_openface_csv(two, "of.csv", 3); }),
            "of.csv: no face 3 (faces: 0, 1)");
}

TEST(OpenFaceCsv, BadFilesNameTheLineAndColumn) {
  EXPECT_EQ(
      message_of([] { read_openface_csv("frame, face_id, AU01_r\n1, 0, 2\n", "a.csv"); }),
      "a.csv:1: no landmark columns x_0 … x_67, y_0 … y_67 (OpenFace writes them with -2Dfp)");
  EXPECT_EQ(message_of([] { read_openface_csv("frame, x_0, y_0\n", "b.csv"); }),
            "b.csv:1: the header has some landmark columns but no 'x_1'");
  EXPECT_EQ(message_of([] { read_openface_csv("confidence, success\n", "c.csv"); }),
            "c.csv:1: expected OpenFace's header row (frame, face_id, timestamp, confidence, …)");
  EXPECT_EQ(message_of([] { read_openface_csv(openface_text("3, 0, 0.08\n"), "d.csv"); }),
            "d.csv:4: expected 150 columns as the header has, found 3");
  std::string nan = openface_text();
  nan.replace(nan.rfind(", 267"), 5, ", nan");
  EXPECT_EQ(message_of([&] { read_openface_csv(nan, "e.csv"); }),
            "e.csv:3: column 147 'y_67': expected a number, found 'nan'");
  EXPECT_EQ(message_of([] { read_openface_csv("", "f.csv"); }),
            "f.csv: empty file: expected OpenFace's header row");
  EXPECT_EQ(message_of([] {
              read_openface_csv(openface_text().substr(0, openface_text().find('\n') + 1), "g.csv");
            }),
            "g.csv: no rows after the header");
  // Angles beyond ±π (an infinity in the making) and frame numbers that are not whole
  // numbers in range (1e30 read as −9223372036854775808) name their line and column.
  std::string pose = openface_text();
  pose.replace(pose.rfind(", 0.05, 0.3"), 11, ", 1e308, 0.3");
  EXPECT_EQ(message_of([&] { read_openface_csv(pose, "h.csv"); }),
            "h.csv:3: column 9 'pose_Rx': expected an angle in radians within ±π, found '1e308'");
  std::string frame = openface_text();
  frame.replace(frame.rfind("\n2, 0,"), 6, "\n1e30, 0,");
  EXPECT_EQ(message_of([&] { read_openface_csv(frame, "i.csv"); }),
            "i.csv:3: column 1 'frame': expected a whole number within ±2^53, found '1e30'");
}

TEST(OpenFaceCsv, WritesOpenFacesFullLayoutAndReadsItBack) {
  LandmarkTrack t;
  t.fps = 30;
  for (int f = 0; f < 3; ++f) {
    LandmarkFrame lf;
    lf.number = f + 1;
    lf.time_s = f / 30.0;
    Landmarks68 p;
    for (int i = 0; i < 68; ++i) p[i] = {10.5 + i + f, 20.25 + i};
    lf.points = p;
    lf.head = Eigen::Vector3d(0.01 * f, -0.02 * f, 0.03 * f);
    lf.gaze = Eigen::Vector2d(0.1, 0.2 * f);
    lf.action_units[15] = 1.25 * f;  // AU26
    t.frames.push_back(lf);
  }
  const std::string text = write_openface_csv(t, /*full=*/true);
  const std::string header = text.substr(0, text.find('\n'));
  EXPECT_EQ(header.substr(0, 60), "frame, face_id, timestamp, confidence, success, gaze_0_x, ga");
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 713);  // 714 columns, as OpenFace 2.0
  EXPECT_NE(header.find(", AU45_r, AU01_c, AU02_c"), std::string::npos);
  const LandmarkTrack back = read_openface_csv(text, "w.csv");
  ASSERT_EQ(back.frames.size(), 3u);
  EXPECT_DOUBLE_EQ(back.fps, 30);
  for (int f = 0; f < 3; ++f) {
    EXPECT_EQ(*back.frames[f].points, *t.frames[f].points);
    EXPECT_TRUE(back.frames[f].head->isApprox(*t.frames[f].head) || f == 0);
    EXPECT_EQ(*back.frames[f].gaze, *t.frames[f].gaze);
    EXPECT_DOUBLE_EQ(back.frames[f].action_units[15], 1.25 * f);
    EXPECT_DOUBLE_EQ(back.frames[f].action_units[0], 0);  // written as 0 in the full layout
  }
}

TEST(LandmarkFiles, JsonAndCsvRoundTripAndRejectBadInput) {
  LandmarkTrack t;
  for (int f : {0, 2}) {
    LandmarkFrame lf;
    lf.number = f;
    Landmarks68 p;
    for (int i = 0; i < 68; ++i) p[i] = {1.5 * i, 2.25 * i + f};
    lf.points = p;
    t.frames.push_back(lf);
  }
  t.fps = 29.97;
  t.image_width = 640;
  t.image_height = 360;
  const LandmarkTrack j = read_landmarks_json(write_landmarks_json(t), "l.json");
  ASSERT_EQ(j.frames.size(), 2u);
  EXPECT_EQ(j.frames[1].number, 2);
  EXPECT_EQ(*j.frames[1].points, *t.frames[1].points);
  EXPECT_DOUBLE_EQ(j.fps, 29.97);  // the video's rate and size travel with its landmarks
  EXPECT_EQ(j.image_width, 640);
  EXPECT_EQ(j.image_height, 360);
  std::string csv = "frame";
  for (int i = 0; i < 68; ++i) csv += ",x" + std::to_string(i) + ",y" + std::to_string(i);
  std::string row = "\n7";
  for (int i = 0; i < 68; ++i) row += "," + std::to_string(i) + "," + std::to_string(2 * i);
  const LandmarkTrack c = read_landmarks_csv(csv + row + "\n", "l.csv");
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(c.frames[0].number, 7);
  EXPECT_EQ((*c.frames[0].points)[67], Eigen::Vector2d(67, 134));

  EXPECT_EQ(message_of([] { read_landmarks_json("{}", "a.json"); }),
            "a.json: expected {\"format\": \"fapkit.landmarks\", \"frames\": [{\"frame\": n, "
            "\"points\": [[x, y] × 68]}, …]} or the array of frames alone");
  EXPECT_EQ(
      message_of([] { read_landmarks_json("[{\"frame\": 0, \"points\": [[1, 2]]}]", "b.json"); }),
      "b.json: entry 0: expected 68 points, found 1");
  EXPECT_EQ(message_of([] { read_landmarks_csv("frame,x0,y0\n", "c.csv"); }),
            "c.csv:1: expected the header row 'frame,x0,y0,x1,y1,…,x67,y67'");
  EXPECT_EQ(message_of([&] { read_landmarks_csv(csv + "\n1,2,3\n", "d.csv"); }),
            "d.csv:2: expected 137 columns as the header has, found 3");
}

// The array of frames alone (what fapkit wrote before the file carried the video's rate and
// size, and what other tools write) is read, with 25 fps and no size; the object's own
// fields are checked.
TEST(LandmarkFiles, JsonWithoutTheHeaderAndBadHeaders) {
  std::string points = "[";
  for (int i = 0; i < 68; ++i) points += (i ? ",[" : "[") + std::to_string(i) + ",1]";
  const std::string frames = "[{\"frame\": 4, \"points\": " + points + "]}]";
  const LandmarkTrack bare = read_landmarks_json(frames, "a.json");
  ASSERT_EQ(bare.frames.size(), 1u);
  EXPECT_EQ(bare.frames[0].number, 4);
  EXPECT_DOUBLE_EQ(bare.fps, 25);
  EXPECT_EQ(bare.image_width, 0);
  auto with = [&](const std::string& fields) {
    return "{" + fields + "\"frames\": " + frames + "}";
  };
  EXPECT_EQ(read_landmarks_json(with("\"image_size\": [400, 300], "), "b.json").image_height, 300);
  EXPECT_EQ(
      message_of([&] { read_landmarks_json(with("\"image_size\": [400.5, 300], "), "c.json"); }),
      "c.json: image_size: expected a whole number within ±2^53, found 400.5");
  EXPECT_EQ(message_of([&] { read_landmarks_json(with("\"image_size\": [0, 300], "), "d.json"); }),
            message_of([] { check_image_size(0, 300, "d.json"); }));
  EXPECT_EQ(message_of([&] { read_landmarks_json(with("\"fps\": 0, "), "e.json"); }),
            "e.json: fps: expected a frame rate within 0.01..1000, found 0");
  EXPECT_EQ(
      message_of([&] { read_landmarks_json(with("\"format\": \"fapkit.track\", "), "f.json"); }),
      "f.json: expected format \"fapkit.landmarks\", found \"fapkit.track\"");
  std::string text = "[{\"points\": [[\"a\", 1]";
  for (int i = 1; i < 68; ++i) text += ",[1,1]";
  EXPECT_EQ(message_of([&] { read_landmarks_json(text + "]}]", "g.json"); }),
            "g.json: entry 0: point 0: expected finite numbers, found [\"a\",1]");
}

// A JSON frame number is read whole or refused, as the CSV's are (csv::Lines::whole):
// 1.5 was frame 1, 2⁶³ wrapped to −2⁶³, "7" a type error; a confidence outside 0..1 was kept.
TEST(LandmarkFiles, JsonFrameNumbersAndConfidencesAreCheckedNotCast) {
  std::string points = "[";
  for (int i = 0; i < 68; ++i) points += (i ? ",[" : "[") + std::to_string(i) + ",1]";
  points += "]";
  auto entry = [&](const std::string& fields) {
    return "[{" + fields + "\"points\": " + points + "}]";
  };
  EXPECT_EQ(read_landmarks_json(entry("\"frame\": 12, "), "a.json").frames[0].number, 12);
  EXPECT_EQ(read_landmarks_json(entry("\"frame\": -3.0, "), "a.json").frames[0].number, -3);
  EXPECT_EQ(read_landmarks_json(entry(""), "a.json").frames[0].number, 0);
  EXPECT_DOUBLE_EQ(
      read_landmarks_json(entry("\"confidence\": 0.25, "), "a.json").frames[0].confidence, 0.25);
  EXPECT_EQ(message_of([&] { read_landmarks_json(entry("\"frame\": 1.5, "), "b.json"); }),
            "b.json: entry 0: frame: expected a whole number within ±2^53, found 1.5");
  EXPECT_EQ(
      message_of([&] { read_landmarks_json(entry("\"frame\": 9223372036854775808, "), "c.json"); }),
      "c.json: entry 0: frame: expected a whole number within ±2^53, found "
      "9223372036854775808");
  EXPECT_EQ(message_of([&] { read_landmarks_json(entry("\"frame\": \"7\", "), "d.json"); }),
            "d.json: entry 0: frame: expected a whole number within ±2^53, found \"7\"");
  EXPECT_EQ(message_of([&] { read_landmarks_json(entry("\"confidence\": 3, "), "e.json"); }),
            "e.json: entry 0: confidence: expected a number within 0..1, found 3");
}

}  // namespace
}  // namespace fapkit
