// How long work reports how far it is: progress(done, total), called from the thread that
// runs the work; an empty function reports nothing. The CLI draws a bar from it.
#pragma once

#include <functional>
#include <string>

namespace fapkit {

using Progress = std::function<void(int done, int total)>;

// Work in named stages (the demo): progress(stage, done, total).
using StageProgress = std::function<void(const std::string& stage, int done, int total)>;

}  // namespace fapkit
