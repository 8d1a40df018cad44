#pragma once

#include <stdexcept>

namespace smbc::apps {

// Bad input from the command line (exit 2). Configuration errors from the libraries
// (smbc::sim::ConfigError) also exit 2; anything else is a runtime failure (exit 1).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace smbc::apps
