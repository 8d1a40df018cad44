#include "smbc/core/input_error.hpp"

namespace smbc::core {

InputError::InputError(std::string file, std::string key, std::string problem)
    : InputError(std::move(file), std::move(key), "", std::move(problem)) {}

InputError::InputError(std::string file, std::string key, std::string argument, std::string problem)
    : std::invalid_argument(message(file, key, argument, problem)),
      file_(std::move(file)),
      key_(std::move(key)),
      argument_(std::move(argument)),
      problem_(std::move(problem)) {}

InputError InputError::argument(std::string name, std::string problem) {
  return InputError("", "", std::move(name), std::move(problem));
}

InputError InputError::located(const std::string& file, const std::string& key) const {
  if (!file_.empty() || !argument_.empty()) return *this;
  return InputError(file, key.empty() ? key_ : key, argument_, problem_);
}

std::string InputError::message(const std::string& file, const std::string& key, const std::string& argument,
                                const std::string& problem) {
  if (!argument.empty()) return argument + ": " + problem;  // as CLI11 words its own errors
  if (file.empty()) return key.empty() ? problem : key + ": " + problem;
  return key.empty() ? file + ": " + problem : file + ": key '" + key + "': " + problem;
}

}  // namespace smbc::core
