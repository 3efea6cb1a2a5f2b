// Every verb as the one pipeline call it is, without the binary: a small synthetic
// sequence taken through synth → fit → track → encode → apply / clone → play → export,
// and the FAP-file and model verbs, each checked against what it must give.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "error_message.h"
#include "fapkit/analysis/dataset.h"
#include "fapkit/analysis/dynamic_model.h"
#include "fapkit/analysis/fitted_face.h"
#include "fapkit/base/file_io.h"
#include "fapkit/face/head.h"
#include "fapkit/face/model_io.h"
#include "fapkit/fap/fap_io.h"
#include "fapkit/pipeline/encode.h"
#include "fapkit/pipeline/export.h"
#include "fapkit/pipeline/fap_files.h"
#include "fapkit/pipeline/media.h"
#include "fapkit/pipeline/model.h"
#include "shared_data.h"

namespace fapkit {
namespace {

namespace fs = std::filesystem;

class PipelineVerbs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("fapkit_verbs_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    pipeline::SynthOptions o;
    o.dir = (dir_ / "data").string();
    o.persons = 1;
    o.expressions = {"joy"};
    o.outlier_share = 0;
    o.min_frames = o.max_frames = 12;
    o.width_px = 320;
    o.height_px = 240;
    o.texture_size_px = 256;
    const pipeline::SynthSummary s = pipeline::run_synth(o);
    ASSERT_EQ(s.sequences, 1);
    ASSERT_EQ(s.frames, 12);
    seq_ = dir_ / "data" / read_dataset(dir_ / "data" / "manifest.json").items.at(0).id;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_, seq_;
};
fs::path PipelineVerbs::dir_, PipelineVerbs::seq_;

// fit from clicks on the true FDP points, then track the sequence: the track stays
// within a pixel of the truth, the other method is measured beside it, and encode,
// apply, clone, play and export take it on.
TEST_F(PipelineVerbs, FitTrackEncodeApplyClonePlayExport) {
  const DynamicModel truth = read_dynamic_model_file(seq_ / "truth.json");
  const FaceModel& model = builtin_face();
  nlohmann::json clicks;
  for (const char* p : {"3.5", "3.6", "9.15", "2.1", "8.3", "8.4", "4.1", "4.2"}) {
    const int v = model.fdp.at(p).at(0);
    clicks[p] = {truth.frames[0](v, 0), truth.frames[0](v, 1)};
  }
  write_file_atomic(dir_ / "clicks.json", clicks.dump());
  pipeline::FitOptions fit;
  fit.image = (seq_ / "frames" / "frame_00000.png").string();
  fit.points = (dir_ / "clicks.json").string();
  fit.output = (dir_ / "fitted.json").string();
  const pipeline::FitSummary f = pipeline::run_fit(fit);
  EXPECT_EQ(f.correspondences, 8);
  EXPECT_EQ(f.found_by, "clicks");
  EXPECT_LT(f.final_rms_px, 1.0);

  pipeline::TrackOptions track;
  track.video = (seq_ / "frames").string();
  track.init = (seq_ / "fitted_truth.json").string();
  track.output = (dir_ / "track.json").string();
  track.truth = (seq_ / "truth.json").string();
  const pipeline::TrackSummary t = pipeline::run_track(track);
  EXPECT_EQ(t.tracker.frames, 12);
  ASSERT_TRUE(t.has_truth);
  ASSERT_EQ(t.truth.error_model_px.size(), 12u);
  EXPECT_LT(t.truth.error_model_px.back(), 1.0);
  EXPECT_EQ(t.truth.error_klt_px.size(), 12u);
  EXPECT_TRUE(fs::exists(dir_ / "track.error.png"));

  pipeline::EncodeOptions enc;
  enc.track = track.output;
  enc.output = (dir_ / "joy.fap").string();
  const pipeline::EncodeSummary e = pipeline::run_encode(enc);
  EXPECT_EQ(e.frames, 12u);
  EXPECT_GT(e.faps, 10u);
  EXPECT_EQ(read_fap_file(enc.output).frames.size(), 12u);

  pipeline::ApplyOptions apply;
  apply.fap = enc.output;
  apply.face = fit.output;
  apply.output = (dir_ / "applied.json").string();
  EXPECT_EQ(pipeline::run_apply(apply).frames, 12u);
  pipeline::CloneOptions clone;
  clone.source = track.output;
  clone.face = fit.output;
  clone.output = (dir_ / "cloned.json").string();
  EXPECT_EQ(pipeline::run_clone(clone).frames, 12u);

  pipeline::PlayOptions play;
  play.anim = apply.output;
  play.width_px = play.height_px = 96;
  play.output = (dir_ / "frames").string();
  const pipeline::PlaySummary p = pipeline::run_play(play);
  EXPECT_EQ(p.frames, 12);
  EXPECT_TRUE(fs::exists(dir_ / "frames" / "frame_00011.png"));
  // A stream on a fitted face at another rate is resampled, as it is on the model (it was
  // played at its own rate with a note that --fps is ignored).
  pipeline::PlayOptions on_face;
  on_face.fap = enc.output;
  on_face.face = fit.output;
  on_face.fps = 50;
  on_face.width_px = on_face.height_px = 64;
  on_face.output = (dir_ / "frames50").string();
  const pipeline::PlaySummary p50 = pipeline::run_play(on_face);
  EXPECT_EQ(p50.fps, 50);
  EXPECT_GE(p50.frames, 23);
  EXPECT_TRUE(p50.notes.empty());
  // Unsized, a stream on a fitted face plays at its photo's size (the model alone, 512²).
  pipeline::PlayOptions unsized = on_face;
  unsized.width_px = unsized.height_px = 0;
  unsized.output = (dir_ / "frames_photo_size").string();
  unsized.contact_sheet = (dir_ / "sheet.png").string();
  pipeline::run_play(unsized);
  // The sheet shows the face, cut square about it, not the whole photo: each cell 192 × 192
  // under its 18-pixel label, 4 apart.
  const cv::Mat sheet = cv::imread(unsized.contact_sheet);
  ASSERT_FALSE(sheet.empty());
  EXPECT_EQ((sheet.rows - 4) % (192 + 18 + 4), 0) << sheet.rows;
  const cv::Mat played = cv::imread((dir_ / "frames_photo_size" / "frame_00000.png").string());
  const FittedFace fitted = read_fitted_face_file(fit.output);
  EXPECT_EQ(played.cols, fitted.image_width);
  EXPECT_EQ(played.rows, fitted.image_height);
  ASSERT_NE(fitted.image_width, fitted.image_height);  // so an uncut sheet's cells are not square
  on_face.background = "#0000zz";                      // not a colour: refused, not black
  on_face.output = (dir_ / "frames_bad").string();
  EXPECT_THROW(pipeline::run_play(on_face), Error);

  pipeline::ExportOptions ex;
  ex.fap = enc.output;
  ex.face = fit.output;
  ex.output = (dir_ / "joy.glb").string();
  const pipeline::ExportSummary x = pipeline::run_export(ex);
  EXPECT_EQ(x.gltf.vertices, build_head(model).vertex_count()) << "the full head";
  EXPECT_EQ(x.gltf.frames, 12);
  EXPECT_GT(x.gltf.targets, 0);
  EXPECT_EQ(fs::file_size(ex.output), x.gltf.bytes);
  ex.control_mesh = true;
  ex.output = (dir_ / "joy_control.glb").string();
  EXPECT_EQ(pipeline::run_export(ex).gltf.vertices, model.vertex_count());
}

TEST_F(PipelineVerbs, FapFilesOneAndMany) {
  const fs::path smile = test::source_dir() / "samples" / "fap" / "smile.fap";
  pipeline::InfoOptions info;
  info.inputs = {smile.string()};
  const pipeline::InfoSummary i = pipeline::run_info(info);
  ASSERT_EQ(i.files.size(), 1u);
  EXPECT_EQ(i.files[0].summary.frames,
            static_cast<std::int64_t>(read_fap_file(smile).frames.size()));

  fs::create_directories(dir_ / "in");
  fs::copy_file(smile, dir_ / "in" / "a.fap", fs::copy_options::overwrite_existing);
  write_file_atomic(dir_ / "in" / "b.fap", "2.1 broken 25 1\n1 0 0\n0 7\n");  // a short mask
  pipeline::ConvertOptions many;
  many.inputs = {(dir_ / "in").string()};
  many.output_dir = (dir_ / "out").string();
  many.to = "csv";
  many.jobs = 2;
  const pipeline::ConvertSummary c = pipeline::run_convert(many);
  ASSERT_EQ(c.files.size(), 2u);
  EXPECT_EQ(c.failed, 1);
  EXPECT_TRUE(c.files[0].error.empty());
  EXPECT_TRUE(fs::exists(dir_ / "out" / "a.csv"));
  EXPECT_FALSE(c.files[1].error.empty());
  EXPECT_FALSE(fs::exists(dir_ / "out" / "b.csv")) << "a failed input leaves nothing";

  // An output that is an input is refused before anything is written.
  const std::string a = (dir_ / "in" / "a.fap").string(), before = read_file(a);
  pipeline::ConvertOptions onto;
  onto.inputs = {a};
  onto.output = (dir_ / "in" / ".." / "in" / "a.fap").string();
  EXPECT_EQ(test::message_of([&] { pipeline::run_convert(onto); }),
            onto.output + ": the output would overwrite " + a);
  onto.output.clear();
  onto.output_dir = (dir_ / "in").string();
  onto.to = "fap";
  EXPECT_NE(test::message_of([&] { pipeline::run_convert(onto); }).find("would overwrite " + a),
            std::string::npos);
  EXPECT_EQ(read_file(a), before);

  pipeline::ValidateOptions v;
  v.inputs = {smile.string()};
  EXPECT_EQ(pipeline::run_validate(v).problems, 0);
}

// Many streams in one call: one output per input, a bad input reported and skipped.
TEST_F(PipelineVerbs, ManyStreamsPlayAndExportInOneCall) {
  const fs::path smile = test::source_dir() / "samples" / "fap" / "smile.fap";
  const fs::path in = dir_ / "many";
  fs::create_directories(in);
  for (const char* name : {"a.fap", "B.FAP"})  // extensions in any case
    fs::copy_file(smile, in / name, fs::copy_options::overwrite_existing);
  write_file_atomic(in / "c.fap", "2.1 broken 25 1\n1 0 0\n0 7\n");
  const std::size_t frames = read_fap_file(smile).frames.size();
  pipeline::PlayOptions play;
  play.inputs = {in.string()};
  play.output_dir = (dir_ / "played").string();
  play.width_px = play.height_px = 48;
  const pipeline::PlaySummary p = pipeline::run_play(play);
  ASSERT_EQ(p.files.size(), 3u);
  EXPECT_EQ(p.failed, 1) << "the bad input is reported and skipped, the others play";
  EXPECT_EQ(p.frames, static_cast<int>(2 * frames));
  EXPECT_EQ(p.files[0].output, (dir_ / "played" / "B").string());
  EXPECT_TRUE(fs::exists(dir_ / "played" / "B" / "frame_00000.png"));
  EXPECT_TRUE(fs::exists(dir_ / "played" / "a" / "frame_00000.png"));
  EXPECT_FALSE(p.files[2].error.empty());
  EXPECT_FALSE(fs::exists(dir_ / "played" / "c")) << "a failed input leaves nothing";

  pipeline::ExportOptions ex;
  ex.inputs = {in.string()};
  ex.output_dir = (dir_ / "glb").string();
  ex.jobs = 2;
  const pipeline::ExportSummary x = pipeline::run_export(ex);
  ASSERT_EQ(x.files.size(), 3u);
  EXPECT_EQ(x.failed, 1);
  EXPECT_EQ(x.files[0].gltf.frames, static_cast<int>(frames));
  EXPECT_EQ(fs::file_size(dir_ / "glb" / "a.glb"), x.files[1].gltf.bytes);
  EXPECT_FALSE(x.files[2].error.empty());
  EXPECT_FALSE(fs::exists(dir_ / "glb" / "c.glb")) << "a failed input leaves nothing";
}

TEST_F(PipelineVerbs, ModelInfoAndExport) {
  const pipeline::ModelInfoSummary s = pipeline::run_model_info({});
  const FaceModel& m = builtin_face();
  EXPECT_EQ(s.vertices, m.vertex_count());
  EXPECT_EQ(s.triangles, m.triangles.size());
  EXPECT_TRUE(s.frontal_missing.empty());
  EXPECT_EQ(s.animated_faps.front(), 3);  // open_jaw
  pipeline::ModelExportOptions o;
  o.output = (dir_ / "builtin.obj").string();
  EXPECT_EQ(pipeline::run_model_export(o).vertices, m.vertex_count());
  o.output = (dir_ / "builtin.ply").string();
  EXPECT_EQ(test::message_of([&] { pipeline::run_model_export(o); }),
            o.output + ": unknown output format '.ply' (expected .obj or .json)");
}

}  // namespace
}  // namespace fapkit
