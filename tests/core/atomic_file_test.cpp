#include "smbc/core/atomic_file.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <random>
#include <sstream>
#include <vector>

#include "smbc/core/input_error.hpp"

namespace smbc::core {
namespace {

namespace fs = std::filesystem;

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device rd;
    dir_ = fs::temp_directory_path() / ("smbc_atomic_file_" + std::to_string(rd()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string read(const fs::path& p) const {
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  std::size_t entries() const { return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir_), {})); }
  fs::path dir_;
};

TEST_F(AtomicFileTest, NothingAppearsUntilCommit) {
  {
    AtomicFile f(dir_ / "a.txt");
    f.stream() << "half";
    EXPECT_FALSE(fs::exists(dir_ / "a.txt"));
  }  // not committed: the temporary file goes too
  EXPECT_EQ(entries(), 0u);
  write_file_atomically(dir_ / "a.txt", "whole\n");
  EXPECT_EQ(read(dir_ / "a.txt"), "whole\n");
  EXPECT_EQ(entries(), 1u);
}

// One target that cannot be replaced (a folder) fails the set before any file is renamed.
TEST_F(AtomicFileTest, CommitAllIsAllOrNothing) {
  fs::create_directories(dir_ / "b.txt");
  AtomicFile a(dir_ / "a.txt"), b(dir_ / "b.txt");
  a.stream() << "a";
  b.stream() << "b";
  EXPECT_THROW(AtomicFile::commit_all({&a, &b}), std::runtime_error);
  EXPECT_FALSE(fs::exists(dir_ / "a.txt"));
}

TEST_F(AtomicFileTest, OutputFolderErrorsNameTheArgument) {
  EXPECT_NO_THROW(make_output_dir(dir_ / "x" / "y"));
  EXPECT_TRUE(fs::is_directory(dir_ / "x" / "y"));
  std::ofstream(dir_ / "file") << "";
  try {
    make_output_dir(dir_ / "file", "--report");
    FAIL() << "a file was accepted as a folder";
  } catch (const InputError& e) {
    EXPECT_EQ(e.argument_name(), "--report");
  }
}

// What a run killed by SIGKILL leaves: temporary files and folders named by its PID. The next run
// into the folder removes them; a live process's, and files that only look alike, stay.
TEST_F(AtomicFileTest, TheNextRunRemovesTheTempFilesOfAKilledRun) {
  // A PID that no longer runs: a child that has exited and been reaped.
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  const std::string dead = std::to_string(child), alive = std::to_string(::getppid());
  // A user's own "notes.tmp2024.txt" is not ours: it stays, whatever process 2024 is.
  for (const std::string& name : std::vector<std::string>{"log.csv.tmp.smbc" + dead, "doors.tmp.smbc" + dead + ".mp4",
                                                          "summary.json.tmp.smbc" + alive, "notes.tmp",
                                                          "notes.tmp" + dead + ".txt", "keep.txt"})
    std::ofstream(dir_ / name) << "x";
  fs::create_directories(dir_ / ("frames.tmp.smbc" + dead));
  std::ofstream(dir_ / ("frames.tmp.smbc" + dead) / "frame_000000.png") << "x";
  make_output_dir(dir_);
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir_)) left.push_back(e.path().filename().string());
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"keep.txt", "notes.tmp", "notes.tmp" + dead + ".txt",
                                            "summary.json.tmp.smbc" + alive}));
  EXPECT_EQ(remove_stale_temp_files(dir_), 0u);
}

}  // namespace
}  // namespace smbc::core
