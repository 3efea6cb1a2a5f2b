// Where the tests find ../shared/ (the paper's models and real .fap samples). A user's
// fresh clone has none: tests that need it skip with a message saying so.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>

namespace fapkit::test {

inline std::filesystem::path shared_dir() { return FAPKIT_SHARED_DIR; }

inline std::filesystem::path source_dir() { return FAPKIT_SOURCE_DIR; }

}  // namespace fapkit::test

// Skips the current test when `path` (inside ../shared/) is absent.
#define FAPKIT_REQUIRE_SHARED(path)                                                      \
  do {                                                                                   \
    if (!std::filesystem::exists(path))                                                  \
      GTEST_SKIP() << "needs " << (path).string()                                        \
                   << " (../shared/ beside the checkout); absent here, so skipped";      \
  } while (0)
