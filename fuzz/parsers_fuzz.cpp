// libFuzzer targets for every parser fapkit has besides .fap. One source, one target
// per parser (FAPKIT_FUZZ_* chosen at build time). A parser must return a value or
// throw fapkit::Error — never crash, hang, or throw anything else.
#include <cstdint>
#include <string_view>

#include "fapkit/analysis/dataset.h"
#include "fapkit/analysis/dynamic_model.h"
#include "fapkit/analysis/fitted_face.h"
#include "fapkit/analysis/synthesis.h"
#include "fapkit/base/error.h"
#include "fapkit/base/file_io.h"
#include "fapkit/base/image_header.h"
#include "fapkit/base/text.h"
#include "fapkit/converters/arkit_capture.h"
#include "fapkit/converters/fap_table_io.h"
#include "fapkit/converters/landmark_formats.h"
#include "fapkit/face/head.h"
#include "fapkit/face/model_io.h"
#include "fapkit/player/image_io.h"
#include "fapkit/vision/fit.h"

namespace {

// Candide's FDP map for the .wfm target: a small valid one, so the fuzzer reaches the
// whole loader.
constexpr std::string_view kMap = "fdp\tcandide3_vertex\n2.1\t0\n";

// One reader's call on the text: its fapkit::Error ends that call, not the target's, so
// a target's second reader sees the text too (one try round both fuzzed the JSON
// landmark reader only on text the CSV reader took).
template <class F>
void reading(F&& read) {
  try {
    read();
  } catch (const fapkit::Error&) {
  }
}

void parse(std::string_view text) {
#if defined(FAPKIT_FUZZ_WFM)
  reading([&] { fapkit::read_candide(text, kMap, "fuzz.wfm", "map.tsv"); });
  reading([&] {
    fapkit::read_candide("# VERTEX LIST:\n1\n0 0 0\n# FACE LIST:\n0\n", text, "w.wfm", "fuzz.tsv");
  });
#elif defined(FAPKIT_FUZZ_FACE_JSON)
  fapkit::read_face_json(text, "fuzz.json");
#elif defined(FAPKIT_FUZZ_HEAD)
  // What `play --model M.json` builds from a model that loads: the refined face (the
  // butterfly step, the eye walk, the lids' outline), the skull, eyes, teeth and atlas.
  const fapkit::FaceModel m = fapkit::read_face_json(text, "fuzz.json");
  const fapkit::HeadMesh head = fapkit::build_head(m);
  fapkit::head_skin_atlas(m, head, 64);
#elif defined(FAPKIT_FUZZ_FITTED)
  fapkit::read_fitted_face(text, "fuzz.json");
#elif defined(FAPKIT_FUZZ_TRACK)
  fapkit::read_dynamic_model(text, "fuzz.json");
#elif defined(FAPKIT_FUZZ_ANIM)
  fapkit::read_animation(text, "fuzz.json");
#elif defined(FAPKIT_FUZZ_MANIFEST)
  fapkit::parse_dataset(text, "/tmp", "fuzz.json");
#elif defined(FAPKIT_FUZZ_CLICKS)
  fapkit::read_correspondences(text, "fuzz.json");
#elif defined(FAPKIT_FUZZ_IMAGE_HEADER)
  const auto size = fapkit::claimed_image_size(text);
  if (size && (size->width <= 0 || size->height <= 0)) __builtin_trap();
  fapkit::check_image_file(text, "fuzz.png");  // passes it whole, or throws fapkit::Error
#elif defined(FAPKIT_FUZZ_BOUNDARY)
  // The command line's boundary: an option's number, a label that becomes a file name.
  if (fapkit::number_problem(text, 0.01, 1000).empty()) {
    const double v = std::stod(std::string(text));
    if (!(v >= 0.01 && v <= 1000)) __builtin_trap();
  }
  fapkit::check_file_label(text, "label", "fuzz.json");
#elif defined(FAPKIT_FUZZ_FAP_CSV)
  reading([&] { fapkit::read_fap_csv(text, "fuzz.csv"); });
  reading([&] { fapkit::read_fap_json(text, "fuzz.json"); });
#elif defined(FAPKIT_FUZZ_OPENFACE)
  reading([&] { fapkit::read_openface_csv(text, "fuzz.csv"); });
  reading([&] { fapkit::read_openface_csv(text, "fuzz.csv", 1, false); });
#elif defined(FAPKIT_FUZZ_LANDMARKS)
  reading([&] { fapkit::read_landmarks_csv(text, "fuzz.csv"); });
  reading([&] { fapkit::read_landmarks_json(text, "fuzz.json"); });
#elif defined(FAPKIT_FUZZ_ARKIT)
  // The capture readers and the import after them (timeline, repairs, resampling).
  const fapkit::ArkitCapture c = fapkit::read_arkit_capture(text, "fuzz.csv");
  reading([&] { fapkit::faps_from_arkit(c, 0, "fuzz.csv"); });
  reading([&] { fapkit::faps_from_arkit(c, 7.5, "fuzz.csv"); });
#else
#error "choose a FAPKIT_FUZZ_* target"
#endif
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    parse(std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const fapkit::Error&) {
  }
  return 0;
}
