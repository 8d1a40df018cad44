// Output files that appear whole or not at all: written under a temporary name beside the
// target and renamed into place when complete.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

namespace smbc::apps {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();  // removes the temporary file unless commit() ran
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  const std::filesystem::path& temp_path() const { return temp_; }
  void commit();  // closes, checks for write errors, renames into place

 private:
  std::filesystem::path target_, temp_;
  std::ofstream out_;
  bool committed_ = false;
};

// Creates the folder (and parents) or throws a runtime_error naming it.
void make_output_dir(const std::filesystem::path& dir);

}  // namespace smbc::apps
