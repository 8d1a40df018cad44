#include "smbc/sim/barn.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <sstream>

#include "smbc/core/format.hpp"
#include "smbc/core/input_error.hpp"
#include "smbc/core/input_file.hpp"

namespace smbc::sim {

namespace {

// MovingAI maps are a few hundred cells a side; this bounds the circles of a world.
constexpr int kMaxMapSide = 4096;

[[noreturn]] void fail_line(const std::string& file, std::size_t line, const std::string& problem) {
  core::fail_file(file, "line " + std::to_string(line) + ": " + problem);
}

// "NAME VALUE" of the header, VALUE an integer in 1..kMaxMapSide.
int header_number(const std::string& file, std::size_t line_no, const std::string& line, const std::string& name) {
  std::istringstream in(line);
  std::string word;
  long long value = 0;
  std::string rest;
  if (!(in >> word) || word != name || !(in >> value) || (in >> rest))
    fail_line(file, line_no, "expected '" + name + " N', got '" + core::quoted_value(line) + "'");
  if (value < 1 || value > kMaxMapSide)
    fail_line(file, line_no,
                   name + " must be in 1.." + std::to_string(kMaxMapSide) + ", got " + std::to_string(value));
  return static_cast<int>(value);
}

}  // namespace

MovingAiMap read_moving_ai_map(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::istringstream in(core::read_input_file(path, core::kMaxTextFileBytes));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  if (lines.size() < 4) core::fail_file(file, "not a MovingAI map: it needs 'type', 'height', 'width' and 'map' lines");
  if (lines[0].rfind("type ", 0) != 0)
    fail_line(file, 1, "expected 'type octile', got '" + core::quoted_value(lines[0]) + "'");
  MovingAiMap m;
  m.height = header_number(file, 2, lines[1], "height");
  m.width = header_number(file, 3, lines[2], "width");
  if (lines[3] != "map") fail_line(file, 4, "expected 'map', got '" + core::quoted_value(lines[3]) + "'");
  const auto rows = static_cast<std::size_t>(m.height);
  if (lines.size() - 4 < rows)
    core::fail_file(file, "has " + std::to_string(lines.size() - 4) + " map rows, its header says " +
                              std::to_string(m.height));
  for (std::size_t r = 0; r < rows; ++r) {
    const std::string& row = lines[4 + r];
    if (row.size() != static_cast<std::size_t>(m.width))
      fail_line(file, 5 + r,
                     "a map row of " + std::to_string(row.size()) + " characters, the header says " +
                         std::to_string(m.width));
    // MovingAI: '.', 'G', 'S' passable; '@', 'O', 'T', 'W' not. BARN uses '@' and '.' only; any other
    // letter would be guessed at, so it is refused.
    const auto bad = row.find_first_not_of(".@");
    if (bad != std::string::npos)
      fail_line(file, 5 + r,
                     "character " + std::to_string(bad + 1) + " is '" + core::quoted_value(row.substr(bad, 1)) +
                         "'; a BARN map holds only '@' (obstacle) and '.' (free)");
    m.rows.push_back(row);
  }
  for (std::size_t r = 4 + rows; r < lines.size(); ++r)
    if (!lines[r].empty()) fail_line(file, r + 1, "text after the map's last row");
  return m;
}

World barn_world(const MovingAiMap& map, const BarnTask& task) {
  World w;
  for (int j = 0; j < map.height; ++j)
    for (int i = 0; i < map.width; ++i)
      if (map.blocked(i, j)) w.obstacles.push_back(Circle{task.origin + task.cell * Vec2(i, j), task.obstacle_radius});
  // No walls: a margin of 2 m around the map, the start and the goal, for the plot and the checks.
  const double margin = 2.0;
  const Vec2 lo = task.origin - Vec2::Constant(task.cell / 2.0);
  const Vec2 hi = lo + task.cell * Vec2(map.width, map.height);
  w.arena.walls = false;
  w.arena.xmin = std::min({lo.x(), task.start.x(), task.goal.x()}) - margin;
  w.arena.ymin = std::min({lo.y(), task.start.y(), task.goal.y()}) - margin;
  w.arena.xmax = std::max({hi.x(), task.start.x(), task.goal.x()}) + margin;
  w.arena.ymax = std::max({hi.y(), task.start.y(), task.goal.y()}) + margin;
  return w;
}

Scenario barn_scenario(const Scenario& base, const MovingAiMap& map, const std::string& name, const BarnTask& task) {
  Scenario s = base;
  s.name = name;
  s.description = "BARN world " + name;
  s.world = barn_world(map, task);
  s.duration = task.duration;
  s.controller.goal_tolerance = task.success_radius;
  RobotSpec robot = base.robots.empty() ? RobotSpec{} : base.robots.front();
  robot.name = "jackal";
  robot.start = {task.start.x(), task.start.y(), std::numbers::pi / 2.0};
  robot.goal = task.goal;
  s.robots = {robot};
  return s;
}

double barn_metric(bool success, double time_s, double optimal_time_s) {
  if (!success) return 0.0;
  return optimal_time_s / std::clamp(time_s, 2.0 * optimal_time_s, 8.0 * optimal_time_s);
}

std::map<int, double> read_barn_path_lengths(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::istringstream in(core::read_input_file(path, core::kMaxTextFileBytes));
  std::string line;
  std::map<int, double> lengths;
  for (std::size_t no = 1; std::getline(in, line); ++no) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (no == 1) {
      if (line.rfind("world,", 0) != 0)
        fail_line(file, 1, "expected the header 'world,n_points,path_length_m...', got '" +
                                              core::quoted_value(line) + "'");
      continue;
    }
    if (line.empty()) continue;
    std::istringstream fields(line);
    std::string world, points, length;
    std::getline(fields, world, ',');
    std::getline(fields, points, ',');
    std::getline(fields, length, ',');
    char* end = nullptr;
    const long w = std::strtol(world.c_str(), &end, 10);
    const bool world_ok = !world.empty() && *end == '\0' && w >= 0 && w < 1'000'000;
    const double len = std::strtod(length.c_str(), &end);
    const bool length_ok = !length.empty() && *end == '\0' && std::isfinite(len) && len > 0.0;
    if (!world_ok || !length_ok)
      fail_line(file, no, "expected 'WORLD,N,LENGTH_M,...' with a positive length, got '" +
                                             core::quoted_value(line) + "'");
    if (!lengths.emplace(static_cast<int>(w), len).second)
      fail_line(file, no, "world " + std::to_string(w) + " is listed twice");
  }
  return lengths;
}

}  // namespace smbc::sim
