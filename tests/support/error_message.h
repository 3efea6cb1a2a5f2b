// The message of the fapkit::Error a call throws, for tests that check messages exactly.
#pragma once

#include <string>

#include "fapkit/base/error.h"

namespace fapkit::test {

// e.what() of the fapkit::Error `f()` throws, or "no error".
inline std::string message_of(auto&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace fapkit::test
