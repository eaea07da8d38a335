#include "socnav/core/io.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "socnav/core/error.h"

namespace socnav {
namespace {

namespace fs = std::filesystem;

TEST(AtomicWrite, ReplacesContentAndLeavesNoTemporary) {
  const fs::path dir = fs::temp_directory_path() / "socnav_io_test";
  fs::remove_all(dir);
  const std::string path = (dir / "sub" / "out.txt").string();
  write_file_atomically(path, "first");
  write_file_atomically(path, "second");
  EXPECT_EQ(read_file(path), "second");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir / "sub"), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

TEST(AtomicWrite, FailedWriteKeepsTheOldFile) {
  const fs::path dir = fs::temp_directory_path() / "socnav_io_test2";
  fs::remove_all(dir);
  const std::string path = (dir / "out.txt").string();
  write_file_atomically(path, "precious");
  EXPECT_THROW(replace_file_atomically(path,
                                       [](const std::string& tmp) {
                                         write_file_atomically(tmp, "half");
                                         throw Error("interrupted");
                                       }),
               Error);
  EXPECT_EQ(read_file(path), "precious");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace socnav
