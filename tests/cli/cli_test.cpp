// The fap verbs end to end: exit codes, messages and outputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "fapkit/base/file_io.h"
#include "fapkit/converters/fap_table_io.h"
#include "fapkit/converters/landmark_formats.h"
#include "fapkit/face/model_io.h"
#include "fapkit/fap/fap_io.h"
#include "fapkit/fap/validate.h"
#include "run_cli.h"
#include "shared_data.h"
#include "strict_fap_reader.h"
#include "truth_landmarks.h"

namespace fapkit {
namespace {

namespace fs = std::filesystem;
using test::run_fapkit;

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("fapkit_cli_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& content) {
    std::ofstream(dir_ / name, std::ios::binary) << content;
    return dir_ / name;
  }
  fs::path dir_;
};

std::string one_frame_fap() {
  std::string mask(135, ' ');
  for (int i = 0; i < 68; ++i) mask[2 * i] = i == 2 ? '1' : '0';
  return "2.1 jaw 25 1\n" + mask + "\n0 512\n";
}

TEST_F(CliTest, InfoPrintsTheSummary) {
  const auto f = write("jaw.fap", one_frame_fap());
  const auto r = run_fapkit("info " + f.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("frames    1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("open_jaw"), std::string::npos) << r.output;
}

TEST_F(CliTest, InfoJsonIsMachineReadable) {
  const auto f = write("jaw.fap", one_frame_fap());
  const auto r = run_fapkit("info --json " + f.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\"frames\": 1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"max\": 512"), std::string::npos) << r.output;
}

TEST_F(CliTest, ValidateExitCodes) {
  const auto good = write("good.fap", one_frame_fap());
  EXPECT_EQ(run_fapkit("validate " + good.string()).exit_code, 0);
  std::string bad = one_frame_fap();
  bad.replace(bad.find("512"), 3, "2000");
  const auto out_of_range = write("range.fap", bad);
  const auto r = run_fapkit("validate " + out_of_range.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("open_jaw = 2000"), std::string::npos) << r.output;
}

TEST_F(CliTest, ConvertRoundTripsThroughCsvAndJson) {
  const auto f = write("jaw.fap", one_frame_fap());
  ASSERT_EQ(run_fapkit("convert " + f.string() + " " + (dir_ / "a.csv").string()).exit_code, 0);
  ASSERT_EQ(run_fapkit("convert " + (dir_ / "a.csv").string() + " " + (dir_ / "b.json").string())
                .exit_code,
            0);
  ASSERT_EQ(run_fapkit("convert " + (dir_ / "b.json").string() + " " + (dir_ / "c.fap").string())
                .exit_code,
            0);
  EXPECT_EQ(read_fap_file(dir_ / "c.fap"), read_fap_file(f));
}

// Many inputs in one call: a folder and a file, one output per input in -o DIR, a bad
// input reported by name with nothing written for it while the others are converted,
// exit 2; two inputs that would write the same output are refused before anything is.
TEST_F(CliTest, ConvertManyInputsIntoAFolder) {
  fs::create_directories(dir_ / "in");
  std::ofstream(dir_ / "in" / "a.fap") << one_frame_fap();
  std::ofstream(dir_ / "in" / "b.fap") << one_frame_fap();
  std::ofstream(dir_ / "in" / "notes.txt") << "not an input";
  std::string bad = one_frame_fap();
  bad.replace(bad.find("512"), 3, "nan");
  const auto c = write("c.fap", bad);  // a value that is not a number
  for (const char* jobs : {"1", "2"}) {
    SCOPED_TRACE(jobs);
    const fs::path out = dir_ / ("out" + std::string(jobs));
    const auto r = run_fapkit("convert " + (dir_ / "in").string() + " " + c.string() + " -o " +
                              out.string() + " --to csv -j " + jobs);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("fapkit convert: error: " + c.string() + ":"), std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("converted 2 of 3 files"), std::string::npos) << r.output;
    EXPECT_EQ(read_fap_any((out / "a.csv").string()), read_fap_file(dir_ / "in" / "a.fap"));
    EXPECT_TRUE(fs::exists(out / "b.csv"));
    EXPECT_FALSE(fs::exists(out / "c.csv"));
    EXPECT_FALSE(fs::exists(out / "notes.csv"));
  }
  const auto same =
      run_fapkit("convert " + (dir_ / "in" / "a.fap").string() + " " +
                 write("a.fap", one_frame_fap()).string() + " -o " + (dir_ / "clash").string());
  EXPECT_EQ(same.exit_code, 2);
  EXPECT_NE(same.output.find("would both write"), std::string::npos) << same.output;
  EXPECT_FALSE(fs::exists(dir_ / "clash" / "a.fap"));
  // Without -o: exactly an input and an output.
  const auto three = run_fapkit("convert " + c.string() + " " + c.string() + " x.fap");
  EXPECT_EQ(three.exit_code, 2);
  EXPECT_NE(three.output.find("give an input and an output, or inputs and -o DIR"),
            std::string::npos)
      << three.output;
  // `-o out.csv` names a file where a folder is meant: refused, nothing made.
  const auto file_like = run_fapkit("convert " + (dir_ / "in" / "a.fap").string() + " -o " +
                                    (dir_ / "a.csv").string());
  EXPECT_EQ(file_like.exit_code, 2);
  EXPECT_NE(file_like.output.find("to convert one file, give both"), std::string::npos)
      << file_like.output;
  EXPECT_FALSE(fs::exists(dir_ / "a.csv"));
  // info and validate take folders too.
  const auto info = run_fapkit("validate " + (dir_ / "in").string());
  EXPECT_EQ(info.exit_code, 0) << info.output;
  EXPECT_NE(info.output.find("a.fap: ok"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("b.fap: ok"), std::string::npos) << info.output;
}

struct BadInput {
  const char* name;
  std::string content;   // written to the input file unless `path` is set
  const char* expected;  // part of the message
};

TEST_F(CliTest, BadInputGivesExitCode2AMessageAndNoOutput) {
  const std::vector<BadInput> cases = {
      {"empty", "", "no header row"},  // as CSV below
      {"empty_fap", "", "empty: no header and no frames"},
      {"garbage", std::string("\x00\xff\x13garbage\n", 11), "expected a header"},
      {"only_stray_lines", "100\n00:00:01\n", "expected a header"},
      {"truncated", one_frame_fap().substr(0, 40), "expected a mask line of 68 bits"},
      {"nan",
       [] {
         auto s = one_frame_fap();
         s.replace(s.find("512"), 3, "nan");
         return s;
       }(),
       "expected a number for FAP 3"},
      {"huge_count", "2.1 x 25 2147483648\n", "header declares"},
  };
  for (const BadInput& c : cases) {
    SCOPED_TRACE(c.name);
    const bool csv = std::string(c.name) == "empty";
    const auto in = write(std::string(c.name) + (csv ? ".csv" : ".fap"), c.content);
    const auto out = dir_ / (std::string(c.name) + ".json");
    const auto r = run_fapkit("convert " + in.string() + " " + out.string());
    if (std::string(c.name) == "huge_count") {
      // Not an error: an empty stream with a warning; info says so.
      EXPECT_EQ(r.exit_code, 0) << r.output;
      EXPECT_NE(run_fapkit("info " + in.string()).output.find(c.expected), std::string::npos);
      continue;
    }
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("fapkit convert: error: " + in.string() + ":"), std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST_F(CliTest, MissingFileAndUnwritableOutput) {
  auto r = run_fapkit("info " + (dir_ / "none.fap").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("fapkit info: error: " + (dir_ / "none.fap").string() + ": cannot open"),
            std::string::npos)
      << r.output;
  const auto f = write("jaw.fap", one_frame_fap());
  r = run_fapkit("convert " + f.string() + " " + (dir_ / "no/such/dir/x.fap").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = run_fapkit("convert " + f.string() + " " + (dir_ / "x.txt").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown output format"), std::string::npos) << r.output;
}

// A machine failure is not bad input: a write that the file-size limit cuts short (as a
// full disk would) exits 1, with one line, and leaves nothing behind.
TEST_F(CliTest, AFailedWriteExits1) {
  const auto out = dir_ / "out.fap";
  const std::string command = "trap '' XFSZ; ulimit -f 1; " + std::string(FAPKIT_BINARY) +
                              " convert " +
                              (test::source_dir() / "samples" / "fap" / "smile.fap").string() +
                              " " + out.string() + " 2>&1";
  std::string output;
  FILE* pipe = ::popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) output.append(buf, n);
  const int status = ::pclose(pipe);
  ASSERT_TRUE(WIFEXITED(status)) << output;
  EXPECT_EQ(WEXITSTATUS(status), 1) << output;
  EXPECT_EQ(output, "fapkit convert: error: " + out.string() + ": cannot write (disk full?)\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), {}), 0) << "nothing left behind";
}

// encode's help says what encode does: the frontal FAPs, rotations only from the track's angles.
TEST_F(CliTest, EncodeHelpSaysWhichFapsItEncodes) {
  const auto r = run_fapkit("encode --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("head rotation (FAPs 48-50) and gaze where the track has them"),
            std::string::npos)
      << r.output;
}

// The shared libraries the dynamic loader opens for a command (LD_DEBUG=files).
std::string loaded_libraries(const std::string& args) {
  const std::string command = "LD_DEBUG=files " + std::string(FAPKIT_BINARY) + " " + args + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  std::string out;
  char line[4096];
  while (pipe && std::fgets(line, sizeof line, pipe))
    if (std::strstr(line, "file=") && std::strstr(line, "needed by") == nullptr) out += line;
  if (pipe) ::pclose(pipe);
  return out;
}

// A verb that touches no image or video starts without OpenCV, OSMesa, dlib (and their
// FFmpeg, GStreamer and GDAL); play opens the renderer's libraries and ISA-L (PNG), but no
// image codecs, video or dlib unless it writes a video; fit opens the media library.
TEST_F(CliTest, EachVerbLoadsOnlyTheLibrariesItUses) {
  const std::string smile = (test::source_dir() / "samples" / "fap" / "smile.fap").string();
  const std::string info = loaded_libraries("info " + smile);
  ASSERT_NE(info.find("libfapkit_fap"), std::string::npos) << info;
  for (const char* heavy : {"opencv", "OSMesa", "dlib", "avcodec", "gdal", "gstreamer",
                            "libfapkit_pipeline_", "libfapkit_vision", "libfapkit_player"})
    EXPECT_EQ(info.find(heavy), std::string::npos) << heavy << " loaded by info:\n" << info;
  const std::string play =
      loaded_libraries("play --fap " + smile + " --size 32x32 -o " + (dir_ / "frames").string());
  EXPECT_TRUE(fs::exists(dir_ / "frames" / "frame_00000.png"));
  for (const char* used : {"libfapkit_pipeline_play", "libfapkit_player", "OSMesa", "libisal"})
    EXPECT_NE(play.find(used), std::string::npos) << used << " not loaded by play:\n" << play;
  for (const char* heavy : {"imgcodecs", "videoio", "dlib", "avcodec", "gdal", "gstreamer",
                            "libfapkit_pipeline_media", "libfapkit_vision", "libfapkit_video"})
    EXPECT_EQ(play.find(heavy), std::string::npos) << heavy << " loaded by play:\n" << play;
  const std::string video =
      loaded_libraries("play --fap " + smile + " --size 32x32 -o " + (dir_ / "smile.mkv").string());
  EXPECT_TRUE(fs::exists(dir_ / "smile.mkv"));
  for (const char* used : {"libfapkit_video", "videoio"})
    EXPECT_NE(video.find(used), std::string::npos) << used << " not loaded for a video";
  const std::string fit =
      loaded_libraries("fit --image " + smile + " --auto -o " + (dir_ / "f.json").string());
  EXPECT_NE(fit.find("libfapkit_pipeline_media"), std::string::npos) << fit;
}

// The README's worked example: an OpenFace CSV → a track → .fap, a clone, frames, a .glb,
// ARKit weights, AU intensities — the mouth opening that went in comes out everywhere.
TEST_F(CliTest, FromAnOpenFaceCsvToEveryOutput) {
  const FaceModel& model = builtin_face();
  const Points2 neutral = test::frontal_pixels(model);
  LandmarkTrack t;
  t.fps = 30;
  for (int f = 0; f < 10; ++f) {
    LandmarkFrame lf;
    lf.number = f + 1;
    lf.time_s = f / 30.0;
    Landmarks68 p = test::truth_landmarks(neutral, model);
    for (int i : {5, 6, 7, 8, 9, 10, 11, 55, 56, 57, 58, 59, 65, 66, 67}) p[i].y() += 1.5 * f;
    lf.points = p;
    lf.action_units.fill(0);
    lf.action_units[15] = 0.3 * f;  // AU26 jaw drop, as OpenFace would see it
    t.frames.push_back(lf);
  }
  const fs::path csv = write("face.csv", write_openface_csv(t, true));
  const std::string d = dir_.string();
  auto r = run_fapkit("import --openface " + csv.string() + " --fitted " + d + "/face.json -o " +
                      d + "/track.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("imported 10 frames (0 interpolated)"), std::string::npos) << r.output;
  r = run_fapkit("encode --track " + d + "/track.json --fps 30 -o " + d + "/face.fap");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const FapStream s = read_fap_file(dir_ / "face.fap");
  EXPECT_GT(s.frames.back().get(3), 100) << "open_jaw at the last frame";
  for (const std::string& args :
       {"clone --source " + d + "/track.json --face " + d + "/face.json -o " + d + "/clone.json",
        "play --anim " + d + "/clone.json --size 64x64 -o " + d + "/frames",
        "apply --fap " + d + "/face.fap --face " + d + "/face.json -o " + d + "/apply.json",
        "export --fap " + d + "/face.fap -o " + d + "/face.glb",
        "convert --arkit " + d + "/face.fap " + d + "/arkit.csv",
        "convert --to-au " + d + "/face.fap " + d + "/au.csv",
        "convert --from-au " + csv.string() + " " + d + "/from_au.fap"}) {
    SCOPED_TRACE(args);
    r = run_fapkit(args);
    EXPECT_EQ(r.exit_code, 0) << r.output;
  }
  EXPECT_TRUE(fs::exists(dir_ / "frames" / "frame_00009.png"));
  EXPECT_TRUE(fs::exists(dir_ / "face.glb"));
  const std::string arkit = read_file(dir_ / "arkit.csv");
  EXPECT_NE(arkit.find("jawOpen"), std::string::npos);
  EXPECT_EQ(read_fap_file(dir_ / "from_au.fap").frames.back().get(3), 486);  // 2.7 × 900 / 5
  // The import is usable without the image libraries.
  const std::string libs =
      loaded_libraries("import --openface " + csv.string() + " -o " + d + "/again.json");
  for (const char* heavy : {"opencv", "OSMesa", "dlib", "libfapkit_pipeline_media"})
    EXPECT_EQ(libs.find(heavy), std::string::npos) << heavy << " loaded by import:\n" << libs;
}

// #30: a Live Link Face take in, and everything after it; bad captures refused.
TEST_F(CliTest, FromALiveLinkFaceTakeToEveryOutput) {
  const auto take = test::shared_dir() / "samples/arkit/livelinkface_rom.csv";
  FAPKIT_REQUIRE_SHARED(take);
  const std::string d = dir_.string();
  auto r = run_fapkit("convert --from-arkit " + take.string() + " " + d + "/take.fap");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const std::string& note : std::vector<std::string>{
           "Live Link Face CSV, 4030 rows at 30 frames/s (from the timecodes)",
           "1 row on a time step another row had (duplicated timecodes), dropped",
           "3 time steps no row had (dropped timecodes), interpolated",
           "gaze (FAPs 23-26): from the eye angles", "-> " + d + "/take.fap (4032 frames)"})
    EXPECT_NE(r.output.find(note), std::string::npos) << note << "\n" << r.output;
  const FapStream s = read_fap_file(dir_ / "take.fap");
  EXPECT_EQ(s.fps, 30);
  EXPECT_EQ(s.frames.size(), 4032u);
  for (const std::string& args :
       {"play --fap " + d + "/take.fap --size 64x64 --fps 2 -o " + d + "/frames",
        "export --fap " + d + "/take.fap -o " + d + "/take.glb",
        "convert --arkit " + d + "/take.fap " + d + "/back.csv",
        "convert --from-arkit --fps 60 " + take.string() + " " + d + "/take60.json"}) {
    SCOPED_TRACE(args);
    r = run_fapkit(args);
    EXPECT_EQ(r.exit_code, 0) << r.output;
  }
  EXPECT_TRUE(fs::exists(dir_ / "frames" / "frame_00100.png"));
  EXPECT_TRUE(fs::exists(dir_ / "take.glb"));
  const auto candide = test::shared_dir() / "models/candide3.wfm";
  if (fs::exists(candide)) {  // another face model plays it too
    r = run_fapkit("play --fap " + d + "/take.fap --model " + candide.string() +
                   " --size 64x64 --fps 1 -o " + d + "/candide");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(fs::exists(dir_ / "candide" / "frame_00100.png"));
  }
  EXPECT_EQ(read_fap_any(dir_ / "take60.json").frames.size(), 8063u);  // 4032 steps at 30
  const std::string back = read_file(dir_ / "back.csv");
  EXPECT_EQ(std::count(back.begin(), back.end(), '\n'), 4033);
}

TEST_F(CliTest, BadCapturesExit2WithFileLineAndColumnAndWriteNothing) {
  const std::string header =
      "Timecode,BlendShapeCount,EyeBlinkLeft,EyeLookDownLeft,EyeLookInLeft,EyeLookOutLeft,"
      "EyeLookUpLeft,EyeSquintLeft,EyeWideLeft,EyeBlinkRight,EyeLookDownRight,EyeLookInRight,"
      "EyeLookOutRight,EyeLookUpRight,EyeSquintRight,EyeWideRight,JawForward,JawRight,JawLeft,"
      "JawOpen,MouthClose,MouthFunnel,MouthPucker,MouthRight,MouthLeft,MouthSmileLeft,"
      "MouthSmileRight,MouthFrownLeft,MouthFrownRight,MouthDimpleLeft,MouthDimpleRight,"
      "MouthStretchLeft,MouthStretchRight,MouthRollLower,MouthRollUpper,MouthShrugLower,"
      "MouthShrugUpper,MouthPressLeft,MouthPressRight,MouthLowerDownLeft,MouthLowerDownRight,"
      "MouthUpperUpLeft,MouthUpperUpRight,BrowDownLeft,BrowDownRight,BrowInnerUp,BrowOuterUpLeft,"
      "BrowOuterUpRight,CheekPuff,CheekSquintLeft,CheekSquintRight,NoseSneerLeft,NoseSneerRight,"
      "TongueOut\n";
  auto row = [](const std::string& tc, const std::string& jaw) {
    std::string r = tc + ",52";
    for (int k = 0; k < 52; ++k) r += k == 17 ? "," + jaw : ",0";
    return r + "\n";
  };
  std::string missing = header;
  missing.replace(missing.find(",JawOpen"), 8, "");
  const std::vector<BadInput> cases = {
      {"empty", "", "empty file: no header, no rows"},
      {"ragged", header + row("10:00:00:00.0", "0.5") + "10:00:00:02.0,52,0.1,0.2\n",
       ":3: expected 54 columns as the header has, found 4"},
      {"missing_shape", missing + "10:00:00:00.0,52\n",
       ":1: no column for the blendshape 'jawOpen'"},
      {"not_a_number", header + row("10:00:00:00.0", "wide"),
       ":2: column 20 'JawOpen': expected a number, found 'wide'"},
      {"nan", header + row("10:00:00:00.0", "NaN"),
       ":2: column 20 'JawOpen': expected a number, found 'NaN'"},
      {"out_of_range", header + row("10:00:00:00.0", "7"),
       ":2: column 20 'JawOpen': expected a weight in [0, 1], found 7"},
      {"time_goes_back", header + row("10:00:01:00.0", "0") + row("10:00:00:10.0", "0"),
       ":3: the time goes back"},
  };
  for (const BadInput& c : cases) {
    SCOPED_TRACE(c.name);
    const auto in = write(std::string(c.name) + ".csv", c.content);
    const auto out = dir_ / (std::string(c.name) + ".fap");
    const auto r = run_fapkit("convert --from-arkit " + in.string() + " " + out.string());
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("fapkit convert: error: " + in.string() + ":"), std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST_F(CliTest, PlayAndExportManyInputs) {
  const std::string smile = (test::source_dir() / "samples" / "fap" / "smile.fap").string();
  auto r = run_fapkit("export " + smile + " " + smile + " --output-dir " + (dir_ / "g").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;  // two inputs named alike: one would overwrite the other
  EXPECT_NE(r.output.find("would both write"), std::string::npos) << r.output;
  r = run_fapkit("export " + smile + " --output-dir " + (dir_ / "g").string() + " --to gltf");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "g" / "smile.gltf"));
  EXPECT_NE(r.output.find("exported 1 of 1 streams"), std::string::npos) << r.output;
  // One stream and -o: the stream is played (as with --fap); two and -o: refused.
  r = run_fapkit("play " + smile + " --size 32x32 -o " + (dir_ / "one").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "one" / "frame_00000.png"));
  r = run_fapkit("export " + smile + " -o " + (dir_ / "one.glb").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "one.glb"));
  r = run_fapkit("play " + smile + " " + smile + " -o " + (dir_ / "p").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("2 inputs: -o takes one; several go with --output-dir DIR"),
            std::string::npos)
      << r.output;
  r = run_fapkit("play " + smile + " --fap " + smile + " -o " + (dir_ / "p").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("an input and --fap or --anim"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "p"));
  r = run_fapkit("play " + smile + " --size 32x32 --output-dir " + (dir_ / "p").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "p" / "smile" / "frame_00000.png"));
}

TEST_F(CliTest, UsageErrorsExit2) {
  EXPECT_EQ(run_fapkit("").exit_code, 2);
  EXPECT_EQ(run_fapkit("frobnicate").exit_code, 2);
  EXPECT_EQ(run_fapkit("info").exit_code, 2);
  EXPECT_EQ(run_fapkit("--help").exit_code, 0);
}

// validate prints, per file, either "ok (N frames)" or one line per problem that the
// library's validate() finds, and exits 1 exactly when there are problems.
TEST_F(CliTest, EverySampleValidatesAsTheLibraryDoes) {
  const auto samples = test::shared_dir() / "samples" / "fap";
  FAPKIT_REQUIRE_SHARED(samples);
  int files = 0, with_problems = 0;
  for (const auto& e : fs::recursive_directory_iterator(samples)) {
    if (e.path().extension() != ".fap") continue;
    SCOPED_TRACE(e.path().string());
    FapReadReport report;
    const FapStream s = read_fap_file(e.path(), {}, &report);
    const auto issues = validate(s, &report);
    const auto r = run_fapkit("validate '" + e.path().string() + "'");
    EXPECT_EQ(r.exit_code, issues.empty() ? 0 : 1) << r.output;
    if (issues.empty()) {
      EXPECT_EQ(r.output,
                e.path().string() + ": ok (" + std::to_string(s.frames.size()) + " frames)\n");
    } else {
      EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'),
                static_cast<long>(issues.size()))
          << r.output;
      EXPECT_NE(r.output.find(issues.front().message), std::string::npos) << r.output;
      ++with_problems;
    }
    ++files;
  }
  EXPECT_EQ(files, 9);
  EXPECT_GT(with_problems, 0)
      << "some real files break the standard (VREng's ranges, Greta's numbering)";
}

// Every .fap that convert writes — from every real file, from a headerless stream, from
// a CSV of float values, with a fractional fps — reads right with a strict integer
// reader (Greta's fscanf "%d"), and says when a player would misread the fps.
TEST_F(CliTest, ConvertWritesFapThatStrictPlayersRead) {
  std::vector<fs::path> inputs = {test::source_dir() / "samples" / "fap" / "smile.fap"};
  const auto samples = test::shared_dir() / "samples" / "fap";
  if (fs::exists(samples))
    for (const auto& e : fs::recursive_directory_iterator(samples))
      if (e.path().extension() == ".fap") inputs.push_back(e.path());
  std::string headerless = one_frame_fap();
  headerless.erase(0, headerless.find('\n') + 1);
  inputs.push_back(write("no header.fap", headerless));
  const auto jaw = write("jaw.fap", one_frame_fap());
  ASSERT_EQ(run_fapkit("convert " + jaw.string() + " " + (dir_ / "jaw.csv").string()).exit_code, 0);
  std::string csv = read_file(dir_ / "jaw.csv");
  ASSERT_NE(csv.find(",512"), std::string::npos);
  csv.replace(csv.find(",512"), 4, ",-12.5");
  inputs.push_back(write("floats.csv", csv));
  int n = 0;
  for (const fs::path& in : inputs) {
    const fs::path out = dir_ / ("out" + std::to_string(n++) + ".fap");
    const auto r = run_fapkit("convert '" + in.string() + "' " + out.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    test::expect_players_read(out);
  }
  EXPECT_EQ(read_fap_file(dir_ / ("out" + std::to_string(n - 2) + ".fap")).name, "no_header");
  const FapStream floats = read_fap_file(dir_ / ("out" + std::to_string(n - 1) + ".fap"));
  EXPECT_EQ(floats.frames[0].get(3), -13);  // -12.5 rounds away from zero
  const auto r =
      run_fapkit("convert " + inputs.back().string() + " " + (dir_ / "again.fap").string());
  EXPECT_NE(r.output.find("(1 frames, 1 FAP value rounded to an integer)"), std::string::npos)
      << r.output;

  std::string odd = one_frame_fap();
  odd.replace(odd.find(" 25 "), 4, " 29.97 ");
  const auto w = run_fapkit("convert " + write("ntsc.fap", odd).string() + " " +
                            (dir_ / "ntsc_out.fap").string());
  EXPECT_EQ(w.exit_code, 0) << w.output;
  EXPECT_NE(w.output.find("warning: " + (dir_ / "ntsc_out.fap").string() +
                          ": frame rate 29.97 is not an integer"),
            std::string::npos)
      << w.output;
}

}  // namespace
}  // namespace fapkit

namespace fapkit {
namespace {

// Every verb: bad input → exit code 2, one message naming the file, no output left.
TEST_F(CliTest, EveryVerbRejectsBadInputCleanly) {
  const auto garbage = write("garbage.bin", std::string("\x00\x01\xfe\xff garbage", 12));
  const auto empty = write("empty.json", "");
  // A PNG whose header chunk fails its CRC: libpng complains on stderr, fapkit must not.
  const auto broken_png =
      write("broken.png", std::string("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\0\0\x0a\0\0\0\x0a"
                                      "\x08\x02\0\0\0\xde\xad\xbe\xef\0\0",
                                      35));
  const auto clicks = write("clicks.json", R"({"2.1": [5, 8], "3.5": [7, 3], "3.6": [3, 3]})");
  std::string of_header = "frame, face_id, confidence, success";
  for (const char* axis : {"x_", "y_"})
    for (int i = 0; i < 68; ++i) of_header += ", " + std::string(axis) + std::to_string(i);
  const auto ragged = write("ragged.csv", of_header + "\n1, 0, 0.9\n");
  const auto out = (dir_ / "out").string();
  struct Case {
    std::string args, file;
  };
  const std::vector<Case> cases = {
      {"model info --model " + garbage.string(), garbage.string()},
      {"model info --model " + empty.string(), empty.string()},
      {"model export --model builtin " + out + ".xyz", out + ".xyz"},
      {"play --fap " + garbage.string() + " -o " + out, garbage.string()},
      {"play --fap " + (dir_ / "missing.fap").string() + " -o " + out,
       (dir_ / "missing.fap").string()},
      {"play --anim " + empty.string() + " -o " + out, empty.string()},
      {"fit --image " + garbage.string() + " --points " + empty.string() + " -o " + out + ".json",
       garbage.string()},
      {"fit --image " + broken_png.string() + " --points " + clicks.string() + " -o " + out +
           ".json",
       broken_png.string()},
      {"track --video " + (dir_ / "none.mp4").string() + " --init " + empty.string() + " -o " +
           out + ".json",
       empty.string()},
      {"analyze --manifest " + garbage.string() + " -o " + out, garbage.string()},
      {"encode --track " + empty.string() + " -o " + out + ".fap", empty.string()},
      {"apply --fap " + garbage.string() + " --face " + empty.string() + " -o " + out + ".json",
       empty.string()},
      {"clone --source " + empty.string() + " --face " + empty.string() + " -o " + out + ".json",
       empty.string()},
      {"export --fap " + garbage.string() + " -o " + out + ".glb", garbage.string()},
      {"export -o " + out + ".stl", out + ".stl"},
      {"import --openface " + garbage.string() + " -o " + out + ".json", garbage.string()},
      {"import --landmarks " + empty.string() + " -o " + out + ".json", empty.string()},
      {"convert --from-au " + garbage.string() + " " + out + ".fap", garbage.string()},
      {"import --openface " + ragged.string() + " -o " + out + ".json", ragged.string() + ":2:"},
      {"import --openface " + ragged.string() + " --face-id 3 -o " + out + ".json",
       ragged.string() + ":2:"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const auto r = test::run_fapkit(c.args);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(": error: " + c.file), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << "one line: " << r.output;
    for (const char* ext : {"", ".json", ".fap", ".glb", ".xyz", ".stl"})
      EXPECT_FALSE(fs::exists(out + ext)) << ext;
  }
}

TEST_F(CliTest, AbsurdSizesAreRefused) {
  auto r = test::run_fapkit("play --fap " + write("a.fap", one_frame_fap()).string() +
                            " --size 100000x100000 -o " + (dir_ / "o").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--size"), std::string::npos) << r.output;
  const auto fitted = write(
      "f.json",
      R"({"format":"fapkit.fitted","version":1,"image_size":[100000,100000],"positions":[]})");
  r = test::run_fapkit("apply --fap " + write("b.fap", one_frame_fap()).string() + " --face " +
                       fitted.string() + " -o " + (dir_ / "o.json").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "o.json"));
  // A size that is not whole was truncated (400.5 played as 400), 1e30 cast past an int.
  for (const char* size : {"[400.5,300]", "[1e30,300]", "[400]", "\"400x300\""}) {
    const auto face = write("g.json", std::string(R"({"format":"fapkit.fitted","version":1,)") +
                                          R"("image_size":)" + size + R"(,"positions":[]})");
    r = test::run_fapkit(
        "--max-image-size 9000000000000000000 --max-image-pixels "
        "9000000000000000000 apply --fap " +
        (dir_ / "b.fap").string() + " --face " + face.string() + " -o " +
        (dir_ / "o.json").string());
    EXPECT_EQ(r.exit_code, 2) << size << ": " << r.output;
    EXPECT_NE(r.output.find("image_size"), std::string::npos) << size << ": " << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "o.json"));
  }
}

// A video cut in half (no index atom): FFmpeg's own complaint must not add a line.
TEST_F(CliTest, BrokenVideoGivesOneLine) {
  const auto video = dir_ / "v.mp4";
  ASSERT_EQ(
      run_fapkit("play --fap " + write("a.fap", one_frame_fap()).string() + " -o " + video.string())
          .exit_code,
      0);
  const std::string bytes = read_file(video);
  const auto cut = write("cut.mp4", bytes.substr(0, bytes.size() / 2));
  const auto r =
      run_fapkit("fit --image " + cut.string() + " --auto -o " + (dir_ / "f.json").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(": error: " + cut.string() + ": not a video"), std::string::npos)
      << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << "one line: " << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "f.json"));
}

// A video that ends before the frame count its header declares is tracked as far as it
// goes, and the shortfall is reported rather than passed over.
TEST_F(CliTest, TruncatedVideoIsReported) {
  std::string fap = one_frame_fap();
  const std::string mask = fap.substr(fap.find('\n') + 1, 136);
  fap.replace(fap.find(" 1\n"), 3, " 30\n");
  for (int i = 1; i < 30; ++i)
    fap += mask + std::to_string(i) + " " + std::to_string(20 * i) + "\n";
  const auto video = dir_ / "v.avi";
  ASSERT_EQ(run_fapkit("play --fap " + write("a.fap", fap).string() + " --size 320x240 -o " +
                       video.string())
                .exit_code,
            0);
  const std::string bytes = read_file(video);
  const auto cut = write("cut.avi", bytes.substr(0, bytes.size() * 2 / 3));
  const auto clicks =
      write("clicks.json", R"({"3.5": [180, 100], "3.6": [140, 100], "2.1": [160, 170]})");
  const auto fitted = dir_ / "f.json";
  auto r = run_fapkit("fit --image " + video.string() + " --points " + clicks.string() + " -o " +
                      fitted.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_fapkit("track --video " + video.string() + " --init " + fitted.string() + " -o " +
                 (dir_ / "t.json").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("truncated"), std::string::npos) << r.output;
  r = run_fapkit("track --video " + cut.string() + " --init " + fitted.string() + " -o " +
                 (dir_ / "t.json").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("track: warning: " + cut.string() + ": ended after "), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(" of the 30 frames its header declares (truncated?)"), std::string::npos)
      << r.output;
}

// Every limit has an option on any verb, before or after the verb's name; the message
// names the option, and raising the limit lets the same input through.
TEST_F(CliTest, LimitsHaveOptionsThatRaiseThem) {
  std::string three = one_frame_fap();
  three.replace(three.find(" 1\n"), 3, " 3\n");
  const std::string mask = three.substr(three.find('\n') + 1, 136);
  three += mask + "1 10\n" + mask + "2 20\n";
  const auto f = write("three.fap", three);
  auto r = run_fapkit("--max-frames 2 info " + f.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(f.string() +
                          ":7: too many frames (3; the limit is 2, raise it with --max-frames)"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(run_fapkit("info " + f.string() + " --max-frames 3").exit_code, 0);

  r = run_fapkit("info " + f.string() + " --max-file-size 100");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("file too large"), std::string::npos) << r.output;
  EXPECT_EQ(run_fapkit("info " + f.string() + " --max-file-size 1KiB").exit_code, 0);

  const auto model = dir_ / "m.json";
  ASSERT_EQ(run_fapkit("model export --model builtin " + model.string()).exit_code, 0);
  r = run_fapkit("model info --model " + model.string() + " --max-vertices 100");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(model.string() + ": too many vertices (143; the limit is 100"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(run_fapkit("model info --model " + model.string() + " --max-vertices 143").exit_code,
            0);
  EXPECT_EQ(run_fapkit("model info --model builtin --max-vertices 100").exit_code, 0)
      << "fapkit's own model";

  // 33 bytes claiming 100000x100000 pixels: refused from the header, nothing decoded.
  std::string png = "\x89PNG\r\n\x1a\n";
  png += std::string("\0\0\0\x0dIHDR\0\x01\x86\xa0\0\x01\x86\xa0\x08\x02\0\0\0\0\0\0\0", 25);
  const auto big = write("big.png", png);
  const auto clicks = write("clicks.json", R"({"2.1": [100, 100]})");
  r = run_fapkit("fit --image " + big.string() + " --points " + clicks.string() + " -o " +
                 (dir_ / "f.json").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(big.string() + ": image too large (100000x100000"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("--max-image-size"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "f.json"));

  r = run_fapkit("--max-frames 0 info " + f.string());
  EXPECT_EQ(r.exit_code, 2) << "a limit must be positive: " << r.output;
}

}  // namespace
}  // namespace fapkit
