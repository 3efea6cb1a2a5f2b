// Built against the installed fapkit: parses a stream and checks one value.
#include <fapkit/fap/fap_io.h>

int main() {
  const fapkit::FapStream s = fapkit::read_fap(
      "2.1 consumer 25 1\n"
      "0 0 1 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 "
      "0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n"
      "0 512\n");
  return s.frames.size() == 1 && s.frames[0].get(3) == 512.0f ? 0 : 1;
}
