// glTF export, checked by real clients: the Khronos validator and three.js (node).
#include "fapkit/converters/gltf.h"

#include "fapkit/converters/arkit.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <nlohmann/json.hpp>

#include "fapkit/face/model_io.h"
#include "fapkit/base/error.h"
#include "fapkit/fap/fap_io.h"
#include "run_cli.h"
#include "shared_data.h"

namespace fapkit {
namespace {

namespace fs = std::filesystem;

const fs::path kNodeModules = test::source_dir() / "build" / "node" / "node_modules";

// Runs tests/converters/check_gltf.mjs; skips when node or the npm packages are absent.
std::string check_with_clients(const fs::path& file, int targets, int channels, int* exit_code) {
  *exit_code = -1;
  if (std::system("node --version > /dev/null 2>&1") != 0) return "skip: node is not installed";
  if (!fs::exists(kNodeModules / "gltf-validator") || !fs::exists(kNodeModules / "three"))
    return "skip: run scripts/install-deps.sh (it installs gltf-validator and three into "
           "build/node)";
  const std::string cmd = "FAPKIT_NODE_MODULES=" + kNodeModules.string() + " node " +
                          (test::source_dir() / "tests/converters/check_gltf.mjs").string() + " " +
                          file.string() + " " + std::to_string(targets) + " " +
                          std::to_string(channels) + " 2>&1";
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int status = ::pclose(p);
  *exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

#define EXPECT_CLIENTS_ACCEPT(file, targets, channels)                        \
  do {                                                                        \
    int rc = 0;                                                               \
    const std::string out = check_with_clients(file, targets, channels, &rc); \
    if (out.starts_with("skip:")) GTEST_SKIP() << out;                        \
    EXPECT_EQ(rc, 0) << out;                                                  \
  } while (0)

// Imports `file` into Blender (tests/converters/check_gltf_blender.py) and returns its
// summary line (JSON), or "skip: …" without Blender.
std::string blender_reads(const fs::path& file) {
  if (std::system("blender --version > /dev/null 2>&1") != 0)
    return "skip: blender is not installed (scripts/install-deps.sh installs it)";
  const std::string cmd = "blender -b --factory-startup --python " +
                          (test::source_dir() / "tests/converters/check_gltf_blender.py").string() +
                          " -- " + file.string() + " 2>&1";
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  ::pclose(p);
  const std::size_t at = out.find("FAPKIT ");
  return at == std::string::npos ? out : out.substr(at + 7, out.find('\n', at) - at - 7);
}

class GltfTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("fapkit_gltf_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

FapStream smile_with_nod(int frames) {
  FapStream s;
  s.fps = 25;
  for (int i = 0; i < frames; ++i) {
    FapFrame f;
    const float w = static_cast<float>(i) / static_cast<float>(frames - 1);
    f.set(12, 200 * w);
    f.set(13, 200 * w);
    f.set(31, -100 * w);  // bidirectional, negative: a _neg target
    f.set(3, 300 * w);
    f.set(48, 5000 * w);  // head pitch: a rotation channel
    s.frames.push_back(f);
  }
  return s;
}

TEST_F(GltfTest, AnimatedExportIsValidAndComplete) {
  const FaceAnimator a(builtin_face());
  const FapStream s = smile_with_nod(50);
  const MorphAnimation m = fap_morph_animation(a, &s);
  // 12, 13, 3 positive; 31 negative.
  ASSERT_EQ(m.target_names.size(), 4u);
  EXPECT_EQ(m.target_names[0], "open_jaw");  // unidirectional: no suffix
  EXPECT_EQ(m.target_names[1], "raise_l_cornerlip_pos");
  EXPECT_EQ(m.target_names[3], "raise_l_i_eyebrow_neg");
  for (const auto& w : m.weights)
    for (float x : w) EXPECT_TRUE(x >= 0 && x <= 1);
  EXPECT_FLOAT_EQ(m.weights.back()[0], 1.f);
  const GltfSummary g = write_gltf(dir_ / "smile.glb", m);
  EXPECT_EQ(g.targets, 4);
  EXPECT_EQ(g.sparse_targets, 4);  // each FAP moves part of the face
  EXPECT_LT(g.keyframes, 5);       // linear ramps reduce to their ends
  EXPECT_CLIENTS_ACCEPT(dir_ / "smile.glb", 4, 2);
}

TEST_F(GltfTest, BakedJsonGltfAndAllTargets) {
  const FaceAnimator a(builtin_face());
  const FapStream s = smile_with_nod(10);
  GltfOptions o;
  o.bake = true;
  const MorphAnimation m = fap_morph_animation(a, &s, true);
  const GltfSummary g = write_gltf(dir_ / "all.gltf", m, o);
  EXPECT_EQ(g.keyframes, 10);
  EXPECT_GT(g.targets, 60);
  EXPECT_CLIENTS_ACCEPT(dir_ / "all.gltf", g.targets, 2);
}

// ARKit-named targets (#30): the 52 shapes, each the sum of its FAPs' fields, animated by
// the stream's ARKit weights; Khronos' validator and three.js read the file.
TEST_F(GltfTest, ArkitTargetsCarryTheShapesByName) {
  const FaceAnimator a(builtin_face());
  FapStream s;
  s.fps = 30;
  for (int i = 0; i < 20; ++i) {
    ArkitWeights w{};
    w[static_cast<std::size_t>(arkit_shape_index("jawOpen"))] = static_cast<float>(i) / 19.f;
    w[static_cast<std::size_t>(arkit_shape_index("mouthSmileLeft"))] = 0.5f;
    s.frames.push_back(arkit_faps(w));
  }
  const MorphAnimation m = arkit_morph_animation(a, &s);
  ASSERT_EQ(m.target_names.size(), 52u);
  EXPECT_EQ(m.target_names[17], "jawOpen");
  // jawOpen's target is open_jaw's field at 1000.
  EXPECT_LT((m.targets[17] - 1000 * a.field(3)).norm(), 1e-9);
  const auto smile = static_cast<std::size_t>(arkit_shape_index("mouthSmileLeft"));
  EXPECT_LT((m.targets[smile] - (300 * a.field(59) + 300 * a.field(12) + 100 * a.field(53) +
                                 100 * a.field(6))).norm(), 1e-9);
  ASSERT_EQ(m.weights.size(), 20u);
  EXPECT_NEAR(m.weights.back()[17], 1.f, 0.01f);
  EXPECT_NEAR(m.weights[10][17], 10 / 19.f, 0.01f);
  EXPECT_NEAR(m.weights[10][smile], 0.5f, 0.01f);
  const GltfSummary g = write_gltf(dir_ / "arkit.glb", m);
  EXPECT_EQ(g.targets, 52);
  EXPECT_CLIENTS_ACCEPT(dir_ / "arkit.glb", 52, 1);
}

// The full head: the player's head, its colours and atlas, the eyes turning in a target.
TEST_F(GltfTest, TheFullHeadIsExportedWithItsLook) {
  const FaceModel& model = builtin_face();
  const FaceAnimator a(model);
  FapStream s = smile_with_nod(10);
  for (std::size_t i = 0; i < s.frames.size(); ++i)
    s.frames[i].set(23, 3000.f * static_cast<float>(i));  // the left eye turns
  const MorphAnimation control = fap_morph_animation(a, &s);
  const MorphAnimation m = with_head(control, gltf_head(model, false));
  const HeadMesh head = build_head(model);
  ASSERT_EQ(m.neutral.rows(), head.neutral.rows());
  EXPECT_EQ(m.colours.size(), static_cast<std::size_t>(head.vertex_count()));
  EXPECT_GT(m.triangles.size(), 3500u);
  // The eye's target turns the left eyeball, and only it.
  const auto eye = std::find(m.target_names.begin(), m.target_names.end(), "yaw_l_eyeball_pos");
  ASSERT_NE(eye, m.target_names.end());
  const Vertices& t = m.targets[static_cast<std::size_t>(eye - m.target_names.begin())];
  for (const HeadMesh::Eye& e : head.eyes) {
    double moved = 0;
    for (int v : e.vertices) moved = std::max(moved, t.row(v).norm());
    const bool left = e.pupil == model.fdp.at("3.5");
    if (left) EXPECT_GT(moved, 0.5 * e.radius * std::sin(0.27));
    if (!left) EXPECT_EQ(moved, 0);
  }
  const GltfSummary g = write_gltf(dir_ / "head.glb", m);
  EXPECT_EQ(g.vertices, head.vertex_count());
  EXPECT_CLIENTS_ACCEPT(dir_ / "head.glb", g.targets, 2);
  const std::string blender = blender_reads(dir_ / "head.glb");
  if (blender.starts_with("skip:")) GTEST_SKIP() << blender;
  const nlohmann::json b = nlohmann::json::parse(blender, nullptr, false);
  ASSERT_TRUE(b.is_object()) << blender;
  EXPECT_EQ(b["meshes"], 1);
  EXPECT_EQ(b["polygons"], g.triangles);
  EXPECT_EQ(b["shape_keys"], g.targets + 1);  // and the basis
  EXPECT_EQ(b["colour_attributes"], 1);
  EXPECT_EQ(b["materials"], 1);
  EXPECT_GE(b["actions"], 1);
}

// With a photo: the refined face takes it, the teeth, tongue and cavity are a second
// primitive coloured by their vertices; the skull and eyeballs stay out (the photo has them).
TEST_F(GltfTest, AFittedFacesHeadKeepsItsPhotoAndGainsTheMouth) {
  const FaceModel& model = builtin_face();
  const FaceAnimator a(model);
  const FapStream s = smile_with_nod(10);
  const MorphAnimation m = with_head(fap_morph_animation(a, &s), gltf_head(model, true));
  const HeadMesh head = build_head(model);
  ASSERT_EQ(m.photo_triangles.size(), m.triangles.size());
  const auto photo = std::count(m.photo_triangles.begin(), m.photo_triangles.end(), true);
  std::size_t mouth = 0, drawn = 0;
  for (HeadPart p : head.parts) {
    mouth += p == HeadPart::Teeth || p == HeadPart::Tongue || p == HeadPart::Mouth;
    drawn += drawn_with(p, true);
  }
  EXPECT_EQ(m.triangles.size(), drawn);
  EXPECT_GE(m.triangles.size() - static_cast<std::size_t>(photo), mouth);
  GltfOptions o;
  o.texture = (test::source_dir() / "tests" / "golden" / "builtin_neutral_128.png").string();
  const GltfSummary g = write_gltf(dir_ / "photo.glb", m, o);
  // three.js makes one mesh per primitive, so the weights channel becomes two tracks.
  EXPECT_CLIENTS_ACCEPT(dir_ / "photo.glb", g.targets, 3);
  const std::string blender = blender_reads(dir_ / "photo.glb");
  if (blender.starts_with("skip:")) GTEST_SKIP() << blender;
  const nlohmann::json b = nlohmann::json::parse(blender, nullptr, false);
  ASSERT_TRUE(b.is_object()) << blender;
  EXPECT_EQ(b["polygons"], g.triangles);
  EXPECT_EQ(b["materials"], 2) << "the photo and the mouth's vertex colours";
}

// A stream that only turns the head (FAPs 48–50) still exports its rotation channel.
TEST_F(GltfTest, AHeadRotationAloneIsExported) {
  const FaceAnimator a(builtin_face());
  FapStream s;
  for (int i = 0; i < 10; ++i) {
    FapFrame f;
    f.set(49, 3000.f * static_cast<float>(i));  // yaw
    s.frames.push_back(f);
  }
  const MorphAnimation m = fap_morph_animation(a, &s);
  EXPECT_TRUE(m.targets.empty());
  ASSERT_EQ(m.rotations.size(), 10u);
  write_gltf(dir_ / "turn.glb", m);
  EXPECT_CLIENTS_ACCEPT(dir_ / "turn.glb", 0, 1);
}

TEST_F(GltfTest, StaticModelWithFdpNodes) {
  const FaceAnimator a(builtin_face());
  const GltfSummary g = write_gltf(dir_ / "static.glb", fap_morph_animation(a, nullptr));
  EXPECT_EQ(g.targets, 0);
  EXPECT_CLIENTS_ACCEPT(dir_ / "static.glb", 0, 0);
}

TEST_F(GltfTest, TexturedCandideExport) {
  const fs::path candide = test::shared_dir() / "models" / "candide3.wfm";
  FAPKIT_REQUIRE_SHARED(candide);
  const FaceModel m = load_face_model(candide.string());
  const FaceAnimator a(m);
  const FapStream s = read_fap_file(test::source_dir() / "samples/fap/smile.fap");
  GltfOptions o;
  o.texture = (test::source_dir() / "tests/golden/builtin_neutral_128.png").string();
  const GltfSummary g = write_gltf(dir_ / "candide.glb", fap_morph_animation(a, &s), o);
  EXPECT_GT(g.targets, 5);
  EXPECT_GT(g.bytes, fs::file_size(o.texture));  // the photo's own bytes are inside
  EXPECT_CLIENTS_ACCEPT(dir_ / "candide.glb", g.targets, 1);
}

TEST(Keyframes, ReductionKeepsCornersAndDropsStraightRuns) {
  std::vector<std::vector<float>> w;
  for (int i = 0; i <= 10; ++i) w.push_back({static_cast<float>(i) / 10});  // ramp up
  for (int i = 9; i >= 0; --i) w.push_back({static_cast<float>(i) / 10});   // ramp down
  EXPECT_EQ(reduce_keyframes(w, 1e-4), (std::vector<int>{0, 10, 20}));
  EXPECT_EQ(reduce_keyframes(w, 2.0).size(), 2u);
  EXPECT_EQ(reduce_keyframes({}, 0.1).size(), 0u);
}

TEST_F(GltfTest, BadOutputsFailCleanly) {
  const FaceAnimator a(builtin_face());
  EXPECT_THROW(write_gltf(dir_ / "x.obj", fap_morph_animation(a, nullptr)), Error);
  EXPECT_THROW(write_gltf(dir_ / "missing" / "x.glb", fap_morph_animation(a, nullptr)), Error);
  GltfOptions o;
  o.texture = (dir_ / "nope.png").string();
  EXPECT_THROW(write_gltf(dir_ / "x.glb", fap_morph_animation(a, nullptr), o), Error);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), {}), 0);  // nothing left behind
}

}  // namespace
}  // namespace fapkit
