// libFuzzer target: the .fap reader must throw fapkit::Error or succeed, never crash,
// and whatever it accepts, written and read again, must write the same text (the writer
// rounds values and makes the name one token, so the text is the fixed point).
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "fapkit/base/error.h"
#include "fapkit/fap/fap_io.h"
#include "fapkit/base/limits.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fapkit::Limits limits;
  limits.frames = 10'000;  // the limit itself is reached, without gigabytes per input
  fapkit::set_limits(limits);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const fapkit::FapReadOptions options;
  try {
    const fapkit::FapStream s = fapkit::read_fap(text, "fuzz", options);
    const std::string once = fapkit::write_fap(s);
    if (fapkit::write_fap(fapkit::read_fap(once, "again", options)) != once) std::abort();
  } catch (const fapkit::Error&) {
  }
  return 0;
}
