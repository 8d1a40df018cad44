// A seeded mutation fuzzer for the project's readers: each target's corpus (files from datasets/,
// or spec strings) is mutated (bytes flipped, inserted, deleted, duplicated; tokens that readers
// trip on spliced in: numbers at the edges of double, YAML syntax, anchors, tags) and handed to
// the reader. The contract: a reader either accepts the input or throws core::InputError. Any
// other exception, a sanitizer report or a crash (the process dies) is a failure; so is one input
// that takes more than --slow-seconds (1 s), and one that takes ten times that ends the run (under
// the sanitizers, on a loaded machine, OpenCV's parser was seen to stall for 10 s: ctest gives
// the sanitized build 30 s).
//
//   smbc_fuzz --source DIR [--target NAME] [--iterations N] [--seed S] [--slow-seconds S]
//
// ctest runs a short run of every target (tests/CMakeLists.txt); bench/README.md has the long one.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <opencv2/core.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "smbc/calibration/camera_model.hpp"
#include "smbc/calibration/floor_pose.hpp"
#include "smbc/calibration/intrinsics.hpp"
#include "smbc/core/input_error.hpp"
#include "smbc/sim/grid_map.hpp"
#include "smbc/sim/scenario.hpp"
#include "video_arguments.hpp"

namespace fs = std::filesystem;

namespace {

// An input that does not return within ten times --slow-seconds is a hang: said, and the process
// ends (the input is left in the work folder, input.yaml, for the file targets).
void on_alarm(int) {
  static const char msg[] = "smbc_fuzz: an input did not return (a hang); it is the work folder's input.yaml\n";
  [[maybe_unused]] const auto n = ::write(STDERR_FILENO, msg, sizeof msg - 1);
  ::_exit(1);
}

const std::vector<std::string> kTokens = {
    "-1", "0", "1e308", "-1e308", "1e-320", ".nan", ".inf", "-.inf", "999999999999", "2147483648", "0x7f", "1e6",
    "[", "]", "{", "}", ": ", "- ", "\n", "  ", "'", "\"", "&a ", "*a", "!!binary ", "~", "null", "? ", ",", "#",
    "[[0, 0], [1, 1], [1, 0], [0, 1]]", "{a: 1}", "x", ":", "100000x100000", "16x16"};

struct Target {
  std::string name;
  std::vector<std::string> seeds;                // the corpus
  std::function<void(const std::string&)> read;  // one input; throws InputError for bad input
};

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string mutate(std::string s, std::mt19937_64& rng) {
  auto pick = [&](std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(rng() % n); };
  const int ops = 1 + static_cast<int>(rng() % 4);
  for (int k = 0; k < ops; ++k) {
    const std::size_t at = pick(s.size() + 1);
    switch (rng() % 6) {
      case 0:
        if (!s.empty()) s[pick(s.size())] ^= static_cast<char>(1u << (rng() % 8));
        break;
      case 1: s.insert(at, 1, static_cast<char>(rng() % 256)); break;
      case 2: s.erase(at, pick(16) + 1); break;
      case 3: {  // duplicate a range
        const std::size_t len = std::min<std::size_t>(pick(64) + 1, s.size() - std::min(at, s.size()));
        s.insert(at, s.substr(at, len));
        break;
      }
      case 4: s.insert(at, kTokens[pick(kTokens.size())]); break;
      default: {  // a number replaced by a token
        const std::size_t d = s.find_first_of("0123456789", at);
        if (d == std::string::npos) break;
        const std::size_t e = s.find_first_not_of("0123456789.e-", d);
        s.replace(d, (e == std::string::npos ? s.size() : e) - d, kTokens[pick(12)]);
      }
    }
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path source;
  std::string only;
  long iterations = 1000;
  std::uint64_t seed = 1;
  double slow_seconds = 1.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--source") source = v;
    else if (a == "--target") only = v;
    else if (a == "--iterations") iterations = std::stol(v);
    else if (a == "--seed") seed = std::stoull(v);
    else if (a == "--slow-seconds") slow_seconds = std::stod(v);
    else {
      std::cerr << "smbc_fuzz: unknown argument " << a << "\n";
      return 2;
    }
  }
  if (source.empty() || !fs::is_directory(source / "datasets")) {
    std::cerr << "smbc_fuzz: --source must be the project's folder (with datasets/)\n";
    return 2;
  }
  const fs::path data = source / "datasets";
  const fs::path work = fs::temp_directory_path() / ("smbc_fuzz_" + std::to_string(::getpid()));
  fs::create_directories(work);
  // Relative names in the corpus (maps/rooms.yaml, the map's image) resolve beside the input.
  std::error_code ec;
  fs::create_directory_symlink(data / "maps", work / "maps", ec);
  fs::copy_file(data / "maps" / "rooms.pgm", work / "rooms.pgm", ec);
  const fs::path input = work / "input.yaml";

  auto files = [&](const fs::path& dir, const std::string& ext) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ext) out.push_back(read_file(e.path()));
    return out;
  };
  auto from_file = [&](std::function<void(const fs::path&)> reader) {
    return [reader, input](const std::string& text) {
      std::ofstream(input, std::ios::binary) << text;
      reader(input);
    };
  };
  const cv::Mat blank(64, 64, CV_8UC3, cv::Scalar::all(128));
  std::vector<Target> targets = {
      {"scenario", files(data / "scenarios", ".yaml"), from_file([](const fs::path& p) {
         smbc::sim::validate_scenario(smbc::sim::load_scenario(p));
       })},
      {"map", files(data / "maps", ".yaml"), from_file([](const fs::path& p) { smbc::sim::load_ros_map(p); })},
      {"calibration", {read_file(data / "samples" / "doors" / "camera.yaml")},
       from_file([](const fs::path& p) { smbc::calibration::load_calibration_yaml(p); })},
      {"floor_tags", files(data / "calibration", ".yaml"),
       from_file([](const fs::path& p) { smbc::calibration::load_floor_tags(p); })},
      {"robots", {read_file(data / "samples" / "doors" / "robots.yaml")},
       from_file([](const fs::path& p) { smbc::sim::load_robots_yaml(p); })},
      {"board", {"chessboard:9x6:0.025", "charuco:5x7:0.04:0.03", "charuco:5x7:0.04:0.03:DICT_5X5_100"},
       [&blank](const std::string& text) {
         smbc::calibration::BoardView view;
         try {
           smbc::calibration::detect_board(blank, smbc::calibration::parse_board(text), view);
         } catch (const std::invalid_argument& e) {  // parse_board's own bad input, as the CLI reads it
           if (!dynamic_cast<const smbc::core::InputError*>(&e)) throw smbc::core::InputError("", "--board", e.what());
           throw;
         }
       }},
      {"size", {"1280x720", "640x480"}, [](const std::string& text) { smbc::apps::parse_size(text); }},
  };
  std::signal(SIGALRM, on_alarm);
  std::mt19937_64 rng(seed);
  int failures = 0;
  for (const auto& t : targets) {
    if (!only.empty() && t.name != only) continue;
    long accepted = 0, refused = 0;
    double slowest = 0.0;
    for (long i = 0; i < iterations; ++i) {
      const std::string in = mutate(t.seeds[static_cast<std::size_t>(rng() % t.seeds.size())], rng);
      const auto start = std::chrono::steady_clock::now();
      ::alarm(static_cast<unsigned>(std::ceil(10.0 * slow_seconds)));
      try {
        t.read(in);
        ++accepted;
      } catch (const smbc::core::InputError&) {
        ++refused;
      } catch (const std::exception& e) {
        ++failures;
        std::cerr << t.name << " #" << i << ": " << typeid(e).name() << ": " << e.what() << "\n";
        std::ofstream(work.parent_path() / ("smbc_fuzz_failure_" + t.name + "_" + std::to_string(i)), std::ios::binary)
            << in;
      }
      ::alarm(0);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      slowest = std::max(slowest, s);
      if (s > slow_seconds) {
        ++failures;
        std::cerr << t.name << " #" << i << ": took " << s << " s\n";
      }
    }
    std::cout << t.name << ": " << iterations << " inputs, " << accepted << " accepted, " << refused
              << " refused, slowest " << slowest * 1e3 << " ms\n";
  }
  fs::remove_all(work, ec);
  if (failures) std::cerr << failures << " failures (inputs saved beside the work folder)\n";
  return failures ? 1 : 0;
}
