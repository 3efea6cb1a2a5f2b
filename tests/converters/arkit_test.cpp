// The ARKit table both ways, and blendshape captures in: known answers, the round trip on
// a real Live Link Face take, the readers' timing and repairs, and bad input.
#include "fapkit/converters/arkit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "error_message.h"
#include "fapkit/base/file_io.h"
#include "fapkit/converters/arkit_capture.h"
#include "fapkit/fap/human_range.h"
#include "fapkit/fap/tables.h"
#include "shared_data.h"

namespace fapkit {
namespace {

int index_of(std::string_view name) {
  const int k = arkit_shape_index(name);
  EXPECT_GE(k, 0) << name;
  return k;
}

ArkitWeights weights(std::initializer_list<std::pair<std::string_view, float>> on) {
  ArkitWeights w{};
  for (const auto& [name, v] : on) w[static_cast<std::size_t>(index_of(name))] = v;
  return w;
}

TEST(Arkit, FiftyTwoUniqueShapesInArkitsOrderEachWithinAFacesRange) {
  const auto& s = arkit_shapes();
  ASSERT_EQ(s.size(), 52u);
  std::set<std::string_view> names;
  for (const auto& x : s) {
    names.insert(x.name);
    EXPECT_FALSE(x.terms.empty()) << x.name;
    for (const UnitTerm& t : x.terms)
      EXPECT_TRUE(human_range(t.fap).contains(t.per_unit)) << x.name << " FAP " << t.fap;
  }
  EXPECT_EQ(names.size(), 52u);
  EXPECT_EQ(s.front().name, "eyeBlinkLeft");
  EXPECT_EQ(s[17].name, "jawOpen");
  EXPECT_EQ(s.back().name, "tongueOut");
  EXPECT_EQ(arkit_shape_index("JawOpen"), 17);  // Live Link Face's PascalCase
  EXPECT_EQ(arkit_shape_index("jawopen"), 17);
  EXPECT_EQ(arkit_shape_index("_neutral"), -1);
}

TEST(Arkit, WeightsToFapsKnownAnswers) {
  int bounded = 0;
  const FapFrame f = arkit_faps(
      weights(
          {{"jawOpen", 0.5f}, {"eyeBlinkLeft", 1}, {"mouthSmileLeft", 1}, {"browInnerUp", 0.25f}}),
      &bounded);
  EXPECT_EQ(f.get(3), 500);
  EXPECT_EQ(f.get(19), 1024);
  EXPECT_EQ(f.get(20), 0);
  EXPECT_TRUE(f.has(20));  // every FAP of the table masked
  EXPECT_EQ(f.get(59), 300);
  EXPECT_EQ(f.get(12), 300);
  EXPECT_EQ(f.get(53), 100);
  EXPECT_EQ(f.get(31), 100);
  EXPECT_EQ(f.get(32), 100);
  EXPECT_EQ(bounded, 0);
  // Shapes that add up past a face's range are bounded, and counted.
  const FapFrame past = arkit_faps(
      weights({{"mouthStretchLeft", 1}, {"mouthDimpleLeft", 1}, {"mouthSmileLeft", 1}}), &bounded);
  EXPECT_EQ(past.get(6), human_range(6).hi);  // 250 + 150 + 100 = 500 > 350
  EXPECT_EQ(bounded, 1);
}

TEST(Arkit, FapsToWeightsKnownAnswers) {
  auto w = [](const FapFrame& f, std::string_view name) {
    return arkit_weights(f)[static_cast<std::size_t>(index_of(name))];
  };
  FapFrame f;
  f.set(3, 300);    // open_jaw: 0.3 of jawOpen's 1000
  f.set(19, -200);  // left upper lid raised: half of eyeWide's 400
  f.set(60, -125);
  f.set(13, -125);          // right corner down: half a frown
  f.set(23, 0.4f * 57700);  // left eye 0.4 of the way out
  EXPECT_NEAR(w(f, "jawOpen"), 0.3f, 0.01f);
  EXPECT_NEAR(w(f, "eyeWideLeft"), 0.5f, 0.01f);
  EXPECT_NEAR(w(f, "eyeBlinkLeft"), 0.f, 1e-4f);
  EXPECT_NEAR(w(f, "mouthFrownRight"), 0.5f, 0.01f);
  EXPECT_NEAR(w(f, "mouthFrownLeft"), 0.f, 1e-4f);
  EXPECT_NEAR(w(f, "eyeLookOutLeft"), 0.4f, 0.01f);
  EXPECT_NEAR(w(f, "eyeLookInLeft"), 0.f, 1e-4f);  // the smaller of two that cancel
  EXPECT_NEAR(w(f, "mouthClose"), 0.f, 1e-4f);
  f.set(3, 5000);  // beyond jawOpen at 1: bounded at 1
  EXPECT_FLOAT_EQ(w(f, "jawOpen"), 1.f);
}

// Weights → FAPs → weights comes back: each shape alone, and the mixes of the basic
// expressions. The lip corners are the exception the table documents: nine shapes over
// eight FAPs, so there the FAPs come back, not always the same weights.
TEST(Arkit, WeightsComeBackFromTheirFaps) {
  const std::set<std::string_view> corners = {
      "mouthSmileLeft",   "mouthSmileRight",   "mouthFrownLeft",  "mouthFrownRight",
      "mouthStretchLeft", "mouthStretchRight", "mouthDimpleLeft", "mouthDimpleRight",
      "mouthLeft",        "mouthRight"};
  std::vector<ArkitWeights> cases;
  for (std::size_t k = 0; k < 52; ++k)
    for (float v : {0.3f, 0.8f}) {
      ArkitWeights w{};
      w[k] = v;
      cases.push_back(w);
    }
  cases.push_back(weights({{"mouthSmileLeft", 0.8f},
                           {"mouthSmileRight", 0.8f},
                           {"cheekSquintLeft", 0.5f},
                           {"cheekSquintRight", 0.5f},
                           {"eyeSquintLeft", 0.4f},
                           {"eyeSquintRight", 0.4f}}));  // joy
  cases.push_back(weights({{"browInnerUp", 0.9f},
                           {"browOuterUpLeft", 0.7f},
                           {"browOuterUpRight", 0.7f},
                           {"eyeWideLeft", 0.6f},
                           {"eyeWideRight", 0.6f},
                           {"jawOpen", 0.7f}}));  // surprise
  cases.push_back(weights({{"browDownLeft", 0.8f},
                           {"browDownRight", 0.8f},
                           {"noseSneerLeft", 0.6f},
                           {"noseSneerRight", 0.6f},
                           {"mouthUpperUpLeft", 0.5f},
                           {"mouthUpperUpRight", 0.5f}}));  // disgust
  cases.push_back(weights({{"browInnerUp", 0.6f},
                           {"mouthFrownLeft", 0.7f},
                           {"mouthFrownRight", 0.7f},
                           {"mouthShrugLower", 0.4f}}));  // sadness
  Eigen::VectorXd warm;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const FapFrame faps = arkit_faps(cases[c]);
    const ArkitWeights out = arkit_weights(faps, warm);
    for (std::size_t k = 0; k < 52; ++k)
      if (!corners.count(arkit_shapes()[k].name))
        EXPECT_NEAR(out[k], cases[c][k], 0.03) << "case " << c << " " << arkit_shapes()[k].name;
    const FapFrame again = arkit_faps(out);
    for (int fap = 3; fap <= kNumFaps; ++fap)
      if (faps.has(fap))
        EXPECT_NEAR(again.get(fap), faps.get(fap), std::max(30.0, 0.01 * std::abs(faps.get(fap))))
            << "case " << c << " FAP " << fap;
  }
}

TEST(Arkit, CsvHasAHeaderAndARowPerFrame) {
  FapStream s;
  s.fps = 25;
  s.frames.resize(3);
  s.frames[2].set(3, 600);
  const std::string csv = write_arkit_csv(s);
  EXPECT_EQ(csv.substr(0, csv.find('\n')).find("frame,time_s,eyeBlinkLeft"), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  EXPECT_NE(csv.find("\n2,0.0800,"), std::string::npos);
}

// A Live Link Face take written here: the header's columns in the app's order, one row a
// 60-fps timecode frame apart twice (30 frames/s), head and eye angles.
std::string live_link_header() {
  std::string h = "Timecode,BlendShapeCount";
  for (const ArkitShape& s : arkit_shapes()) {
    std::string n(s.name);
    n[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(n[0])));
    h += "," + n;
  }
  return h +
         ",HeadYaw,HeadPitch,HeadRoll,LeftEyeYaw,LeftEyePitch,LeftEyeRoll,RightEyeYaw,"
         "RightEyePitch,RightEyeRoll\n";
}

std::string live_link_row(const std::string& timecode, const ArkitWeights& w, double yaw,
                          double pitch, double roll, double eye_yaw = 0, double eye_pitch = 0) {
  std::string r = timecode + ",61";
  char buf[128];
  for (float v : w) {
    std::snprintf(buf, sizeof buf, ",%.6f", static_cast<double>(v));
    r += buf;
  }
  std::snprintf(buf, sizeof buf, ",%.6f,%.6f,%.6f", yaw, pitch, roll);
  r += buf;
  std::snprintf(buf, sizeof buf, ",%.6f,%.6f,0,%.6f,%.6f,0\n", eye_yaw, eye_pitch, eye_yaw,
                eye_pitch);
  return r + buf;
}

std::string timecode(int frame60) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "10:00:%02d:%02d.125", frame60 / 60, frame60 % 60);
  return buf;
}

TEST(ArkitCapture, LiveLinkTimingHeadAndEyesWithMpeg4Signs) {
  std::string text = live_link_header();
  for (int i = 0; i < 40; ++i) {
    const double t = i / 39.0;
    text += live_link_row(timecode(2 * i), weights({{"jawOpen", static_cast<float>(t)}}), 0.3 * t,
                          -0.2 * t, 0.1 * t, 0.25 * t, 0.15 * t);
  }
  const ArkitImport im = faps_from_arkit(read_arkit_capture(text, "take.csv"), 0, "take.csv");
  EXPECT_DOUBLE_EQ(im.stream.fps, 30);
  ASSERT_EQ(im.stream.frames.size(), 40u);
  const FapFrame& last = im.stream.frames.back();
  EXPECT_EQ(last.get(3), 1000);
  EXPECT_EQ(last.get(48), -20000);  // HeadPitch −0.2 rad (up): pitch + is down in both
  EXPECT_EQ(last.get(49), -30000);  // HeadYaw +0.3 (to the face's right): FAP 49 + is left
  EXPECT_EQ(last.get(50), 10000);   // HeadRoll
  EXPECT_EQ(last.get(23), -25000);  // LeftEyeYaw +0.25 (to the face's right)
  EXPECT_EQ(last.get(24), -25000);
  EXPECT_EQ(last.get(25), 15000);  // LeftEyePitch + is down in both
  EXPECT_EQ(last.get(26), 15000);
  EXPECT_EQ(im.stream.frames[20].get(49), std::lround(-0.3 * 20 / 39.0 * 1e5));
}

TEST(ArkitCapture, LostRowsAndDroppedOrDuplicatedTimecodesAreRepairedAndReported) {
  std::string text = live_link_header();
  auto row = [&](int f60, float jaw) {
    text += live_link_row(timecode(f60), weights({{"jawOpen", jaw}}), 0, 0, 0);
  };
  row(0, 0);
  row(2, 0.1f);
  row(2, 0.9f);                     // the same timecode again: dropped
  text += timecode(4) + ",0\n";     // the capture lost the face
  text += timecode(6) + ",0,,,\n";  // … and here
  row(8, 0.4f);
  row(12, 0.6f);  // frame 10 missing: filled
  const ArkitImport im = faps_from_arkit(read_arkit_capture(text, "t.csv"), 0, "t.csv");
  ASSERT_EQ(im.stream.frames.size(), 7u);
  const int expect[7] = {0, 100, 200, 300, 400, 500, 600};
  for (int i = 0; i < 7; ++i) EXPECT_EQ(im.stream.frames[i].get(3), expect[i]) << "frame " << i;
  std::string notes;
  for (const std::string& n : im.notes) notes += n + "\n";
  EXPECT_NE(notes.find("2 rows without the face, interpolated (capture frames 2-3)"),
            std::string::npos)
      << notes;
  EXPECT_NE(notes.find("1 row on a time step another row had"), std::string::npos) << notes;
  EXPECT_NE(notes.find("1 time step no row had"), std::string::npos) << notes;
}

TEST(ArkitCapture, MediaPipeJsonAndCsv) {
  // The Tasks API's result per frame, in an array, timed; a frame without a face.
  const std::string names[] = {"_neutral", "jawOpen", "eyeBlinkLeft"};
  auto frame = [&](double ms, double jaw) {
    std::string cats;
    for (const ArkitShape& s : arkit_shapes()) {
      if (s.name == "tongueOut") continue;
      const double v = s.name == "jawOpen" ? jaw : 0.0;
      cats += std::string(cats.empty() ? "" : ",") + "{\"index\":0,\"score\":" + std::to_string(v) +
              ",\"categoryName\":\"" + std::string(s.name) + "\",\"displayName\":\"\"}";
    }
    return "{\"timestampMs\":" + std::to_string(ms) +
           ",\"faceBlendshapes\":[{\"headIndex\":-1,\"headName\":\"\",\"categories\":[{\"index\":0,"
           "\"score\":0.9,\"categoryName\":\"_neutral\"}," +
           cats + "]}]}";
  };
  const std::string json = "[" + frame(0, 0.2) + "," + frame(40, 0.4) +
                           ",{\"timestampMs\":80,\"faceBlendshapes\":[]}," + frame(120, 0.8) + "]";
  const ArkitCapture c = read_arkit_capture(json, "mp.json");
  EXPECT_EQ(c.format, "MediaPipe JSON");
  ASSERT_EQ(c.missing.size(), 1u);
  EXPECT_EQ(c.missing[0], "tongueOut");
  const ArkitImport im = faps_from_arkit(c, 25, "mp.json");
  ASSERT_EQ(im.stream.frames.size(), 4u);
  EXPECT_EQ(im.stream.frames[2].get(3), 600);  // no face at 80 ms: between 400 and 800
  EXPECT_EQ(im.stream.frames[3].get(3), 800);

  std::string csv = "timestamp_ms";
  for (const ArkitShape& s : arkit_shapes()) csv += "," + std::string(s.name);
  csv += "\n";
  for (int i = 0; i < 3; ++i) {
    csv += std::to_string(i * 100);
    for (const ArkitShape& s : arkit_shapes()) csv += s.name == "browInnerUp" ? ",0.5" : ",0";
    csv += "\n";
  }
  const ArkitImport m = faps_from_arkit(read_arkit_capture(csv, "mp.csv"), 10, "mp.csv");
  ASSERT_EQ(m.stream.frames.size(), 3u);
  EXPECT_EQ(m.stream.frames[1].get(31), 200);
}

// MediaPipe's times: a timestamp that is not a number is named, not a library's type error;
// two frames hours apart are no capture's rate (they wrote a .fap at 1.1e-7 fps).
TEST(ArkitCapture, MediaPipeTimesAreChecked) {
  auto frame = [](const std::string& ms) {
    std::string cats;
    for (const ArkitShape& s : arkit_shapes())
      cats += std::string(cats.empty() ? "" : ",") + "{\"categoryName\": \"" + std::string(s.name) +
              "\", \"score\": 0.5}";
    return "{\"timestampMs\": " + ms + ", \"categories\": [" + cats + "]}";
  };
  auto msg = [](const std::string& text) {
    return test::message_of(
        [&] { faps_from_arkit(read_arkit_capture(text, "mp.json"), 0, "mp.json"); });
  };
  EXPECT_EQ(msg("[" + frame("\"100\"") + "]"),
            "mp.json: frame 0: timestampMs: expected milliseconds within 0..1e10, found \"100\"");
  EXPECT_EQ(msg("[" + frame("0") + "," + frame("9e9") + "]"),
            "mp.json: the rows' times step by 9e+06 s: that is no capture's rate (1..10000 "
            "frames/s)");
  EXPECT_EQ(faps_from_arkit(
                read_arkit_capture("[" + frame("0") + "," + frame("40") + "," + frame("2040") + "]",
                                   "mp.json"),
                0, "mp.json")
                .stream.fps,
            25);  // a gap of 2 s does not set the rate
}

TEST(ArkitCapture, BadInputNamesFileLineAndColumn) {
  const std::string h = live_link_header();
  const std::string good = live_link_row(timecode(0), {}, 0, 0, 0);
  auto msg = [](const std::string& text) {
    return test::message_of(
        [&] { faps_from_arkit(read_arkit_capture(text, "x.csv"), 0, "x.csv"); });
  };
  EXPECT_EQ(msg(""), "x.csv: empty file: no header, no rows");
  EXPECT_EQ(msg(h), "x.csv: no rows after the header");
  EXPECT_EQ(msg(h + good + timecode(2) + ",61,0.5\n").rfind("x.csv:3: ", 0), 0u);  // ragged
  std::string nan = good;
  nan.replace(nan.find(",0.000000"), 9, ",nan");
  EXPECT_EQ(msg(h + good + nan),
            "x.csv:3: column 3 'EyeBlinkLeft': expected a number, found 'nan'");
  std::string word = good;
  word.replace(word.find(",0.000000"), 9, ",high");
  EXPECT_EQ(msg(h + word), "x.csv:2: column 3 'EyeBlinkLeft': expected a number, found 'high'");
  std::string missing = h;
  missing.replace(missing.find(",JawOpen"), 8, "");
  EXPECT_EQ(msg(missing + good), "x.csv:1: no column for the blendshape 'jawOpen'");
  EXPECT_EQ(
      msg(h + live_link_row(timecode(4), {}, 0, 0, 0) + live_link_row(timecode(2), {}, 0, 0, 0))
          .rfind("x.csv:3: the time goes back", 0),
      0u);
  EXPECT_EQ(msg(h + "10:00:00,61\n"),
            "x.csv:2: column 1 'Timecode': expected a timecode hh:mm:ss:ff.fff, found '10:00:00'");
  EXPECT_EQ(msg("a,b\n1,2\n").rfind("x.csv:1: not a blendshape capture", 0), 0u);
  EXPECT_EQ(msg("{\"people\": [[{\"name\": \"jawOpen\", \"score\": \"high\"}]]}"),
            "x.csv: frame 0: expected {\"categoryName\": name, \"score\": number}");
}

// Without its eye angles (as MediaPipe's results come), the take's gaze goes through the
// eyeLook weights and comes back whole.
TEST(ArkitCapture, RealTakeWithoutEyeAnglesKeepsItsGaze) {
  const auto path = test::shared_dir() / "samples/arkit/livelinkface_rom.csv";
  FAPKIT_REQUIRE_SHARED(path);
  ArkitCapture c = read_arkit_capture(read_file(path), path.string());
  for (ArkitSample& s : c.samples) s.eyes.reset();
  const ArkitImport im = faps_from_arkit(c, 0, path.string());
  Eigen::VectorXd warm;
  const double start = c.samples.front().time_s;
  double worst = 0;
  for (const ArkitSample& s : c.samples) {
    const auto n = static_cast<std::size_t>(std::llround((s.time_s - start) * 30));
    const ArkitWeights back = arkit_weights(im.stream.frames[n], warm);
    for (const char* name :
         {"eyeLookInLeft", "eyeLookOutLeft", "eyeLookUpLeft", "eyeLookDownLeft", "eyeLookInRight",
          "eyeLookOutRight", "eyeLookUpRight", "eyeLookDownRight"}) {
      const auto k = static_cast<std::size_t>(arkit_shape_index(name));
      worst = std::max(worst, static_cast<double>(std::abs(back[k] - s.weights[k])));
    }
  }
  EXPECT_LT(worst, 0.05);  // every row (the duplicated one included), not only on average
}

// A take stopped and started again: of its two steps, one a take's (2 frames at 60) and
// one a gap of 90, the rate is the take's. The upper median made it 60/90 fps.
TEST(ArkitCapture, AGapDoesNotSetTheRate) {
  const std::string text = live_link_header() + live_link_row(timecode(56), weights({}), 0, 0, 0) +
                           live_link_row(timecode(58), weights({}), 0, 0, 0) +
                           live_link_row(timecode(148), weights({}), 0, 0, 0);
  const ArkitCapture c = read_arkit_capture(text, "gap.csv");
  EXPECT_DOUBLE_EQ(c.fps, 30);
  EXPECT_EQ(faps_from_arkit(c, 0, "gap.csv").stream.frames.size(), 47u);  // the gap filled
}

// The real Live Link Face take: every row read, the timecodes' own repairs reported, the
// eye angles carried, and the round trip ARKit → FAP → ARKit close for every shape.
TEST(ArkitCapture, RealLiveLinkTakeRoundTrip) {
  const auto path = test::shared_dir() / "samples/arkit/livelinkface_rom.csv";
  FAPKIT_REQUIRE_SHARED(path);
  const ArkitCapture c = read_arkit_capture(read_file(path), path.string());
  ASSERT_EQ(c.samples.size(), 4030u);
  EXPECT_DOUBLE_EQ(c.fps, 30);
  const ArkitImport im = faps_from_arkit(c, 0, path.string());
  ASSERT_EQ(im.stream.frames.size(), 4032u);  // 4030 rows, 1 duplicated, 3 steps filled
  // Eye angles: FAPs 23–26 are the take's angles (MPEG-4 signs), to 1e-5 rad.
  const double start = c.samples.front().time_s;
  std::vector<std::vector<double>> in(52), out(52);
  Eigen::VectorXd warm;
  std::vector<ArkitWeights> back;
  for (const FapFrame& f : im.stream.frames) back.push_back(arkit_weights(f, warm));
  std::set<std::size_t> seen;
  for (const ArkitSample& s : c.samples) {
    const auto n = static_cast<std::size_t>(std::llround((s.time_s - start) * 30));
    ASSERT_LT(n, im.stream.frames.size());
    if (!seen.insert(n).second) continue;  // the duplicated timecode's second row: dropped
    const FapFrame& f = im.stream.frames[n];
    for (int i = 0; i < 4; ++i) {
      const double angle = (*s.eyes)(i)*1e5;
      EXPECT_LE(std::abs(f.get(23 + i) - angle), std::max(1.0, 0.02 * std::abs(angle)))
          << "line " << s.line << " FAP " << 23 + i;
    }
    for (std::size_t k = 0; k < 52; ++k) {
      in[k].push_back(s.weights[k]);
      out[k].push_back(back[n][k]);
    }
  }
  // The take's eye angles sit 0.065 rad outwards of where its eyeLook weights put them
  // (the fit of angle on weights has that intercept): from the angles, the eye that looks
  // in most of the take comes back 0.07 less in. Those two shapes are held to 0.08.
  const std::set<std::string_view> offset = {"eyeLookInLeft", "eyeLookOutRight"};
  for (std::size_t k = 0; k < 52; ++k) {
    const auto& a = in[k];
    const auto& b = out[k];
    const double na = static_cast<double>(a.size());
    double ma = 0, mb = 0, mad = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      ma += a[i] / na, mb += b[i] / na, mad += std::abs(a[i] - b[i]) / na;
    double sab = 0, saa = 0, sbb = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      sab += (a[i] - ma) * (b[i] - mb), saa += (a[i] - ma) * (a[i] - ma),
          sbb += (b[i] - mb) * (b[i] - mb);
    const double corr = sab / std::sqrt(saa * sbb);
    const std::string_view name = arkit_shapes()[k].name;
    EXPECT_GE(corr, 0.95) << name;
    EXPECT_LE(mad, offset.count(name) ? 0.08 : 0.05) << name;
  }
}

}  // namespace
}  // namespace fapkit
