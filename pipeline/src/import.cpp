#include "fapkit/pipeline/import.h"

#include <filesystem>

#include "fapkit/converters/landmark_formats.h"
#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"
#include "fapkit/pipeline/inputs.h"

namespace fs = std::filesystem;

namespace fapkit::pipeline {

ImportSummary run_import(const ImportOptions& o, const Progress& progress) {
  if (o.output.empty()) throw Error("import needs an output track (-o track.json)");
  if (!(o.fps >= 0 && o.fps <= 1000))  // 0: from the file
    throw Error("--fps must be a frame rate within 0..1000 (got " + std::to_string(o.fps) + ")");
  // No output may be the input, nor the other output.
  refuse_overwriting(o.output, {o.input});
  if (!o.fitted.empty()) refuse_overwriting(o.fitted, {o.input, o.output}, "--fitted");
  LandmarkTrack track = o.source == LandmarkSource::OpenFace
                            ? read_openface_csv(read_file(o.input), o.input, o.face_id)
                            : read_landmarks_file(o.input);
  if (o.fps > 0) track.fps = o.fps;
  const FaceModel model = o.model.load();
  ImportSummary s;
  FittedFace face;
  DynamicModel m;
  m = naming(o.input, [&] {  // what is wrong is in this file
    return track_from_landmarks(track, model, o.model.model, o.import, &face, &s.report);
  });
  m.sequence = fs::path(o.input).stem().string();
  m.expression = o.expression;
  m.person = o.person;
  write_file_atomic(o.output, write_dynamic_model(m, &model));
  if (!o.fitted.empty()) write_file_atomic(o.fitted, write_fitted_face(face));
  s.nodes = m.node_count();
  s.fps = m.fps;
  s.has_head = !m.head.empty();
  s.has_gaze = !m.gaze.empty();
  if (progress) progress(1, 1);
  return s;
}

}  // namespace fapkit::pipeline
