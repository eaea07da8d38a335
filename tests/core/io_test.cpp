#include "socnav/core/io.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <vector>

#include "socnav/core/csv.h"
#include "error_of.h"
#include "socnav/core/error.h"
#include "socnav/core/names.h"
#include "socnav/core/output.h"
#include "socnav/core/sectioned_file.h"
#include "socnav/core/text.h"

namespace socnav {
namespace {

namespace fs = std::filesystem;
using socnav::testing::error_of;

TEST(PathNames, ALetterOrDigitThenLettersDigitsUnderscoresDotsAndDashes) {
  for (const std::string& good : std::vector<std::string>{"passing", "bc.10", "zara-1", "A_b.c-d", std::string(64, 'x')}) {
    EXPECT_EQ(socnav::path_name_problem(good), "") << good;
  }
  for (const std::string& bad : std::vector<std::string>{"", ".", "..", "../x", "a/b", "-x", "_x", "a b", std::string("a\0b", 3), std::string(65, 'x')}) {
    EXPECT_NE(socnav::path_name_problem(bad), "") << bad;
  }
}

TEST(PathNames, APathInsideAFolderStaysThereOrIsRefused) {
  EXPECT_EQ(socnav::path_inside("out", "trajectories/bc/passing_1.json"), "out/trajectories/bc/passing_1.json");
  EXPECT_EQ(socnav::path_inside("out/", "a/../b.json"), "out/b.json");
  for (const std::string bad : {"../x.json", "a/../../x.json", "/etc/passwd", "", "."}) {
    EXPECT_THROW(socnav::path_inside("out", bad), socnav::Error) << bad;
  }
}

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
// A writer killed inside write_file_atomically leaves NAME.tmp.PID; the next writer to
// lock the output removes it, and never a live process's.
TEST(OutputLock, TakingItRemovesTheTemporariesOfAKilledWriterOnly) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("socnav_stale_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);  // a pid that has ended
  const std::string dead = std::to_string(child), alive = std::to_string(::getpid());
  for (const std::string& name : {"summary.json.tmp." + dead, "summary.json.tmp." + alive, "data.h5.tmp." + dead,
                                  "other.h5.tmp." + dead, std::string("notes.tmp.txt")}) {
    write_file_atomically((dir / name).string(), "x");
  }
  { const OutputLock folder((dir / "eval").string(), OutputLock::Target::Folder); }
  { const OutputLock file((dir / "data.h5").string(), OutputLock::Target::File); }
  EXPECT_FALSE(std::filesystem::exists(dir / ("data.h5.tmp." + dead)));
  EXPECT_TRUE(std::filesystem::exists(dir / ("other.h5.tmp." + dead)));  // not this file's
  EXPECT_TRUE(std::filesystem::exists(dir / ("summary.json.tmp." + dead)));  // not inside the locked folder
  std::filesystem::rename(dir / ("summary.json.tmp." + dead), dir / "eval" / ("summary.json.tmp." + dead));
  std::filesystem::rename(dir / ("summary.json.tmp." + alive), dir / "eval" / ("summary.json.tmp." + alive));
  std::filesystem::rename(dir / "notes.tmp.txt", dir / "eval" / "notes.tmp.txt");
  { const OutputLock folder((dir / "eval").string(), OutputLock::Target::Folder); }
  EXPECT_FALSE(std::filesystem::exists(dir / "eval" / ("summary.json.tmp." + dead)));
  EXPECT_TRUE(std::filesystem::exists(dir / "eval" / ("summary.json.tmp." + alive)));
  EXPECT_TRUE(std::filesystem::exists(dir / "eval" / "notes.tmp.txt"));
  std::filesystem::remove_all(dir);
}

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

// what the pipeline asks of a stage's tables before it takes them as done
TEST(CsvTable, EveryRowAsWideAsTheHeaderQuotedCommasInside) {
  const fs::path dir = fs::temp_directory_path() / "socnav_csv_table_test";
  fs::remove_all(dir);
  const std::string path = (dir / "episodes.csv").string();
  write_file_atomically(path, "policy,scenario,seed\n\"bc, v2\",passing,3\n\"say \"\"hi\"\"\",x,4\n");
  EXPECT_NO_THROW(check_csv_table(path));
  write_file_atomically(path, "policy,scenario,seed\nbc,passing,3\nbc,pass");
  EXPECT_EQ(error_of([&] { check_csv_table(path); }), path + ": line 3 has 2 fields where the header has 3");
  write_file_atomically(path, "policy,scenario,seed\n\"bc,passing,3\n");
  EXPECT_EQ(error_of([&] { check_csv_table(path); }), path + ": line 2 has an unclosed quote where the header has 3");
  write_file_atomically(path, "");
  EXPECT_EQ(error_of([&] { check_csv_table(path); }), path + ": not a CSV table (no header line)");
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

/// In a child process: writes 100 kB under a 4 kB file size limit, prints the error and
/// exits 0 if the old content stayed.
[[noreturn]] void write_over_the_size_limit(const std::string& path) {
  std::signal(SIGXFSZ, SIG_IGN);
  const rlimit limit{4096, 4096};
  setrlimit(RLIMIT_FSIZE, &limit);
  try {
    write_file_atomically(path, std::string(100000, 'x'));
  } catch (const Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    std::exit(read_file(path) == "precious" ? 0 : 1);
  }
  std::exit(2);
}

// a file size limit (ulimit -f) with SIGXFSZ ignored makes write() fail with EFBIG, as a
// full disk makes it fail with ENOSPC: one message naming the file and the cause, the old
// file kept and no temporary left
TEST(AtomicWrite, AWriteOverTheFileSizeLimitNamesTheFileAndKeepsTheOldOne) {
  const fs::path dir = fs::temp_directory_path() / "socnav_io_limit";
  fs::remove_all(dir);
  const std::string path = (dir / "out.bin").string();
  write_file_atomically(path, "precious");
  EXPECT_EXIT(write_over_the_size_limit(path), ::testing::ExitedWithCode(0), "out.bin: cannot write: File too large");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

TEST(ReadFile, RefusesDevicesFoldersAndFilesOverTheLimit) {
  EXPECT_EQ(error_of([] { read_file("/dev/zero"); }), "/dev/zero: is not a regular file");
  const fs::path dir = fs::temp_directory_path() / "socnav_io_read";
  fs::remove_all(dir);
  const std::string path = (dir / "big.yaml").string();
  write_file_atomically(path, std::string(2000, 'a'));
  EXPECT_EQ(read_file(path, 2000).size(), 2000u);
  EXPECT_EQ(error_of([&] { read_file(path, 1999); }),
            path + ": is 2000 bytes, more than the 1999 this kind of file may have");
  EXPECT_EQ(error_of([&] { read_file(dir.string()); }), dir.string() + ": is a folder, not a file");
  EXPECT_EQ(error_of([&] { read_file((dir / "none").string()); }), (dir / "none").string() + ": no such file");
  fs::remove_all(dir);
}

TEST(SectionedFile, RoundTripAndEveryCutOrChangedByteIsRefused) {
  const SectionedFileKind kind{"socnav-test", 3, {"meta", "data"}, "test file", "not a test file", "write it again"};
  const std::string file = sectioned_file("socnav-test", 3, {{"meta", "a: 1\n"}, {"data", std::string("\0\n\xff", 3)}});
  const std::string head = "socnav-test\nformat_version 3\nmeta_bytes 5\na: 1\n\ndata_bytes 3\n";
  EXPECT_EQ(file.substr(0, head.size()), head);
  EXPECT_EQ(read_sectioned_file(file, kind, "f"), (std::vector<std::string>{"a: 1\n", std::string("\0\n\xff", 3)}));
  for (std::size_t cut = 0; cut < file.size(); ++cut) {
    EXPECT_THROW(read_sectioned_file(file.substr(0, cut), kind, "f"), Error) << "cut at " << cut;
  }
  for (std::size_t at = 0; at < file.size(); ++at) {
    std::string changed = file;
    changed[at] = char(changed[at] ^ 0x20);
    EXPECT_THROW(read_sectioned_file(changed, kind, "f"), Error) << "byte " << at;
  }
  EXPECT_EQ(error_of([&] { read_sectioned_file("other\n", kind, "f"); }), "f: not a test file");
  EXPECT_EQ(error_of([&] { read_sectioned_file(sectioned_file("socnav-test", 4, {}), kind, "f"); }),
            "f: test file format version 4, this socnav reads version 3 (write it again)");
  EXPECT_NE(error_of([&] { read_sectioned_file(file + "x", kind, "f"); }).find("f: test file is corrupt (bytes after"),
            std::string::npos);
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
