// Strict reading of YAML configuration into the parameter structs: every key is known,
// every value has the right type and range, and every error is one line that names the file,
// the key and the problem ("scenario.yaml: key 'robots[0].start.x': must be a number, got 'a'").
#pragma once

#include <yaml-cpp/yaml.h>

#include <set>
#include <stdexcept>
#include <string>

namespace smbc::sim {

// A configuration error: bad input, exit code 2 in the apps.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] void config_fail(const std::string& file, const std::string& key, const std::string& what);

// Reads one YAML map; call done() when all keys were read, to reject unknown ones.
class MapReader {
 public:
  MapReader(const YAML::Node& node, std::string path, std::string file);

  bool has(const char* key) const;
  double number(const char* key);  // required
  double number(const char* key, double fallback);
  double positive(const char* key, double fallback);
  double non_negative(const char* key, double fallback);
  int integer(const char* key, int fallback);
  bool boolean(const char* key, bool fallback);
  std::string string(const char* key, const std::string& fallback);
  std::string string(const char* key);  // required
  YAML::Node node(const char* key);     // required
  YAML::Node optional_node(const char* key);
  std::string key_path(const char* key) const;
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  [[noreturn]] void fail(const char* key, const std::string& what) const;
  void done() const;

 private:
  YAML::Node node_;
  std::string path_;
  std::string file_;
  std::set<std::string> used_;
};

// A scalar as a finite number, or a ConfigError naming the key.
double as_number(const YAML::Node& n, const std::string& file, const std::string& key);

}  // namespace smbc::sim
