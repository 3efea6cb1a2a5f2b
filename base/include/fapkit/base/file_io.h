// Whole-file reads and atomic writes, with errors that name the file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace fapkit {

// Reads a whole regular file (a FIFO or a device is refused at once); throws
// fapkit::Error("cannot read", path) on failure, or when the file is larger than
// limits().file_bytes. The active OutputPlan notes it as an input.
std::string read_file(const std::filesystem::path& path);

// The temporary name writers use before renaming into place: hidden, beside `path`,
// unique to this process, keeping the extension (video and glTF writers choose the
// format by it): dir/.name.part<pid>.ext
std::filesystem::path temp_path_beside(const std::filesystem::path& path);

// Writes `data` to `path` as it is, no temporary: for files inside a folder that is itself
// a temporary of this run (a frame sink's), which moves into place as a whole. Errors name
// `shown` (the place the user asked for). Throws fapkit::Error; removes a partial file.
void write_file_here(const std::filesystem::path& path, std::string_view data,
                     const std::filesystem::path& shown);

// Writes `data` to a temporary file in the same folder, then renames it over `path`
// (at once, or when the active OutputPlan commits: output_plan.h), so readers never see
// a half-written file. Throws fapkit::Error on failure and leaves nothing behind.
void write_file_atomic(const std::filesystem::path& path, std::string_view data);

// A label that becomes part of a file name (an expression, a person, an item id): 1–100
// bytes of letters, digits, '_', '-', '.', ' ' or non-ASCII UTF-8, not starting with '.'
// (so never "..", a hidden file or a path). Throws fapkit::Error naming `what` and
// `source` otherwise: "../../escaped" cannot write outside the output folder.
void check_file_label(std::string_view label, std::string_view what, std::string_view source);

}  // namespace fapkit
