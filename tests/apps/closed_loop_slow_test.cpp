// The door scenario (paper Fig. 5) closed through the live path, as a user tries it with the two
// commands of the README: `smbc sim --serve` streams the 720p camera of datasets/scenarios/doors.yaml
// in real time and `smbc run` drives its robot with the sample's calibration and robots.yaml. The
// robot has to pass both doors: about 30 s of real time, so this file is labelled slow (run by
// scripts/test after the suite that stays under a minute, alone, so that the two processes have the
// machine's two cores).
#include <gtest/gtest.h>

#include "closed_loop.hpp"

namespace {

using namespace smbc;
namespace fs = std::filesystem;

TEST(DoorsClosedLoop, RobotPassesBothDoorsOverTheLiveStream) {
  if (SMBC_SANITIZED) GTEST_SKIP() << "real-time closed loop: not run under the sanitizers";
  const fs::path root = SMBC_SOURCE_DIR;
  const fs::path sample = root / "datasets/samples/doors";
  test::TempDir tmp;
  // --latency as the README's command gives it: the 720p stream adds about 50 ms.
  const auto loop = test::run_closed_loop(root / "datasets/scenarios/doors.yaml", sample / "camera.yaml",
                                          sample / "robots.yaml", tmp.path(), 0.08);
  EXPECT_EQ(loop.sim_exit, 0) << loop.sim_err;
  EXPECT_EQ(loop.run_exit, 130) << loop.run_err;
  ASSERT_TRUE(loop.sim.is_object() && loop.run.is_object()) << loop.sim_err << loop.run_err;
  EXPECT_TRUE(loop.sim["all_reached"].get<bool>()) << loop.sim.dump(2);
  EXPECT_FALSE(loop.sim["any_collision"].get<bool>()) << loop.sim.dump(2);
  // The scenario allows 90 s; with exact sensing the robot needs 33 s.
  EXPECT_LT(loop.sim["end_time_s"].get<double>(), 60.0);
  EXPECT_GT(loop.run["robots"][0]["detection_rate"].get<double>(), 0.8);
  std::cerr << "reached in " << loop.sim["end_time_s"] << " s; run: " << loop.run["frames"] << " frames, "
            << loop.run["dropped_frames"] << " dropped, latency p50 " << loop.run["latency_ms"]["p50"] << " ms, p99 "
            << loop.run["latency_ms"]["p99"] << " ms, detection rate " << loop.run["robots"][0]["detection_rate"]
            << "\n";
}

}  // namespace
