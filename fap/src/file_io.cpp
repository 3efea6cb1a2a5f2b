#include "fapkit/fap/file_io.h"

#include <unistd.h>

#include <fstream>
#include <system_error>

#include "fapkit/fap/error.h"
#include "fapkit/fap/limits.h"

namespace fapkit {

std::string read_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw Error("is a folder, not a file", path.string());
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
  return data;
}

std::filesystem::path temp_path_beside(const std::filesystem::path& path) {
  return path.parent_path() / ("." + path.stem().string() + ".part" + std::to_string(::getpid()) +
                               path.extension().string());
}

void write_file_atomic(const std::filesystem::path& path, std::string_view data) {
  const std::filesystem::path tmp = temp_path_beside(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error("cannot open for writing", path.string());
    out.write(data.data(), static_cast<std::streamsize>(data.size()));
    out.close();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw Failure("cannot write (disk full?)", path.string());
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw Failure("cannot rename the temporary file into place", path.string());
  }
}

}  // namespace fapkit
