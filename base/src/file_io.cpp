#include "fapkit/base/file_io.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <system_error>

#include "fapkit/base/error.h"
#include "fapkit/base/limits.h"
#include "fapkit/base/output_plan.h"

namespace fapkit {

std::string read_file(const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (std::filesystem::is_directory(st)) throw Error("is a folder, not a file", path.string());
  // A FIFO would block the read until some writer came, a device could be endless.
  if (!ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st))
    throw Error("is not a regular file (a FIFO, a device or a socket)", path.string());
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open for reading", path.string());
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw Error("cannot read", path.string());
  check_file_bytes(static_cast<std::uint64_t>(size), path.string());
  std::string data(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  in.read(data.data(), size);
  if (!in) throw Error("cannot read", path.string());
  note_input(path);
  return data;
}

std::filesystem::path temp_path_beside(const std::filesystem::path& path) {
  return path.parent_path() / ("." + path.stem().string() + ".part" + std::to_string(::getpid()) +
                               path.extension().string());
}

void write_file_here(const std::filesystem::path& path, std::string_view data,
                     const std::filesystem::path& shown) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw Error("cannot open for writing", shown.string());
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
  out.close();
  if (!out) {
    std::error_code ec;
    std::filesystem::remove(path, ec);
    throw Failure("cannot write (disk full?)", shown.string());
  }
}

void write_file_atomic(const std::filesystem::path& path, std::string_view data) {
  const std::filesystem::path tmp = temp_path_beside(path);
  write_file_here(tmp, data, path);
  try {
    move_into_place(tmp, path);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
}

void check_file_label(std::string_view label, std::string_view what, std::string_view source) {
  const bool fits = !label.empty() && label.size() <= 100 && label.front() != '.' &&
                    std::all_of(label.begin(), label.end(), [](char ch) {
                      const auto c = static_cast<unsigned char>(ch);
                      return std::isalnum(c) || c == '_' || c == '-' || c == '.' || c == ' ' || c >= 0x80;
                    });
  if (!fits)
    throw Error(std::string(what) + " '" + std::string(label) +
                    "' cannot name a file: use 1-100 letters, digits, '_', '-', '.' or spaces, "
                    "not starting with '.'",
                std::string(source));
}

}  // namespace fapkit
