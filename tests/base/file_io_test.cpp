// Whole-file reads: only regular files (a FIFO blocked info, import and convert forever).
#include "fapkit/base/file_io.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>

#include "error_message.h"

namespace fapkit {
namespace {

namespace fs = std::filesystem;

TEST(ReadFile, RefusesFifosAndDevicesAtOnce) {
  const fs::path fifo = fs::temp_directory_path() / ("fapkit_fifo_" + std::to_string(::getpid()));
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(test::message_of([&] { read_file(fifo); }),
            fifo.string() + ": is not a regular file (a FIFO, a device or a socket)");
  fs::remove(fifo);
  EXPECT_EQ(test::message_of([] { read_file("/dev/zero"); }),
            "/dev/zero: is not a regular file (a FIFO, a device or a socket)");
  const fs::path file = fs::temp_directory_path() / ("fapkit_file_" + std::to_string(::getpid()));
  write_file_atomic(file, "2.1 x 25 1\n");
  EXPECT_EQ(read_file(file), "2.1 x 25 1\n");
  fs::remove(file);
}

}  // namespace
}  // namespace fapkit
