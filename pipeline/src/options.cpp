#include "fapkit/pipeline/options.h"

#include "fapkit/face/model_io.h"

namespace fapkit::pipeline {

FaceModel ModelSpec::load() const { return load_face_model(model, fdp_map); }

}  // namespace fapkit::pipeline
