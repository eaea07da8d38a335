#include "socnav/core/io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "socnav/core/csv.h"
#include "socnav/core/error.h"
#include "socnav/core/text.h"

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

// metrics.csv of BC and GAIL: what was not measured (NaN) or blew up (inf) is an empty cell
TEST(NumbersCsv, NineDigitsAndEmptyCellsForWhatIsNotFinite) {
  const fs::path dir = fs::temp_directory_path() / "socnav_csv_test";
  fs::remove_all(dir);
  const std::string path = (dir / "metrics.csv").string();
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  write_numbers_csv(path, {"iteration", "loss", "ratio"}, {{0, nan, 1}, {1, 0.123456789012, inf}});
  EXPECT_EQ(read_file(path), "iteration,loss,ratio\n0,,1\n1,0.123456789,\n");
  EXPECT_THROW(write_numbers_csv(path, {"a", "b"}, {{1}}), Error);
  EXPECT_EQ(read_file(path), "iteration,loss,ratio\n0,,1\n1,0.123456789,\n") << "a refused table leaves the old file";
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

TEST(ExactNumber, ShortestTextThatReadsBackExactly) {
  EXPECT_EQ(exact_number(0.26), "0.26");
  EXPECT_EQ(exact_number(0.104), "0.104");
  EXPECT_EQ(exact_number(3.0), "3");
  EXPECT_EQ(exact_number(-1.0), "-1");
  for (const double v : {0.1 + 0.2, 1.0 / 3.0, 1e-300, 12345.678901234567}) EXPECT_EQ(std::stod(exact_number(v)), v);
}

}  // namespace
}  // namespace socnav
