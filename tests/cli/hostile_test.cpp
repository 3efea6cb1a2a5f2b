// Hostile input through the real binary, one case per way a file or an option can be
// wrong (issue #28's list): each must end with exit 2 (bad input) and one line
// "fapkit <verb>: error: <file>: …" that names the file or option at fault, echo no
// terminal escape, and leave nothing behind — no new file, no changed input.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fapkit/face/model_io.h"
#include "fapkit/player/image_io.h"
#include "run_cli.h"
#include "shared_data.h"
#include "truth_landmarks.h"

namespace fapkit {
namespace {

namespace fs = std::filesystem;

// `args` run in `dir`. A run blocked on a FIFO (before the fix, `landmarks --video fifo`
// waited for ever) is cut after 120 s and fails.
test::CliResult run_in(const fs::path& dir, const std::string& args) {
  return test::run_fapkit(args, dir.string(), 120);
}

void put(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every file under `dir` with its size and content hash: what a run may not change.
std::map<std::string, std::size_t> snapshot(const fs::path& dir) {
  std::map<std::string, std::size_t> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = fs::relative(e.path(), dir).string();
    out[name] = e.is_regular_file() ? std::hash<std::string>{}(slurp(e.path())) : 0;
  }
  return out;
}

nlohmann::json json_of(const fs::path& p) { return nlohmann::json::parse(slurp(p)); }
void put_json(const fs::path& p, const nlohmann::json& j) { put(p, j.dump()); }

// A real PNG of w × h grey pixels.
std::string png(int w, int h) {
  const std::vector<unsigned char> b = encode_png(cv::Mat(h, w, CV_8UC3, cv::Scalar::all(128)));
  return {b.begin(), b.end()};
}

// Only a PNG's signature and header, claiming w × h: what a reader must refuse unread.
std::string png_header(std::uint32_t w, std::uint32_t h) {
  auto be = [](std::string& s, std::uint32_t v) {
    for (int k = 24; k >= 0; k -= 8) s += static_cast<char>((v >> k) & 255);
  };
  std::string s = "\x89PNG\r\n\x1a\n";
  be(s, 13);
  s += "IHDR";
  be(s, w);
  be(s, h);
  s += std::string("\x08\x02\x00\x00\x00", 5);
  be(s, 0);
  return s;
}

// The inputs every case starts from, made once: frames of the built-in head playing the
// sample smile, a fitted face on the first, clicks, a 68-point landmark CSV of the head's
// true points, an OpenFace CSV, a track, AU rows, a short video.
class Hostile : public ::testing::Test {
 protected:
  // One per process: ctest runs each case in a process of its own, two at a time.
  static fs::path base() {
    return fs::temp_directory_path() / ("fapkit_hostile_base_" + std::to_string(::getpid()));
  }
  // A fatal failure in SetUpTestSuite would mark every case skipped, not failed: the
  // inputs are made here, and each case fails on what went wrong.
  static std::string make_inputs() {
    const fs::path b = base();
    fs::remove_all(b);
    fs::create_directories(b);
    fs::copy_file(test::source_dir() / "samples/fap/smile.fap", b / "smile.fap");
    auto ok = [&](const std::string& args) {
      const test::CliResult r = run_in(b, args);
      return r.exit_code == 0 ? std::string()
                              : "making the inputs, `fapkit " + args + "`: " + r.output;
    };
    if (auto e = ok("play --fap smile.fap --size 320x240 --no-antialias -o frames"); !e.empty())
      return e;
    fs::copy_file(b / "frames/frame_00000.png", b / "photo.png");
    put(b / "clicks.json",
        R"({"3.5": [190, 100], "3.6": [130, 100], "9.15": [160, 135], "2.1": [160, 200]})");
    if (auto e = ok("fit --image photo.png --points clicks.json -o fitted.json"); !e.empty())
      return e;
    const FaceModel& m = builtin_face();
    const Landmarks68 l = test::truth_landmarks(test::frontal_pixels(m, 50), m);
    std::string lm = "frame", of = "frame, face_id, timestamp, confidence, success";
    for (int i = 0; i < 68; ++i) lm += ",x" + std::to_string(i) + ",y" + std::to_string(i);
    for (int i = 0; i < 68; ++i) of += ", x_" + std::to_string(i);
    for (int i = 0; i < 68; ++i) of += ", y_" + std::to_string(i);
    of += ", pose_Rx, pose_Ry, pose_Rz\n";
    lm += "\n";
    for (int f = 0; f < 4; ++f) {
      lm += std::to_string(f);
      std::string xs, ys;
      for (const Eigen::Vector2d& p : l) {
        lm += "," + std::to_string(p.x()) + "," + std::to_string(p.y());
        xs += ", " + std::to_string(p.x());
        ys += ", " + std::to_string(p.y());
      }
      lm += "\n";
      of += std::to_string(f + 1) + ", 0, " + std::to_string(f * 0.04) + ", 0.98, 1" + xs + ys +
            ", 0.01, 0.02, 0\n";
    }
    put(b / "lm.csv", lm);
    put(b / "of.csv", of);
    if (auto e = ok("import --landmarks lm.csv -o track.json"); !e.empty()) return e;
    put(b / "au.csv", "frame,timestamp,AU01_r,AU12_r\n1,0,1,2\n2,0.04,2,3\n3,0.08,0,1\n");
    return ok("play --fap smile.fap --size 160x120 -o v.avi");
  }
  static void SetUpTestSuite() { setup_error() = make_inputs(); }
  static std::string& setup_error() {
    static std::string e;
    return e;
  }
  static void TearDownTestSuite() { fs::remove_all(base()); }
  static std::string frames() { return (base() / "frames").string(); }

  void SetUp() override {
    ASSERT_EQ(setup_error(), "");
    dir_ = fs::temp_directory_path() /
           ("fapkit_hostile_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    for (const char* f : {"smile.fap", "photo.png", "clicks.json", "fitted.json", "lm.csv",
                          "of.csv", "track.json", "au.csv", "v.avi"})
      fs::copy_file(base() / f, dir_ / f);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs `args` in the case's folder and checks the promise: exit 2, one error line
  // naming `names` (a file or option) and saying `says`, no escape, nothing changed.
  void refused(const std::string& args, const std::string& names, const std::string& says) {
    const auto before = snapshot(dir_);
    const test::CliResult r = run_in(dir_, args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    const std::size_t at = r.output.find(": error: ");
    ASSERT_NE(at, std::string::npos) << args << "\n" << r.output;
    const std::string line = r.output.substr(at + 9, r.output.find('\n', at) - at - 9);
    EXPECT_EQ(line.rfind(names, 0), 0u) << "the error names '" << names << "' first: " << line;
    EXPECT_NE(line.find(says), std::string::npos) << line;
    EXPECT_EQ(r.output.find('\x1b'), std::string::npos) << "a raw escape reached the terminal";
    EXPECT_EQ(r.output.find("OpenCV("), std::string::npos) << "library text: " << line;
    EXPECT_LE(line.size(), 2100u);
    EXPECT_EQ(snapshot(dir_), before) << args << ": the failed run changed or left files";
  }
  fs::path dir_;
};

std::string replace_frame_cell(const std::string& csv, int row, const std::string& value) {
  std::istringstream in(csv);
  std::string line, out;
  for (int i = 0; std::getline(in, line); ++i) {
    if (i == row) line = value + line.substr(line.find(','));
    out += line + "\n";
  }
  return out;
}

// --- path traversal and overwritten inputs -------------------------------------------

TEST_F(Hostile, OutputsThatAreInputsAreRefused) {
  refused("import --landmarks lm.csv -o lm.csv", "lm.csv", "would overwrite lm.csv");
  refused("import --openface of.csv -o ./of.csv", "./of.csv", "would overwrite of.csv");
  refused("convert --from-au au.csv au.csv", "au.csv", "would overwrite");
  refused("convert smile.fap ./smile.fap", "./smile.fap", "would overwrite");
  refused("import --landmarks lm.csv --fitted o.json -o o.json", "o.json",
          "--fitted would overwrite");
  refused("encode --track track.json -o track.json", "track.json", "would overwrite");
  // Caught by the output plan, which knows what the run read: the photo as --overlay.
  refused("fit --image photo.png --points clicks.json --overlay ./photo.png -o f.json",
          "./photo.png", "would overwrite an input of this run");
  const test::CliResult r =
      run_in(dir_, "fit --image photo.png --points clicks.json --overlay ./photo.png -o f.json");
  EXPECT_EQ(r.output.find("fitted "), std::string::npos) << "no success reported: " << r.output;
}

TEST_F(Hostile, ConvertIntoTheInputsFolderKeepsTheInputs) {
  fs::create_directories(dir_ / "d");
  fs::copy_file(dir_ / "smile.fap", dir_ / "d/x.fap");
  ASSERT_EQ(run_in(dir_, "convert d/x.fap d/x.csv").exit_code, 0);
  refused("convert d/x.fap -o d", "d/x.fap", "would overwrite");
  refused("convert --arkit d -o d --to csv", "d/x.csv", "would overwrite");
}

// --- costs: crashes, hangs and blow-ups -------------------------------------------------

TEST_F(Hostile, FrameNumbersThatWouldCrashOrExplodeAreRefusedAtOnce) {
  const std::string lm = slurp(dir_ / "lm.csv");
  std::string rows = lm.substr(0, lm.find('\n') + 1);
  const std::string row1 =
      lm.substr(lm.find('\n') + 1, lm.find('\n', lm.find('\n') + 1) - lm.find('\n'));
  put(dir_ / "int64.csv", rows + "-9223372036854775808" + row1.substr(row1.find(',')) +
                              "9223372036854775807" + row1.substr(row1.find(',')));
  refused("import --landmarks int64.csv -o t.json", "int64.csv:2", "whole number within ±2^53");
  put(dir_ / "far.csv",
      rows + "0" + row1.substr(row1.find(',')) + "200000" + row1.substr(row1.find(',')));
  refused("import --landmarks far.csv -o t.json", "far.csv", "frames to interpolate");
  put(dir_ / "huge.csv", replace_frame_cell(lm, 1, std::string(1 << 20, '9')));
  refused("import --landmarks huge.csv -o t.json", "huge.csv:2", "expected a number");
}

TEST_F(Hostile, FifosAndDevicesAreRefusedWithoutBlocking) {
  ASSERT_EQ(::mkfifo((dir_ / "ff.fap").c_str(), 0600), 0);
  refused("info ff.fap", "ff.fap", "not a regular file");
  refused("convert --from-au ff.fap o.fap", "ff.fap", "not a regular file");
  refused("import --landmarks ff.fap -o t.json", "ff.fap", "not a regular file");
  refused("landmarks --video ff.fap -o l.json", "ff.fap", "not a regular file");
}

TEST_F(Hostile, HugeImagesAreRefusedFromTheirHeader) {
  put(dir_ / "big.png", png_header(16384, 16384));
  refused("fit --image big.png --auto -o f.json", "big.png", "--max-image-pixels");
  put(dir_ / "lie.png", png_header(100000, 100000));
  refused("export --texture lie.png -o o.glb", "lie.png", "--max-image-size");
  put(dir_ / "cut.png", slurp(dir_ / "photo.png").substr(0, 200));
  refused("export --texture cut.png -o o.glb", "cut.png", "truncated");
  put(dir_ / "wide.png", png(16384, 1));
  refused("fit --image wide.png --auto -o f.json", "wide.png", "too small");
}

// --- never a non-finite number out -------------------------------------------------

TEST_F(Hostile, NumbersThatWouldWriteInfOrNanAreRefused) {
  std::string of = slurp(dir_ / "of.csv");
  of.replace(of.find(", 0.01, 0.02, 0\n"), 6, ", 1e308");
  put(dir_ / "pose.csv", of);
  refused("import --openface pose.csv -o t.json", "pose.csv:2", "within ±π");
  put(dir_ / "a.csv", "frame,timestamp,AU01_r\n1,0,1\n2,1e300,2\n");
  refused("convert --from-au a.csv o.fap", "a.csv:3", "a time in seconds");
  nlohmann::json track = json_of(dir_ / "track.json");
  track["frames"][0]["positions"][0][0] = 1e300;
  put_json(dir_ / "t2.json", track);
  refused("encode --track t2.json -o o.fap", "t2.json", "not a pixel position");
  put(dir_ / "c.json", R"({"2.1": [1e308, 200], "3.5": [190, 100], "3.6": [130, 100]})");
  refused("fit --image photo.png --points c.json -o f.json", "c.json",
          "'2.1' at (1e+308, 200) is outside the 320x240 photo");  // the number as typed
  std::string fap = slurp(dir_ / "smile.fap");
  const std::size_t h = fap.find("\n2.1 ") + 1;
  const std::size_t end = fap.find('\n', h);
  std::string header = fap.substr(h, end - h);
  header.replace(header.rfind(' ', header.rfind(' ') - 1) + 1,
                 header.rfind(' ') - header.rfind(' ', header.rfind(' ') - 1) - 1, "1e-300");
  put(dir_ / "tiny.fap", fap.substr(0, h) + header + fap.substr(end));
  refused("export --fap tiny.fap -o o.glb", "tiny.fap", "frame rate within 0.01");
  ASSERT_EQ(run_in(dir_, "model export --model builtin m.json").exit_code, 0);
  nlohmann::json model = json_of(dir_ / "m.json");
  for (auto& v : model["vertices"]) v = {0, 0, 0};
  put_json(dir_ / "m.json", model);
  refused("export --model m.json -o o.glb", "m.json", "all lie at one point");
}

TEST_F(Hostile, RatesAndSizesOutsideAFacesRangeAreRefused) {
  for (const char* fps : {"0", "-5", "nan", "inf", "1e6"})
    refused("import --landmarks lm.csv -o t.json --fps " + std::string(fps), "--fps",
            "at least 0.01");
  refused("import --landmarks lm.csv -o t.json --image-size 100000x100000", "--image-size",
          "image too large");
  for (const char* fps : {"0", "-1", "nan", "1e-9"})
    refused("play --fap smile.fap -o o --fps " + std::string(fps), "--fps", "at least 0.01");
  // "0x0" once played at the default size and "64x64junk" at 64x64.
  for (const char* size : {"0x0", "64x64junk", "15x64", "64x9000", "64", "x64", "-64x64"})
    refused("play --fap smile.fap -o o --size " + std::string(size), "--size",
            "must be WIDTHxHEIGHT, each 16..8192");
  for (const char* size : {"0x0", "640x480junk", "-640x480"})
    refused("import --landmarks lm.csv -o t.json --image-size " + std::string(size), "--image-size",
            "must be WIDTHxHEIGHT");
}

// --- a failed run leaves nothing -----------------------------------------------------

TEST_F(Hostile, AFailedRunLeavesNothingBehind) {
  refused("fit --image photo.png --points clicks.json --overlay o.txt -o f.json", "o.txt",
          "unknown image format");
  refused("track --video " + frames() + " --init fitted.json --plot p.png -o t.json", "--plot",
          "give both");
  refused("play --fap smile.fap --size 64x64 --contact-sheet nope/cs.png -o v.mp4", "nope/cs.png",
          "does not exist");
  put(dir_ / "manifest.json",
      R"({"format": "fapkit.dataset", "version": 1, "fps": 25, "image_size": [320, 240], )"
      R"("items": [{"id": "a", "person": "p", "expression": "joy", "track": "track.json"}, )"
      R"({"id": "b", "person": "q", "expression": "joy", "track": "nope/track.json"}]})");
  refused("analyze --manifest manifest.json -o out", "nope/track.json", "cannot open");
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// --- messages: escapes, names, library text ------------------------------------------

TEST_F(Hostile, MessagesQuoteWhatTheyEchoAndNameTheFile) {
  put(dir_ / "esc.csv", "frame,timestamp,AU01_r\n1,\x1b[2J,1\n");
  refused("convert --from-au esc.csv o.fap", "esc.csv:2", "\\x1B[2J");
  put(dir_ / "osc.csv", "frame,timestamp,AU01_r\n1,\x1b]0;pwn\x07,1\n");
  refused("convert --from-au osc.csv o.fap", "osc.csv:2", "\\x1B]0;pwn\\x07");
  const std::string lm = slurp(dir_ / "lm.csv");
  put(dir_ / "dup.csv", replace_frame_cell(lm, 2, "0"));
  refused("import --landmarks dup.csv -o t.json", "dup.csv", "frame numbers must increase");
  put(dir_ / "e20.csv", replace_frame_cell(lm, 2, "1e20"));
  refused("import --landmarks e20.csv -o t.json", "e20.csv:3", "whole number");
  std::string coord = lm;
  const std::size_t c = coord.find(',', coord.find('\n') + 1) + 1;
  coord.replace(c, coord.find(',', c) - c, "1e308");
  put(dir_ / "coord.csv", coord);
  refused("import --landmarks coord.csv -o t.json", "coord.csv:2", "a pixel coordinate");
  put(dir_ / "c.json", R"({"999999": [160, 200], "3.5": [190, 100], "3.6": [130, 100]})");
  refused("fit --image photo.png --points c.json -o f.json", "c.json", "vertex 999999");
  put(dir_ / "one.png", png(1, 1));
  refused("fit --image one.png --auto -o f.json", "one.png", "");
  nlohmann::json fitted = json_of(dir_ / "fitted.json");
  fitted["positions"].erase(fitted["positions"].begin() + 10, fitted["positions"].end());
  put_json(dir_ / "few.json", fitted);
  refused("play --fap smile.fap --face few.json -o o", "few.json", "vertices");
  nlohmann::json track = json_of(dir_ / "track.json");
  track["frames"] = nlohmann::json::array();
  put_json(dir_ / "empty.json", track);
  refused("encode --track empty.json -o o.fap", "empty.json", "no frames");
}

TEST_F(Hostile, OptionsOutsideTheirRangeGetOneLineNotLibraryText) {
  refused("track --video " + frames() + " --init fitted.json --method klt --window 0 -o t.json",
          "--window", "at least 3");
  refused(
      "track --video " + frames() + " --init fitted.json --method klt --window 100000 -o t.json",
      "--window", "at most 255");
  refused("track --video " + frames() + " --init fitted.json --method klt --levels -1 -o t.json",
          "--levels", "at least 0");
  refused("track --video " + frames() + " --init fitted.json --compare-landmarks 0 -o t.json",
          "--compare-landmarks", "at least 1");
  refused("track --video " + frames() + " --init fitted.json --anchor --anchor-every -1 -o t.json",
          "--anchor-every", "at least 1");
  const test::CliResult r = run_in(dir_, "--max-frames -1 info smile.fap");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_LT(r.output.size(), 200u) << r.output;
}

// A fitted face whose photo has gone (moved to another machine, deleted) plays and exports
// on the head's own skin, and says so, instead of silently leaving the photo out.
TEST_F(Hostile, AFittedFaceWhosePhotoIsGoneSaysSo) {
  nlohmann::json f = json_of(dir_ / "fitted.json");
  f["image"] = (dir_ / "gone.png").string();
  put_json(dir_ / "moved.json", f);
  const std::string note = "moved.json: its photo " + (dir_ / "gone.png").string() +
                           " is not there: drawn without it (--texture PHOTO gives one)";
  for (const char* args : {"play --fap smile.fap --face moved.json --size 64x64 -o p",
                           "export --face moved.json -o m.glb"}) {
    const test::CliResult r = run_in(dir_, args);
    EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(note), std::string::npos) << args << "\n" << r.output;
  }
  const test::CliResult r =
      run_in(dir_, "play --fap smile.fap --face fitted.json --size 64x64 -o q");
  EXPECT_EQ(r.output.find("is not there"), std::string::npos) << r.output;
}

// A track cloned onto a face fitted with another model: the source is named, with both
// models and what to do.
TEST_F(Hostile, CloneOntoAFaceOfAnotherModelNamesBoth) {
  const fs::path candide = test::shared_dir() / "models/candide3.wfm";
  if (!fs::exists(candide))
    GTEST_SKIP() << candide << " is absent (../shared/models holds Candide-3), so skipped";
  ASSERT_EQ(run_in(dir_, "fit --image photo.png --points clicks.json --model " + candide.string() +
                             " -o candide.json")
                .exit_code,
            0);
  refused("clone --source track.json --face candide.json -o c.json", "track.json",
          "tracked with model 'builtin' (143 nodes), the target is fitted with 'candide3' (113)");
}

// resynth compares the frames both have; a stream of another length than the video (made
// from another take, or cut) is said, with what was compared.
TEST_F(Hostile, ResynthSaysWhenTheStreamAndTheVideoDiffer) {
  fs::create_directories(dir_ / "cut");
  for (const char* f : {"frame_00000.png", "frame_00001.png", "frame_00002.png"})
    fs::copy_file(base() / "frames" / f, dir_ / "cut" / f);
  const std::size_t played =
      std::distance(fs::directory_iterator(base() / "frames"), fs::directory_iterator{});
  test::CliResult r = run_in(dir_, "resynth --video cut --face fitted.json --fap smile.fap");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("resynth: note: the stream has " + std::to_string(played) +
                          " frames (at the video's rate), the video 3: compared the first 3"),
            std::string::npos)
      << r.output;
  r = run_in(dir_, "resynth --video " + frames() + " --face fitted.json --fap smile.fap --every 5");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("note:"), std::string::npos) << r.output;
}

// A photo given to track (one frame) tracks, and says that nothing could move.
TEST_F(Hostile, TrackOfAPhotoSaysItHasOneFrame) {
  const test::CliResult r = run_in(dir_, "track --video photo.png --init fitted.json -o t.json");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("photo.png: one frame only, so nothing moves"), std::string::npos)
      << r.output;
}

TEST_F(Hostile, AFaceOffItsPhotoIsRefusedBeforeOpenCvSeesIt) {
  nlohmann::json f = json_of(dir_ / "fitted.json");
  for (auto& p : f["positions"]) p[0] = p[0].get<double>() + 5000;  // the centre leaves the photo
  put_json(dir_ / "off.json", f);
  refused("track --video " + frames() + " --init off.json -o t.json", "off.json", "lies outside");
}

// Another tool's landmarks given to track: read and checked before any frame is tracked.
TEST_F(Hostile, ALandmarkTrackGivenToTrackIsCheckedFirst) {
  put(dir_ / "bad.csv", "frame,face_id,x_0\n1,0,abc\n");
  refused("track --video " + frames() + " --init fitted.json --landmarks bad.csv -o t.json",
          "bad.csv", "");
  put(dir_ / "none.json", "[]");
  refused("track --video " + frames() + " --init fitted.json --landmarks none.json -o t.json",
          "none.json", "");
  refused("track --video " + frames() +
              " --init fitted.json --method klt --landmarks none.json -o t.json",
          "--landmarks", "model-based");
  // Landmarks found on another video: its size is in the file, and it is not this one's.
  std::string points;
  for (int i = 0; i < 68; ++i) points += (i ? ",[" : "[") + std::to_string(10 + i) + ",20]";
  put(dir_ / "other.json", R"({"format": "fapkit.landmarks", "version": 1, "fps": 25, )"
                           R"("image_size": [123, 45], "frames": [{"frame": 0, "points": [)" +
                               points + "]}]}");
  refused("track --video " + frames() + " --init fitted.json --landmarks other.json -o t.json",
          frames(), "the landmarks were found on a 123x45 one");
}

TEST_F(Hostile, AnExpressionProfileFileIsCheckedBeforeSynthWrites) {
  put(dir_ / "p.json", R"({"format": "fapkit.expressions", "version": 1, "expressions": )"
                       R"({"joy": {"faps": {"12": 99999}}}})");
  refused("synth -o out --persons 1 --expression-profile p.json", "p.json",
          "FAP 12: 99999 is outside a human face's range");
  refused("synth -o out --persons 1 --expression-profile nope.json", "nope.json", "");
  put(dir_ / "q.json", R"({"format": "fapkit.expressions", "version": 1, "expressions": )"
                       R"({"smirk": {"faps": {"12": 300}}}})");
  refused("synth -o out --persons 1 --expression-profile q.json --expressions glee", "",
          "unknown expression 'glee' (expected anger, disgust, fear, joy, sadness, surprise, "
          "smirk)");
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// --- limits ------------------------------------------------------------------------

// A video output whose folder is missing or cannot be written to is the user's to fix:
// named, exit 2, before any frame is drawn (OpenCV only said that its writer failed, and
// the run exited 1). So is a frame folder that cannot be made.
TEST_F(Hostile, AnOutputThatCannotBeWrittenSaysWhy) {
  refused("play --fap smile.fap --size 64x64 -o gone/v.mp4", "gone/v.mp4",
          "the folder gone does not exist");
  EXPECT_FALSE(fs::exists(dir_ / "gone"));
  refused("play --fap smile.fap --size 64x64 -o /proc/v.mp4", "/proc/v.mp4",
          "cannot open for writing");
  refused("play --fap smile.fap --size 64x64 -o photo.png/frames", "photo.png",
          "cannot create the output folder (Not a directory)");
  refused("play --fap smile.fap --size 64x64 -o /proc/frames", "/proc/frames",
          "cannot create the output folder");
}

TEST_F(Hostile, TheFileSizeLimitHoldsForVideosToo) {
  refused("--max-file-size 10000 landmarks --video v.avi -o l.json", "v.avi", "--max-file-size");
}

// A folder's frames are one video: a frame of another size is named, not resized or read
// as a jump of the face. A video without a face writes no landmark file none can read.
TEST_F(Hostile, FramesOfTwoSizesAndVideosWithoutAFaceAreRefused) {
  fs::create_directories(dir_ / "mixed");
  fs::copy_file(dir_ / "photo.png", dir_ / "mixed" / "a.png");
  put(dir_ / "mixed" / "b.png", png(80, 64));
  for (const char* verb :
       {"landmarks --video mixed -o l.json", "track --video mixed --init fitted.json -o t.json"})
    refused(verb, "mixed/b.png", "the frame is 80x64, the folder's first (a.png) 320x240");
  fs::create_directories(dir_ / "blank");
  put(dir_ / "blank" / "a.png", png(64, 64));
  put(dir_ / "blank" / "b.png", png(64, 64));
  refused("landmarks --video blank -o l.json", "blank",
          "dlib found no face in any of the 2 frames");
}

TEST_F(Hostile, ATruncatedVideoIsReportedByLandmarks) {
  const std::string v = slurp(dir_ / "v.avi");
  put(dir_ / "cut.avi", v.substr(0, v.size() / 3));
  const test::CliResult r = run_in(dir_, "landmarks --video cut.avi -o l.json");
  EXPECT_NE(r.output.find("cut.avi: ended after "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(truncated?)"), std::string::npos) << r.output;
}

TEST_F(Hostile, TheGuardModelIsCheckedBeforeTheDemoStarts) {
  ASSERT_EQ(run_in(dir_, "model export --model builtin m.json").exit_code, 0);
  nlohmann::json m = json_of(dir_ / "m.json");
  ASSERT_TRUE(m["fdp"].contains("8.3"));
  m["fdp"].erase("8.3");
  put_json(dir_ / "m.json", m);
  refused("demo --quick --guard-model m.json -o out", "m.json", "no FDP point 8.3");
}

}  // namespace
}  // namespace fapkit
