// Whole-file reads and atomic writes, with errors that name the file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace fapkit {

// Reads a whole file; throws fapkit::Error("cannot read", path) on failure, or when the
// file is larger than limits().file_bytes.
std::string read_file(const std::filesystem::path& path);

// The temporary name writers use before renaming into place: hidden, beside `path`,
// unique to this process, keeping the extension (video and glTF writers choose the
// format by it): dir/.name.part<pid>.ext
std::filesystem::path temp_path_beside(const std::filesystem::path& path);

// Writes `data` to a temporary file in the same folder, then renames it over `path`,
// so readers never see a half-written file. Throws fapkit::Error on failure and leaves
// nothing behind.
void write_file_atomic(const std::filesystem::path& path, std::string_view data);

}  // namespace fapkit
