// Helpers shared by the test suites: temporary folders, files, and running the smbc executable.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace smbc::test {

namespace fs = std::filesystem;

// A fresh folder under the system temp folder, removed (permissions restored first) at the end.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    std::random_device rd;
    const auto now = std::chrono::steady_clock::now().time_since_epoch().count();
    for (int attempt = 0; attempt < 100; ++attempt) {
      const fs::path p = fs::temp_directory_path() / ("smbc_test_" + std::to_string(::getpid()) + "_" +
                                                      std::to_string(counter++) + "_" + std::to_string(now) + "_" +
                                                      std::to_string(rd()));
      if (fs::create_directory(p)) {
        path_ = p;
        return;
      }
    }
    throw std::runtime_error("cannot make a temp folder");
  }
  ~TempDir() {
    std::error_code ec;
    fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const fs::path& path() const { return path_; }

  // Writes `text` to path()/name and returns the path.
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

 private:
  fs::path path_;
};

inline std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

inline std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_text(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Runs `smbc ARGS` (ARGS already quoted as needed): stdout through popen, stderr to a temp file.
inline RunResult run(const std::string& args) {
  TempDir errdir;
  const fs::path errfile = errdir.path() / "stderr.txt";
  const std::string cmd = quote(SMBC_EXE) + " " + args + " 2>" + quote(errfile.string());
  RunResult r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) {
    ADD_FAILURE() << "popen failed: " << cmd;
    return r;
  }
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = (status != -1 && WIFEXITED(status)) ? WEXITSTATUS(status) : -1;
  r.err = read_text(errfile);
  return r;
}

// stderr is exactly one line, "smbc: error: ...\n".
inline void expect_one_error_line(const RunResult& r) {
  EXPECT_EQ(r.err.rfind("smbc: error:", 0), 0u) << "stderr: " << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.back(), '\n') << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "stderr is more than one line: " << r.err;
}

// The names of everything in dir, sorted (empty when dir does not exist).
inline std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

inline std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// No temporary or hidden file is left in dir (outputs are renamed into place when complete).
inline void expect_no_temp_files(const fs::path& dir) {
  for (const std::string& name : entries(dir)) {
    EXPECT_EQ(name.find(".tmp"), std::string::npos) << "leftover temporary file " << (dir / name);
    EXPECT_NE(name.front(), '.') << "leftover hidden file " << (dir / name);
  }
}

// A numeric CSV file with a header row ("inf" is a number).
struct Csv {
  std::string header;
  std::vector<std::vector<double>> rows;
};

inline Csv read_csv(const fs::path& p) {
  Csv csv;
  std::ifstream in(p);
  std::getline(in, csv.header);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      EXPECT_TRUE(end != cell.c_str() && *end == '\0') << "not a number: '" << cell << "' in " << line;
      row.push_back(v);
    }
    csv.rows.push_back(std::move(row));
  }
  return csv;
}

// A CSV file with a header row, its cells as text, for logs with names and statuses in them.
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;

  std::size_t column(const std::string& name) const {
    const auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end()) throw std::runtime_error("no column '" + name + "'");
    return static_cast<std::size_t>(it - columns.begin());
  }
  const std::string& cell(std::size_t row, const std::string& name) const { return rows.at(row).at(column(name)); }
  double number(std::size_t row, const std::string& name) const { return std::stod(cell(row, name)); }
};

inline Table read_table(const fs::path& p) {
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    return cells;
  };
  Table t;
  std::ifstream in(p);
  std::string line;
  if (std::getline(in, line)) t.columns = split(line);
  while (std::getline(in, line)) t.rows.push_back(split(line));
  return t;
}

}  // namespace smbc::test
