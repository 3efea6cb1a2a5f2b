#include "fapkit/fap/stream.h"

namespace fapkit {

FapMask FapStream::used() const {
  FapMask m;
  for (const FapFrame& f : frames) m |= f.mask;
  return m;
}

}  // namespace fapkit
