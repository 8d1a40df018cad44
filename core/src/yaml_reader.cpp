#include "smbc/core/yaml_reader.hpp"

#include "smbc/core/format.hpp"
#include "smbc/core/input_file.hpp"

#include <cmath>

namespace smbc::core {

YAML::Node load_yaml_file(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string text = read_input_file(path, kMaxTextFileBytes);
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail_file(file, "not valid YAML: " + e.msg + " (line " + std::to_string(e.mark.line + 1) + ")");
  }
}

std::string index_key(const std::string& key, std::size_t i) { return key + "[" + std::to_string(i) + "]"; }

Eigen::Vector2d read_point(const YAML::Node& n, const std::string& file, const std::string& key) {
  if (!n.IsSequence() || n.size() != 2) fail_key(file, key, "must be a point [x, y] in metres");
  return {as_number(n[0], file, key + "[0]"), as_number(n[1], file, key + "[1]")};
}

std::vector<Eigen::Vector2d> read_points(const YAML::Node& n, const std::string& file, const std::string& key,
                                         std::size_t min_count) {
  if (!n.IsSequence() || n.size() < min_count)
    fail_key(file, key, "must be a list of at least " + std::to_string(min_count) + " points [x, y]");
  std::vector<Eigen::Vector2d> pts;
  for (std::size_t i = 0; i < n.size(); ++i) pts.push_back(read_point(n[i], file, index_key(key, i)));
  return pts;
}

double as_number(const YAML::Node& n, const std::string& file, const std::string& key) {
  if (!n.IsScalar()) fail_key(file, key, "must be a number");
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail_key(file, key, "must be a number, got '" + quoted_value(n.Scalar()) + "'");
  }
  if (!std::isfinite(v)) fail_key(file, key, "must be a finite number, got '" + quoted_value(n.Scalar()) + "'");
  return v;
}

MapReader::MapReader(const YAML::Node& node, std::string path, std::string file)
    : node_(node), path_(std::move(path)), file_(std::move(file)) {
  if (!node_.IsMap()) {
    if (path_.empty()) fail_file(file_, "must be a YAML map of keys");
    fail_key(file_, path_, "must be a map of keys");
  }
  // yaml-cpp keeps a repeated key and reads the first: refused, as are keys that are not names.
  std::set<std::string> seen;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) {
      if (path_.empty()) fail_file(file_, "a key is a map or a list, not a name");
      fail_key(file_, path_, "a key is a map or a list, not a name");
    }
    const std::string& k = kv.first.Scalar();
    if (!seen.insert(k).second) fail_key(file_, key_path(quoted_value(k).c_str()), "is given twice");
  }
}

std::string MapReader::key_path(const char* key) const { return path_.empty() ? key : path_ + "." + key; }

void MapReader::fail(const char* key, const std::string& what) const { fail_key(file_, key_path(key), what); }

bool MapReader::has(const char* key) const { return bool(node_[key]); }

YAML::Node MapReader::optional_node(const char* key) {
  used_.insert(key);
  const YAML::Node n = node_[key];
  if (n && n.IsNull()) return YAML::Node();
  return n;
}

YAML::Node MapReader::node(const char* key) {
  YAML::Node n = optional_node(key);
  if (!n) fail(key, "is required");
  return n;
}

double MapReader::number(const char* key) { return as_number(node(key), file_, key_path(key)); }

double MapReader::number(const char* key, double fallback) {
  const YAML::Node n = optional_node(key);
  return n ? as_number(n, file_, key_path(key)) : fallback;
}

double MapReader::positive(const char* key, double fallback) {
  const double v = number(key, fallback);
  if (!(v > 0.0)) fail(key, "must be positive, got " + format_number(v));
  return v;
}

double MapReader::non_negative(const char* key, double fallback) {
  const double v = number(key, fallback);
  if (v < 0.0) fail(key, "must not be negative, got " + format_number(v));
  return v;
}

int MapReader::integer(const char* key, int fallback) {
  const YAML::Node n = optional_node(key);
  if (!n) return fallback;
  const double v = as_number(n, file_, key_path(key));
  if (v != std::floor(v) || std::abs(v) > 2e9) fail(key, "must be an integer, got '" + quoted_value(n.Scalar()) + "'");
  return static_cast<int>(v);
}

bool MapReader::boolean(const char* key, bool fallback) {
  const YAML::Node n = optional_node(key);
  if (!n) return fallback;
  try {
    if (n.IsScalar()) return n.as<bool>();
  } catch (const YAML::Exception&) {
  }
  fail(key, "must be true or false, got '" + (n.IsScalar() ? quoted_value(n.Scalar()) : std::string("a collection")) + "'");
}

std::string MapReader::string(const char* key, const std::string& fallback) {
  const YAML::Node n = optional_node(key);
  if (!n) return fallback;
  if (!n.IsScalar()) fail(key, "must be a string");
  return n.Scalar();
}

std::string MapReader::string(const char* key) {
  node(key);
  return string(key, "");
}

void MapReader::done() const {
  for (const auto& kv : node_) {
    const std::string& k = kv.first.Scalar();
    if (!used_.count(k)) fail_key(file_, key_path(quoted_value(k).c_str()), "unknown key");
  }
}

}  // namespace smbc::core
