#include "smbc/io/command_json.hpp"

#include <limits>
#include <nlohmann/json.hpp>

namespace smbc::io {

namespace {

using Json = nlohmann::ordered_json;

// A number, or null for NaN (what dump() writes for a non-finite value).
bool read_number(const Json& object, const char* key, double& out) {
  const auto it = object.find(key);
  if (it == object.end()) return false;
  if (it->is_null()) {
    out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (!it->is_number()) return false;
  out = it->get<double>();
  return true;
}

bool read_string(const Json& object, const char* key, std::string& out) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_string()) return false;
  out = it->get<std::string>();
  return true;
}

}  // namespace

std::string to_json(const RobotCommand& c) {
  Json j;
  j["robot"] = c.robot;
  j["tag_id"] = c.tag_id;
  j["t"] = c.t;
  j["v"] = c.v;
  j["omega"] = c.omega;
  j["v_R"] = c.v_R;
  j["v_L"] = c.v_L;
  j["wheel_R"] = c.wheel_R;
  j["wheel_L"] = c.wheel_L;
  j["status"] = c.status;
  // Replace invalid UTF-8 in names rather than throw: a send must not fail on a robot's name.
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

std::optional<RobotCommand> command_from_json(std::string_view text) {
  const Json j = Json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return std::nullopt;  // also a parse error (discarded)
  RobotCommand c;
  if (!read_string(j, "robot", c.robot) || c.robot.empty() || !read_string(j, "status", c.status)) return std::nullopt;
  const auto id = j.find("tag_id");
  if (id == j.end() || !id->is_number_integer()) return std::nullopt;
  const auto id_value = id->get<long long>();
  if (id_value < std::numeric_limits<int>::min() || id_value > std::numeric_limits<int>::max()) return std::nullopt;
  c.tag_id = static_cast<int>(id_value);
  if (!read_number(j, "t", c.t) || !read_number(j, "v", c.v) || !read_number(j, "omega", c.omega) ||
      !read_number(j, "v_R", c.v_R) || !read_number(j, "v_L", c.v_L) || !read_number(j, "wheel_R", c.wheel_R) ||
      !read_number(j, "wheel_L", c.wheel_L))
    return std::nullopt;
  return c;
}

}  // namespace smbc::io
