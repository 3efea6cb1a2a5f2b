#include "fapkit/face/model_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <map>

#include "error_message.h"
#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"
#include "scoped_limits.h"
#include "shared_data.h"

namespace fapkit {
namespace {

using test::message_of;

const std::filesystem::path kCandide = test::shared_dir() / "models" / "candide3.wfm";
const std::filesystem::path kCandideMap = test::shared_dir() / "models" / "candide3_fdp.tsv";

double projected_area(const Vertices& v, const Triangle& t) {
  const Eigen::Vector2d a = v.row(t[0]).head<2>(), b = v.row(t[1]).head<2>(),
                        c = v.row(t[2]).head<2>();
  const Eigen::Vector2d ab = b - a, ac = c - a;
  return 0.5 * (ab.x() * ac.y() - ab.y() * ac.x());
}

TEST(BuiltinFace, HasEveryFrontalFdpPoint) {
  const FaceModel& m = builtin_face();
  for (const FdpInfo& p : fdp_table()) {
    const bool frontal = p.group == 2 || p.group == 3 || p.group == 4 || p.group == 5 ||
                         p.group == 8 || (p.group == 9 && (p.index < 8 || p.index > 11)) ||
                         (p.group == 11 && p.index <= 3);
    if (frontal) EXPECT_TRUE(m.fdp_position(p.name).has_value()) << p.name;
  }
  EXPECT_GE(m.vertex_count(), 100);
  EXPECT_LE(m.vertex_count(), 250);
}

TEST(BuiltinFace, InnerLipsAreSeparateVerticesThatMeetAtRest) {
  const FaceModel& m = builtin_face();
  EXPECT_NE(m.fdp.at("2.2")[0], m.fdp.at("2.3")[0]);
  EXPECT_NEAR((*m.fdp_position("2.2") - *m.fdp_position("2.3")).norm(), 0, 1e-9);
  EXPECT_EQ(m.mouth_loop.size(), 8u);
}

TEST(BuiltinFace, TrianglesAreConsistentlyWoundAndTheMeshIsManifold) {
  const FaceModel& m = builtin_face();
  for (const Triangle& t : m.triangles) EXPECT_GT(projected_area(m.vertices, t), 0);
  std::map<std::pair<int, int>, int> directed;
  for (const Triangle& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  int boundary = 0;
  for (const auto& [e, n] : directed) {
    EXPECT_EQ(n, 1) << "directed edge used twice: winding or manifoldness broken";
    if (!directed.count({e.second, e.first})) ++boundary;
  }
  // The boundary is the face outline plus the mouth opening, nothing else.
  EXPECT_EQ(static_cast<std::size_t>(boundary), 28u + m.mouth_loop.size());
}

TEST(BuiltinFace, FapuInEyeDistanceUnits) {
  const Fapu f = builtin_face().fapu();
  EXPECT_NEAR(f.es0, 1.0, 1e-9);
  EXPECT_NEAR(f.mw0, 0.80, 0.02);  // DESIGN.md: mean real faces
  EXPECT_NEAR(f.ens0, 0.72, 0.02);
  EXPECT_NEAR(f.mns0, 0.34, 0.03);
}

TEST(FaceJson, RoundTrips) {
  const FaceModel& m = builtin_face();
  const FaceModel back = read_face_json(write_face_json(m));
  EXPECT_TRUE(back.vertices.isApprox(m.vertices));
  EXPECT_EQ(back.triangles, m.triangles);
  EXPECT_EQ(back.fdp, m.fdp);
  EXPECT_EQ(back.mouth_loop, m.mouth_loop);
  EXPECT_EQ(back.anchors, m.anchors);
  EXPECT_EQ(back.has_animation_units, m.has_animation_units);
  ASSERT_EQ(back.drives.size(), m.drives.size());
  for (const auto& [fap, ds] : m.drives)
    for (std::size_t i = 0; i < ds.size(); ++i) {
      EXPECT_EQ(back.drives.at(fap)[i].vertex, ds[i].vertex);
      EXPECT_TRUE(back.drives.at(fap)[i].per_unit.isApprox(ds[i].per_unit));
    }
}

TEST(FaceJson, BadInputNamesTheProblem) {
  auto message = [](const std::string& text) {
    try {
      read_face_json(text, "m.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("{"),
            "m.json:1: not valid JSON: syntax error while parsing object key - unexpected end of "
            "input; expected string literal");
  // The line of the fault, in a file of several.
  EXPECT_EQ(message("{\n  \"format\": \"fapkit.face\",\n  \"name\" \"x\"\n}"),
            "m.json:3: not valid JSON: syntax error while parsing object separator - unexpected "
            "string literal; expected ':'");
  EXPECT_EQ(message(R"({"format": 1e400})"),
            "m.json: not valid JSON: number overflow parsing '1e400'");
  EXPECT_EQ(message(R"({"format":"x"})"),
            "m.json: expected a JSON object with \"format\": \"fapkit.face\"");
  EXPECT_EQ(
      message(R"({"format":"fapkit.face","version":1,"vertices":[[0,0,0]],"triangles":[[0,0,5]]})"),
      "m.json: triangle 0 refers to vertex 5, outside 0..0");
  EXPECT_EQ(
      message(
          R"({"format":"fapkit.face","version":1,"vertices":[[0,0,0],[1,0,0]],"triangles":[[1,0,1]]})"),
      "m.json: triangle 0 uses vertex 1 twice: a triangle needs three different vertices");
  EXPECT_EQ(
      message(
          R"({"format":"fapkit.face","version":1,"vertices":[[0,0,0]],"triangles":[],"fdp":{"99.1":[0]}})"),
      "m.json: unknown FDP point '99.1'");
  // Indices and numbers are read whole and finite, not cast: a triangle [0, 1, 2.5] was
  // [0, 1, 2] and 1e30 a float-to-int overflow.
  const std::string three =
      R"({"format":"fapkit.face","version":1,"vertices":[[0,0,0],[1,0,0],[0,1,0]],)";
  EXPECT_EQ(message(three + R"("triangles":[[0,1,2.5]]})"),
            "m.json: triangle: expected a whole number within ±2^53, found 2.5");
  EXPECT_EQ(message(three + R"("triangles":[[0,1,1e30]]})"),
            "m.json: triangle: expected a whole number within ±2^53, found 1e+30");
  EXPECT_EQ(message(three + R"("triangles":[[0,1,4294967298]]})"),
            "m.json: triangle: expected an index 0..2147483647, found 4294967298");
  EXPECT_EQ(message(three + R"("triangles":[[0,1,2]],"fdp":{"2.1":["0"]}})"),
            "m.json: fdp 2.1: expected a whole number within ±2^53, found \"0\"");
  EXPECT_EQ(message(three + R"("triangles":[[0,1,2]],"drivers":{"3":[[0,1e300]]}})"),
            "m.json: driver: expected a finite number, found 1e+300");
  EXPECT_EQ(message(three + R"("triangles":[[0,1,2]],"anchors":[-1]})"),
            "m.json: anchors: expected an index 0..2147483647, found -1");
}

// scripts/fuzz.sh's head target: the built-in model with its triangle 90 made [0, 0, 73]
// loaded, and building its head read a vertex -1 (the butterfly step's "vertex opposite
// the edge" of a triangle that has none). Such a model is refused as it loads.
TEST(FaceJson, AFuzzedModelWithARepeatedVertexIsRefused) {
  const auto file =
      test::source_dir() / "tests" / "face" / "regressions" / "head-repeated-vertex.json";
  try {
    load_face_model(file.string());
    ADD_FAILURE() << "loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("triangle 90 uses vertex 0 twice"), std::string::npos)
        << e.what();
  }
}

TEST(Candide3, LoadsWithItsQuirks) {
  FAPKIT_REQUIRE_SHARED(kCandide);
  const FaceModel m = load_face_model(kCandide.string());
  EXPECT_EQ(m.vertex_count(), 113);
  EXPECT_EQ(m.triangles.size(), 184u);
  EXPECT_TRUE(m.has_animation_units);
  // Winding re-oriented: every triangle faces the viewer.
  for (const Triangle& t : m.triangles) EXPECT_GE(projected_area(m.vertices, t), 0);
  // FAP 18 depress_chin is negated to MPEG-4's "up".
  ASSERT_TRUE(m.drives.count(18));
  EXPECT_GT(m.drives.at(18)[0].per_unit.y(), 0);
  // Closed-lip vertices coincide but stay separate.
  EXPECT_NE(m.fdp.at("2.2")[0], m.fdp.at("2.3")[0]);
  EXPECT_EQ(m.fdp.at("3.5").size(), 4u);
  EXPECT_EQ(m.mouth_loop.size(), 8u);
}

// Candide-3 lists no eye openings. Each is the outline of the triangles round its iris: 8
// vertices, the corners, the lid centres and the lids' quarter points, which FAPs 19–22
// move at 0.75 of the centres. The 4 FDP points alone make a diamond that leaves the
// quarter points out: its upper edges run under them, and the player drew the strip
// between as skin over the eye, a slit with the iris cut off.
TEST(Candide3, EyeOpeningsAreTheOutlinesRoundTheIrises) {
  FAPKIT_REQUIRE_SHARED(kCandide);
  const FaceModel m = load_face_model(kCandide.string());
  ASSERT_EQ(m.eye_loops.size(), 2u);
  EXPECT_EQ(m.eye_loops[0], (std::vector<int>{23, 107, 22, 99, 20, 97, 21, 105}));
  EXPECT_EQ(m.eye_loops[1], (std::vector<int>{53, 100, 55, 108, 56, 106, 54, 98}));
  // Every vertex a lid FAP moves is on its eye's opening.
  for (const auto& [fap, eye] : {std::pair{19, 0}, {21, 0}, {20, 1}, {22, 1}}) {
    const std::vector<int>& loop = m.eye_loops[static_cast<std::size_t>(eye)];
    for (const FapDrive& d : m.drives_for(fap))
      EXPECT_NE(std::find(loop.begin(), loop.end(), d.vertex), loop.end())
          << "FAP " << fap << " moves vertex " << d.vertex << ", not on the opening";
  }
}

TEST(Candide3, FapuMatchTheKnownValues) {
  FAPKIT_REQUIRE_SHARED(kCandide);
  const Fapu f = load_face_model(kCandide.string()).fapu();
  EXPECT_NEAR(f.mw0, 0.492, 0.00492);
  EXPECT_NEAR(f.mns0, 0.196, 0.00196);
  EXPECT_NEAR(f.ens0, 0.4225, 0.004225);
  EXPECT_NEAR(f.es0, 0.613, 0.00613);
  EXPECT_NEAR(f.irisd0, 0.085, 0.00085);
}

TEST(Candide3, TruncatedOrBrokenFilesNameTheLine) {
  FAPKIT_REQUIRE_SHARED(kCandide);
  const std::string wfm = read_file(kCandide), map = read_file(kCandideMap);
  auto message = [&](const std::string& text) {
    return message_of([&] { read_candide(text, map, "c.wfm", "c.tsv"); });
  };
  EXPECT_EQ(message(wfm.substr(0, wfm.find("# FACE LIST"))),
            "c.wfm:153: expected the '# FACE LIST:' section");
  std::string bad = wfm;
  bad.replace(bad.find("0.174000"), 8, "0.17x000");
  EXPECT_EQ(message(bad), "c.wfm:41: expected a vertex 'x y z'");
  EXPECT_EQ(message(""), "c.wfm: expected the '# VERTEX LIST:' section first");
}

// A count the rest of the file cannot hold fails at once, before allocating for it;
// a count over the vertex limit names the option that raises it.
TEST(Candide3, DeclaredCountsCostNothingBeyondTheFile) {
  const std::string map = "fdp\tcandide3_vertex\n2.1\t0\n";
  auto message = [&](const std::string& text) {
    return message_of([&] { read_candide(text, map, "c.wfm", "c.tsv"); });
  };
  EXPECT_EQ(message("# VERTEX LIST:\n900000\n0 0 0\n"),
            "c.wfm:2: file ends inside the vertex list");
  EXPECT_EQ(
      message("# VERTEX LIST:\n99999999\n"),
      "c.wfm:2: too many vertices (99999999; the limit is 1000000, raise it with --max-vertices)");
  EXPECT_EQ(message("# VERTEX LIST:\n1\n0 0 0\n# FACE LIST:\n0\n"), "no error");
  Limits l;
  l.vertices = 1;
  const test::ScopedLimits scoped(l);
  EXPECT_EQ(message("# VERTEX LIST:\n2\n0 0 0\n1 0 0\n# FACE LIST:\n0\n"),
            "c.wfm:2: too many vertices (2; the limit is 1, raise it with --max-vertices)");
  EXPECT_NE(std::string(message_of([] {
              read_face_json(write_face_json(builtin_face()), "m.json");
            })).find("too many vertices (143; the limit is 1"),
            std::string::npos);
}

// A broken .wfm without its FDP map beside it is reported as the .wfm, not as the map.
TEST(LoadFaceModel, ABrokenWfmIsReportedBeforeItsMissingMap) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("fapkit_wfm_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "empty.wfm") << "";
  std::ofstream(dir / "cut.wfm") << "# VERTEX LIST:\n3\n0 0 0\n";
  std::ofstream(dir / "ok.wfm") << "# VERTEX LIST:\n1\n0 0 0\n# FACE LIST:\n0\n";
  EXPECT_EQ(message_of([&] { load_face_model((dir / "empty.wfm").string()); }),
            (dir / "empty.wfm").string() + ": expected the '# VERTEX LIST:' section first");
  EXPECT_EQ(message_of([&] { load_face_model((dir / "cut.wfm").string()); }),
            (dir / "cut.wfm").string() + ":2: file ends inside the vertex list");
  // A sound .wfm without its map: now the map is what is missing.
  EXPECT_EQ(message_of([&] { load_face_model((dir / "ok.wfm").string()); }),
            (dir / "ok_fdp.tsv").string() + ": cannot open for reading");
  std::filesystem::remove_all(dir);
}

TEST(LoadFaceModel, UnknownFormatAndMissingFile) {
  EXPECT_THROW(load_face_model("face.xyz"), Error);
  EXPECT_THROW(load_face_model("/nonexistent/face.json"), Error);
  EXPECT_EQ(load_face_model("builtin").name, "fapkit-builtin");
}

}  // namespace
}  // namespace fapkit
