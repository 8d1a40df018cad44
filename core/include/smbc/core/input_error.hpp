// The project's one bad-input error. Libraries throw it and never print or exit; the command
// line catches it in one place and exits 2. It is structured, so that a layer that knows more
// (the file a parameter came from, the key a quantity is read under) adds it without parsing
// a message.
//
// what() reads, depending on what is known:
//   "FILE: key 'KEY': PROBLEM"   a key of a file
//   "FILE: PROBLEM"              a file as a whole
//   "ARG: PROBLEM"               a command-line argument (ARG with its dashes, e.g. --size), as CLI11
//                                words its own parse errors
//   "KEY: PROBLEM"               a quantity of a parameter struct, before a reader locates it
#pragma once

#include <stdexcept>
#include <string>

namespace smbc::core {

class InputError : public std::invalid_argument {
 public:
  // A key (may be empty) of a file (may be empty).
  InputError(std::string file, std::string key, std::string problem);
  static InputError argument(std::string name, std::string problem);
  // A quantity of a parameter struct, named as the struct's field (e.g. "v_max").
  static InputError quantity(std::string name, std::string problem) {
    return {"", std::move(name), std::move(problem)};
  }

  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  const std::string& argument_name() const { return argument_; }
  const std::string& problem() const { return problem_; }

  // The same error as read from `file`, its key replaced by `key` (kept when empty). An error that
  // already names a file or an argument is returned as it is: it knows better where it came from.
  InputError located(const std::string& file, const std::string& key = "") const;
  // The same error with `prefix` put before its key ("sensor." + "rays").
  InputError prefixed(const std::string& prefix) const { return {file_, prefix + key_, argument_, problem_}; }

 private:
  InputError(std::string file, std::string key, std::string argument, std::string problem);
  static std::string message(const std::string& file, const std::string& key, const std::string& argument,
                             const std::string& problem);
  std::string file_, key_, argument_, problem_;
};

// Shorthands for the common throws.
[[noreturn]] inline void fail_key(const std::string& file, const std::string& key, const std::string& problem) {
  throw InputError(file, key, problem);
}
[[noreturn]] inline void fail_file(const std::string& file, const std::string& problem) {
  throw InputError(file, "", problem);
}
// Bad input that no one file, key or argument holds ("give exactly one of --image, --camera").
[[noreturn]] inline void fail_input(const std::string& problem) { throw InputError("", "", problem); }
[[noreturn]] inline void fail_argument(const std::string& name, const std::string& problem) {
  throw InputError::argument(name, problem);
}

}  // namespace smbc::core
