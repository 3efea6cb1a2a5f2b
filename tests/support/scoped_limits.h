// Sets fapkit's process-wide limits for one test and puts the previous ones back.
#pragma once

#include "fapkit/base/limits.h"

namespace fapkit::test {

class ScopedLimits {
 public:
  explicit ScopedLimits(const Limits& limits) : saved_(fapkit::limits()) { set_limits(limits); }
  ~ScopedLimits() { set_limits(saved_); }
  ScopedLimits(const ScopedLimits&) = delete;
  ScopedLimits& operator=(const ScopedLimits&) = delete;

 private:
  Limits saved_;
};

}  // namespace fapkit::test
