#include "smbc/sim/yaml_reader.hpp"

#include <cmath>

namespace smbc::sim {

void config_fail(const std::string& file, const std::string& key, const std::string& what) {
  throw ConfigError(file + ": key '" + key + "': " + what);
}

double as_number(const YAML::Node& n, const std::string& file, const std::string& key) {
  if (!n.IsScalar()) config_fail(file, key, "must be a number");
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    config_fail(file, key, "must be a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) config_fail(file, key, "must be a finite number, got '" + n.Scalar() + "'");
  return v;
}

MapReader::MapReader(const YAML::Node& node, std::string path, std::string file)
    : node_(node), path_(std::move(path)), file_(std::move(file)) {
  if (!node_.IsMap()) {
    if (path_.empty()) throw ConfigError(file_ + ": must be a YAML map of keys");
    config_fail(file_, path_, "must be a map of keys");
  }
}

std::string MapReader::key_path(const char* key) const { return path_.empty() ? key : path_ + "." + key; }

void MapReader::fail(const char* key, const std::string& what) const { config_fail(file_, key_path(key), what); }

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
  if (!(v > 0.0)) fail(key, "must be positive, got " + std::to_string(v));
  return v;
}

double MapReader::non_negative(const char* key, double fallback) {
  const double v = number(key, fallback);
  if (v < 0.0) fail(key, "must not be negative, got " + std::to_string(v));
  return v;
}

int MapReader::integer(const char* key, int fallback) {
  const YAML::Node n = optional_node(key);
  if (!n) return fallback;
  const double v = as_number(n, file_, key_path(key));
  if (v != std::floor(v) || std::abs(v) > 2e9) fail(key, "must be an integer, got '" + n.Scalar() + "'");
  return static_cast<int>(v);
}

bool MapReader::boolean(const char* key, bool fallback) {
  const YAML::Node n = optional_node(key);
  if (!n) return fallback;
  try {
    if (n.IsScalar()) return n.as<bool>();
  } catch (const YAML::Exception&) {
  }
  fail(key, "must be true or false, got '" + (n.IsScalar() ? n.Scalar() : std::string("a collection")) + "'");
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
    const std::string k = kv.first.as<std::string>();
    if (!used_.count(k)) config_fail(file_, key_path(k.c_str()), "unknown key");
  }
}

}  // namespace smbc::sim
