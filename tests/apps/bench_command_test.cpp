// End-to-end tests of `smbc bench barn`: on a few of the BARN test worlds when ../shared/data is
// present (it skips with a message when it is not), the two outputs agree with each other and
// with the task's rules; on an empty world of our own, the run succeeds in the time it must take.
#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <thread>
#include <nlohmann/json.hpp>
#include <string>

#include "child_process.hpp"
#include "test_support.hpp"

namespace {

using namespace smbc::test;
namespace fs = std::filesystem;

const fs::path kBarn = fs::path(SMBC_SOURCE_DIR) / "../shared/data/barn";

nlohmann::json summary_of(const fs::path& dir) { return nlohmann::json::parse(read_text(dir / "summary.json")); }

}  // namespace

TEST(BenchBarn, ResultsAndSummaryAgreeOnDatasetWorlds) {
  if (!fs::is_directory(kBarn / "maps_filled")) GTEST_SKIP() << "external data not present: " << kBarn;
  TempDir out;
  const RunResult r = run("bench barn --maps " + quote((kBarn / "maps_filled").string()) +
                          " --worlds 0,6,12,18 --out " + quote(out.path().string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(entries(out.path()), (std::vector<std::string>{"results.csv", "summary.json"}));
  const Table t = read_table(out.path() / "results.csv");
  EXPECT_EQ(t.columns, (std::vector<std::string>{"world", "success", "collided", "timeout", "time_s", "path_length_m",
                                                 "metric"}));
  ASSERT_EQ(t.rows.size(), 4u);
  double successes = 0, collisions = 0, metric = 0;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    EXPECT_EQ(t.cell(i, "world"), std::to_string(6 * i));
    // Exactly one outcome per world.
    EXPECT_EQ(t.number(i, "success") + t.number(i, "collided") + t.number(i, "timeout"), 1.0) << "world " << 6 * i;
    EXPECT_LE(t.number(i, "time_s"), 100.0);
    EXPECT_GT(t.number(i, "path_length_m"), 0.0);
    // Success means a positive metric, at most 0.5 (t clipped at 2 t_opt); failure scores 0.
    if (t.number(i, "success") == 1.0) {
      EXPECT_GT(t.number(i, "metric"), 0.0);
      EXPECT_LE(t.number(i, "metric"), 0.5);
      // Within 1 m of a goal 10 m from the start: the path is at least 9 m.
      EXPECT_GE(t.number(i, "path_length_m"), 9.0);
    } else {
      EXPECT_EQ(t.number(i, "metric"), 0.0);
    }
    successes += t.number(i, "success");
    collisions += t.number(i, "collided");
    metric += t.number(i, "metric");
  }
  const nlohmann::json s = summary_of(out.path());
  EXPECT_EQ(s["worlds_run"], 4);
  EXPECT_EQ(s["interrupted"], false);
  EXPECT_DOUBLE_EQ(s["success_rate"].get<double>(), successes / 4);
  EXPECT_DOUBLE_EQ(s["collision_rate"].get<double>(), collisions / 4);
  EXPECT_NEAR(s["mean_metric"].get<double>(), metric / 4, 1e-5);
  EXPECT_EQ(s["robot"]["body_radius_m"], 0.25);
  EXPECT_EQ(s["sensor"]["rays"], 360);
  EXPECT_NE(r.out.find("4/4 worlds"), std::string::npos) << r.out;
}

// A world of our own in the dataset's layout, empty: a free run of 9 m to the 1 m circle at 0.5 m/s.
TEST(BenchBarn, AnEmptyWorldSucceedsInAboutTwentySeconds) {
  TempDir d;
  fs::create_directories(d.path() / "maps");
  fs::create_directories(d.path() / "paths");
  write_text(d.path() / "maps" / "barn_000.map", "type octile\nheight 1\nwidth 30\nmap\n" + std::string(30, '.') + "\n");
  write_text(d.path() / "paths" / "path_lengths.csv", "world,n,len\n0,2,10.0\n");
  const RunResult r = run("bench barn --maps " + quote((d.path() / "maps").string()) + " --jobs 1 --out " +
                          quote((d.path() / "out").string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table t = read_table(d.path() / "out" / "results.csv");
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.cell(0, "success"), "1");
  // 9 m to the 1 m circle at 0.5 m/s plus the ramp: 18-20 s; the metric is t_opt (5 s) / t.
  EXPECT_GT(t.number(0, "time_s"), 18.0);
  EXPECT_LT(t.number(0, "time_s"), 20.5);
  EXPECT_NEAR(t.number(0, "metric"), 5.0 / t.number(0, "time_s"), 1e-4);
  EXPECT_NEAR(t.number(0, "path_length_m"), 9.0, 0.05);
}

// SIGINT in the middle of a batch: exit 130, the worlds finished are written (their rows and the
// summary agree, marked interrupted), and no temporary file is left.
TEST(BenchBarn, SigintWritesTheWorldsFinished) {
  TempDir d;
  fs::create_directories(d.path() / "maps");
  fs::create_directories(d.path() / "paths");
  std::string lengths = "world,n,len\n";
  const int worlds = 400;  // about 0.1 s each in release: far more than the wait below
  for (int w = 0; w < worlds; ++w) {
    char name[32];
    std::snprintf(name, sizeof name, "barn_%03d.map", w);
    write_text(d.path() / "maps" / name, "type octile\nheight 1\nwidth 30\nmap\n" + std::string(30, '.') + "\n");
    lengths += std::to_string(w) + ",2,10.0\n";
  }
  write_text(d.path() / "paths" / "path_lengths.csv", lengths);
  const fs::path out = d.path() / "out";
  Child c = spawn("bench barn --maps " + quote((d.path() / "maps").string()) + " --out " + quote(out.string()),
                  d.path() / "stdout.txt", d.path() / "stderr.txt");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ::kill(c.pid(), SIGINT);
  EXPECT_EQ(c.wait_exit(), 130) << read_text(d.path() / "stderr.txt");
  const nlohmann::json s = summary_of(out);
  EXPECT_EQ(s["interrupted"], true);
  EXPECT_EQ(s["worlds_planned"], worlds);
  EXPECT_LT(s["worlds_run"].get<int>(), worlds);
  EXPECT_EQ(read_table(out / "results.csv").rows.size(), s["worlds_run"].get<std::size_t>());
  expect_no_temp_files(out);
}

// A small suite end to end: one row per episode, the halves (even episodes tuned on, odd held out)
// add up to the whole, and the same seed gives the same results.
TEST(BenchSuite, RowsHalvesAndSeeds) {
  TempDir d;
  const auto suite = [&](const std::string& name, const std::string& extra) {
    return run("bench suite swaps --count 6 --jobs 2 --out " + quote((d.path() / name).string()) + " " + extra);
  };
  const RunResult a = suite("a", "--seed 4"), b = suite("b", "--seed 4");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(read_text(d.path() / "a" / "results.csv"), read_text(d.path() / "b" / "results.csv"));
  const Table t = read_table(d.path() / "a" / "results.csv");
  ASSERT_EQ(t.rows.size(), 6u);
  const nlohmann::json s = summary_of(d.path() / "a");
  EXPECT_EQ(s["benchmark"], "suite swaps");
  EXPECT_EQ(s["tune"]["episodes"], 3);
  EXPECT_EQ(s["held_out"]["episodes"], 3);
  double successes = 0, even = 0;
  for (std::size_t i = 0; i < 6; ++i) {
    successes += t.number(i, "success");
    if (i % 2 == 0) even += t.number(i, "success");
  }
  EXPECT_DOUBLE_EQ(s["success_rate"].get<double>(), successes / 6);
  EXPECT_DOUBLE_EQ(s["tune"]["success_rate"].get<double>(), even / 3);
  if (successes > 0) {
    EXPECT_GE(s["mean_path_ratio"].get<double>(), 0.9);  // about the straight line at least
  }
}
