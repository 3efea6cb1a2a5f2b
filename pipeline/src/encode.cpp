#include "fapkit/pipeline/encode.h"

#include <cstdio>

#include "fapkit/analysis/synthesis.h"
#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"
#include "fapkit/converters/fap_table_io.h"
#include "fapkit/face/model_io.h"
#include "fapkit/fap/fap_io.h"
#include "fapkit/fap/human_range.h"
#include "fapkit/pipeline/fap_files.h"
#include "fapkit/pipeline/inputs.h"

namespace fapkit::pipeline {

EncodeSummary run_encode(const EncodeOptions& o, const Progress&) {
  refuse_overwriting(o.output, {o.track});
  const DynamicModel m = read_dynamic_model_file(o.track);
  const FaceModel topology = load_face_model(o.model.empty() ? m.model : o.model);
  EncodeReport report;
  const FapStream s = encode_dynamic_model(m, topology, o.encoding, &report);
  EncodeSummary summary;
  summary.warnings = write_fap_output(o.output, s);
  for (const RangeBinding& b : report.bound) {
    const HumanRange r = human_range(b.fap);
    char line[256];
    std::snprintf(line, sizeof line,
                  "FAP %d %s: the estimate left the human range [%g, %g] on %d frames (first "
                  "%lld, furthest %.0f) and was bounded to it",
                  b.fap, std::string(fap_info(b.fap).name).c_str(), r.lo, r.hi, b.frames,
                  static_cast<long long>(b.first), b.extreme);
    summary.warnings.push_back(line);
  }
  summary.bound = report.bound;
  summary.frames = s.frames.size();
  summary.faps = s.used().count();
  return summary;
}

AnimationSummary run_apply(const ApplyOptions& o, const Progress&) {
  const FittedFace target = read_fitted_face_file(o.face);
  FapReadOptions read;
  read.values_x20 = o.values_x20;
  Animation a = apply_stream(read_fap_any(o.fap, read), load_face_model(target.model), target);
  a.face = o.face;
  write_file_atomic(o.output, write_animation(a));
  return {a.frames.size()};
}

AnimationSummary run_clone(const CloneOptions& o, const Progress&) {
  const FittedFace target = read_fitted_face_file(o.face);
  const DynamicModel source = read_dynamic_model_file(o.source);
  Animation a = naming(o.source, [&] {  // what does not match is the source's model
    return clone_expression(source, load_face_model(target.model), target);
  });
  a.face = o.face;
  write_file_atomic(o.output, write_animation(a));
  return {a.frames.size()};
}

}  // namespace fapkit::pipeline
