#include "smbc/core/atomic_file.hpp"

#include <cctype>
#include <cerrno>
#include <csignal>
#include <regex>
#include <stdexcept>
#include <system_error>
#include <unistd.h>

#include "smbc/core/input_error.hpp"

namespace smbc::core {

AtomicFile::AtomicFile(std::filesystem::path target)
    : target_(std::move(target)), temp_(target_.string() + temp_suffix()) {
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) fail_file(target_.string(), "cannot write");
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void AtomicFile::close_and_check() {
  out_.flush();
  const bool ok = bool(out_);
  out_.close();
  if (!ok) throw std::runtime_error("write to '" + target_.string() + "' failed");
}

void AtomicFile::check_target() const {
  std::error_code ec;
  if (std::filesystem::exists(target_, ec) && !std::filesystem::is_regular_file(target_, ec))
    throw std::runtime_error("cannot replace '" + target_.string() + "': it is not a regular file");
}

void AtomicFile::commit() { commit_all({this}); }

void AtomicFile::commit_all(std::initializer_list<AtomicFile*> files) {
  commit_all(std::vector<AtomicFile*>(files));
}

void AtomicFile::commit_all(const std::vector<AtomicFile*>& files) {
  for (AtomicFile* f : files) {
    f->close_and_check();
    f->check_target();
  }
  for (AtomicFile* f : files) {
    std::filesystem::rename(f->temp_, f->target_);
    f->committed_ = true;
  }
}

void write_file_atomically(const std::filesystem::path& file, const std::string& text) {
  AtomicFile f(file);
  f.stream() << text;
  f.commit();
}

void check_output_targets(const std::filesystem::path& dir, const std::vector<std::string>& names,
                          const std::string& argument) {
  for (const auto& name : names) {
    const std::filesystem::path p = dir / name;
    std::error_code ec;
    if (std::filesystem::exists(p, ec) && !std::filesystem::is_regular_file(p, ec))
      fail_argument(argument, "'" + p.string() + "' is in the way: it is not a regular file, so it cannot be replaced");
  }
}

void check_output_file(const std::filesystem::path& file, const std::string& argument) {
  std::error_code ec;
  const std::filesystem::path parent = file.parent_path().empty() ? "." : file.parent_path();
  if (!std::filesystem::is_directory(parent, ec))
    fail_argument(argument, "cannot write '" + file.string() + "': folder '" + parent.string() + "' does not exist");
  if (::access(parent.c_str(), W_OK) != 0)
    fail_argument(argument, "cannot write '" + file.string() + "': folder '" + parent.string() + "' is not writable");
  check_output_targets(parent, {file.filename().string()}, argument);
}

void check_output_dir(const std::filesystem::path& dir, const std::vector<std::string>& names,
                      const std::string& argument) {
  std::error_code ec;
  std::filesystem::path existing = dir;
  while (!existing.empty() && !std::filesystem::exists(existing, ec)) existing = existing.parent_path();
  if (existing.empty()) existing = ".";
  if (!std::filesystem::is_directory(existing, ec))
    fail_argument(argument, "cannot create folder '" + dir.string() + "': '" + existing.string() + "' is not a folder");
  if (::access(existing.c_str(), W_OK) != 0)
    fail_argument(argument, "cannot create folder '" + dir.string() + "': '" + existing.string() + "' is not writable");
  if (existing == dir) check_output_targets(dir, names, argument);
}

std::string file_name_of(const std::string& name) {
  std::string f;
  for (char c : name) f += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
  if (f.empty()) f = "frames";
  if (f.front() == '.') f.front() = '_';
  return f;
}

std::string temp_suffix() { return ".tmp.smbc" + std::to_string(::getpid()); }

std::size_t remove_stale_temp_files(const std::filesystem::path& dir) {
  static const std::regex kTemp(R"(.*\.tmp\.smbc([0-9]{1,9})(\.[A-Za-z0-9]+)?)");
  std::size_t removed = 0;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    std::smatch m;
    const std::string name = entry.path().filename().string();
    if (!std::regex_match(name, m, kTemp)) continue;
    const auto pid = static_cast<pid_t>(std::stol(m[1].str()));
    // ESRCH: no such process. EPERM means it runs (as another user): kept.
    if (pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) continue;
    std::error_code rm;
    if (std::filesystem::remove_all(entry.path(), rm) > 0 && !rm) ++removed;
  }
  return removed;
}

void make_output_dir(const std::filesystem::path& dir, const std::string& argument) {
  std::error_code ec;
  if (std::filesystem::is_directory(dir, ec)) remove_stale_temp_files(dir);
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    fail_argument(argument,
                  "cannot create folder '" + dir.string() + "': " + (ec ? ec.message() : std::string("not a folder")));
  if (::access(dir.c_str(), W_OK) != 0) fail_argument(argument, "folder '" + dir.string() + "' is not writable");
}

}  // namespace smbc::core
