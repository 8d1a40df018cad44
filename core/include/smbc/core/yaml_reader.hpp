// Strict reading of YAML configuration into the parameter structs: every key is known,
// every value has the right type and range, and every error is an InputError that names the
// file, the key and the problem ("scenario.yaml: key 'robots[0].start.x': must be a number, got 'a'").
// Every configuration and calibration file of the project is read through this one reader.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "smbc/core/input_error.hpp"
#include "smbc/core/names.hpp"

namespace smbc::core {

// Parses a YAML file; a missing file, one that is not a regular file or larger than
// kMaxTextFileBytes (input_file.hpp), or a syntax error is an InputError naming `file`.
YAML::Node load_yaml_file(const std::filesystem::path& file);

// "key[i]"
std::string index_key(const std::string& key, std::size_t i);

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
  // One of the table's names ("must be a, b or c, got 'x'").
  template <class E, std::size_t N>
  E choice(const char* key, const Names<E, N>& names, E fallback) {
    const std::string s = string(key, std::string(names.name(fallback)));
    const auto v = names.parse(s);
    if (!v) fail(key, "must be " + names.choices() + ", got '" + s + "'");
    return *v;
  }
  YAML::Node node(const char* key);  // required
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

// A scalar as a finite number, or an InputError naming the key.
double as_number(const YAML::Node& n, const std::string& file, const std::string& key);
// [x, y] in metres.
Eigen::Vector2d read_point(const YAML::Node& n, const std::string& file, const std::string& key);
// A list of at least min_count points [x, y].
std::vector<Eigen::Vector2d> read_points(const YAML::Node& n, const std::string& file, const std::string& key,
                                         std::size_t min_count);

}  // namespace smbc::core
