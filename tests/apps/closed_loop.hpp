// The live path closed on one machine, as two processes: `smbc sim SCENARIO --serve` plays the
// table in real time, streaming its camera as RTP/JPEG over loopback UDP and driving its robots
// from the commands it gets on UDP; `smbc run --camera` reads that stream as a live source and
// sends the commands. Once the table ends (its robots reached their goals, or its duration) the
// stream stops: the watchdog zeroes the robots, then a SIGINT ends smbc run.
#pragma once

#include <chrono>
#include <csignal>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "child_process.hpp"

namespace smbc::test {

struct ClosedLoop {
  int sim_exit = -1, run_exit = -1;
  std::string sim_err, run_err;
  nlohmann::json sim, run;  // the two summary.json
};

// CALIB and ROBOTS are the table's camera.yaml and robots.yaml (as `smbc synth` writes them);
// LATENCY is what the stream adds before a frame reaches smbc run (render, JPEG, RTP, decode).
inline ClosedLoop run_closed_loop(const fs::path& scenario, const fs::path& calib, const fs::path& robots,
                                  const fs::path& dir, double latency) {
  const int video = free_port(SOCK_DGRAM), commands = free_port(SOCK_DGRAM);
  const std::string serve = "appsrc ! videoconvert ! video/x-raw,format=I420 ! jpegenc ! rtpjpegpay ! udpsink "
                            "host=127.0.0.1 sync=false port=" + std::to_string(video);
  const std::string camera = "udpsrc port=" + std::to_string(video) +
                             " buffer-size=4000000 caps=\"application/x-rtp,media=video,encoding-name=JPEG,payload=26,"
                             "clock-rate=90000\" ! rtpjpegdepay ! jpegdec ! videoconvert ! video/x-raw,format=BGR ! "
                             "appsink sync=false drop=true max-buffers=1";
  const std::string link = "udp://127.0.0.1:" + std::to_string(commands);
  Child table = spawn("sim " + quote(scenario.string()) + " --out " + quote((dir / "sim").string()) + " --serve " +
                          quote(serve) + " --listen " + link,
                      dir / "sim.out", dir / "sim.err");
  Child run = spawn("run --camera " + quote(camera) + " --latency " + std::to_string(latency) + " --calib " +
                        quote(calib.string()) + " --config " + quote(robots.string()) + " --out " +
                        quote((dir / "run").string()) + " --no-window --send " + link,
                    dir / "run.out", dir / "run.err");
  ClosedLoop r;
  r.sim_exit = table.wait_exit();
  // More than the watchdog's 0.5 s: it zeroes the robots before the SIGINT.
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  ::kill(run.pid(), SIGINT);
  r.run_exit = run.wait_exit();
  r.sim_err = read_text(dir / "sim.err");
  r.run_err = read_text(dir / "run.err");
  if (fs::exists(dir / "sim/summary.json")) r.sim = nlohmann::json::parse(read_text(dir / "sim/summary.json"));
  if (fs::exists(dir / "run/summary.json")) r.run = nlohmann::json::parse(read_text(dir / "run/summary.json"));
  return r;
}

}  // namespace smbc::test
