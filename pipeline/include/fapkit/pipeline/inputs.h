// Many inputs in one call: the files named, a folder standing for its files.
#pragma once

#include <string>
#include <vector>

#include "fapkit/analysis/fitted_face.h"

namespace fapkit::pipeline {

// The files named, a folder standing for its files with one of `extensions` (sorted by
// name). Throws fapkit::Error naming a folder that holds none.
std::vector<std::string> expand_inputs(const std::vector<std::string>& args,
                                       const std::vector<std::string>& extensions);

// One output per input in `dir`: <dir>/<input stem>.<extension>. Throws fapkit::Error,
// before anything is written, when two inputs would write the same output or an output
// would be one of the inputs.
std::vector<std::string> outputs_in(const std::string& dir, const std::vector<std::string>& inputs,
                                    const std::string& extension);

// Throws fapkit::Error naming `output` when it is the same file as one of `inputs` (by
// path, through links and "..": what writing it would destroy). `what` names the output
// in the message ("the output", "--fitted").
void refuse_overwriting(const std::string& output, const std::vector<std::string>& inputs,
                        const std::string& what = "the output");

// The photo `face` was fitted on, when it is still where fit found it; otherwise "" and a
// note in `notes` saying the face is drawn without it (a fitted face moved to another
// machine, its photo deleted), instead of a silently untextured face.
std::string fitted_photo(const FittedFace& face, const std::string& face_file,
                         std::vector<std::string>& notes);

}  // namespace fapkit::pipeline
