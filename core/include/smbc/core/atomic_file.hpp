// Output files that appear whole or not at all: written under a temporary name beside the
// target and renamed into place when complete.
#pragma once

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <vector>

namespace smbc::core {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();  // removes the temporary file unless commit() ran
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  void commit();  // closes, checks for write errors, renames into place

  // Commits a set of files together: all are closed and checked, and every target is checked to
  // be replaceable, before the first is renamed; so a failure leaves none of them behind.
  static void commit_all(std::initializer_list<AtomicFile*> files);
  static void commit_all(const std::vector<AtomicFile*>& files);

 private:
  std::filesystem::path target_, temp_;
  std::ofstream out_;
  bool committed_ = false;

  void close_and_check();
  void check_target() const;
};

// Writes `text` to `file` through an AtomicFile.
void write_file_atomically(const std::filesystem::path& file, const std::string& text);

// Creates the folder (and parents), or throws an InputError naming the command-line argument
// it came from. In a folder that exists, the temporary files of killed runs are removed first
// (remove_stale_temp_files).
void make_output_dir(const std::filesystem::path& dir, const std::string& argument = "--out");

// A name from a file (a scenario's) as a file or folder name inside an output folder: letters,
// digits, '-', '_' and dots that do not lead, so that it cannot leave the folder ("../x" becomes
// "_._x", "/abs" "_abs"); "frames" when nothing is left.
std::string file_name_of(const std::string& name);

// Before any work: each of `names` in `dir` is absent or a regular file that a commit can
// replace, else an InputError naming the argument ("--out: 'out/camera.yaml' is in the way: ...").
void check_output_targets(const std::filesystem::path& dir, const std::vector<std::string>& names,
                          const std::string& argument = "--out");

// Before any work: an AtomicFile can write `file`: its folder exists and is writable, and it is
// absent or a regular file; else an InputError naming the argument.
void check_output_file(const std::filesystem::path& file, const std::string& argument);

// Before any work: make_output_dir can make `dir` (it is a folder, or the nearest existing path above
// it is a writable folder) and `names` can be committed in it (check_output_targets).
void check_output_dir(const std::filesystem::path& dir, const std::vector<std::string>& names,
                      const std::string& argument = "--out");

// Removes the entries of `dir` (files or folders) named as this project names its temporary
// outputs, NAME.tmp.smbcPID or NAME.tmp.smbcPID.EXT, whose process PID no longer runs: what a run
// killed by SIGKILL (or a crash) left behind. Another run still writing there keeps its files
// (on this machine: a PID of another host or PID namespace writing the same folder is not seen).
// Returns the number removed.
std::size_t remove_stale_temp_files(const std::filesystem::path& dir);

// The suffix of the temporary name of an output written by this process: ".tmp.smbcPID".
std::string temp_suffix();

}  // namespace smbc::core
