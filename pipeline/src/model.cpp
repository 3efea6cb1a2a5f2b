#include "fapkit/pipeline/model.h"

#include <filesystem>

#include "fapkit/converters/obj.h"
#include "fapkit/face/animate.h"
#include "fapkit/face/model_io.h"
#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"
#include "fapkit/fap/tables.h"

namespace fapkit::pipeline {
namespace {

// The frontal FDP groups a face model should cover (2, 3, 4, 5, 8, 9, 11).
bool frontal(const FdpInfo& p) {
  if (p.group == 2 || p.group == 3 || p.group == 4 || p.group == 5 || p.group == 8) return true;
  if (p.group == 9) return p.index < 8 || p.index > 11;  // not the teeth
  if (p.group == 11) return p.index <= 3;                // hairline, not the skull's back
  return false;
}

constexpr int kFirstHeadRotationFap = 48, kLastHeadRotationFap = 50;  // the animator's own

}  // namespace

ModelInfoSummary run_model_info(const ModelInfoOptions& o, const Progress&) {
  const FaceModel m = o.model.load();
  const FaceAnimator animator(m);
  ModelInfoSummary s;
  s.name = m.name;
  s.vertices = m.vertex_count();
  s.triangles = m.triangles.size();
  s.fdp_points = m.fdp.size() + m.fdp_extra.size();
  s.fapu = m.fapu();
  s.animation_units = m.has_animation_units;
  for (const FdpInfo& p : fdp_table()) {
    if (!frontal(p)) continue;
    ++s.frontal_fdp;
    if (!m.fdp_position(p.name)) s.frontal_missing.emplace_back(p.name);
  }
  for (int fap = 3; fap <= kNumFaps; ++fap)
    if (animator.has_field(fap) || (fap >= kFirstHeadRotationFap && fap <= kLastHeadRotationFap))
      s.animated_faps.push_back(fap);
  return s;
}

ModelExportSummary run_model_export(const ModelExportOptions& o, const Progress&) {
  const FaceModel m = o.model.load();
  const std::filesystem::path p(o.output);
  if (p.extension() == ".obj") {
    write_obj_file(p, m);
  } else if (p.extension() == ".json") {
    write_file_atomic(p, write_face_json(m));
  } else {
    throw Error("unknown output format '" + p.extension().string() + "' (expected .obj or .json)",
                o.output);
  }
  return {m.vertex_count(), m.triangles.size()};
}

}  // namespace fapkit::pipeline
