// One table per enum: the names that files, logs and the command line use for its values, read
// and written from the same table so that they cannot drift apart.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace smbc::core {

template <class E, std::size_t N>
class Names {
 public:
  constexpr explicit Names(std::array<std::pair<E, std::string_view>, N> entries) : entries_(entries) {}

  // The value's name; values missing from the table give "" (a table is meant to be complete).
  constexpr std::string_view name(E value) const {
    for (const auto& [v, n] : entries_)
      if (v == value) return n;
    return {};
  }
  constexpr std::optional<E> parse(std::string_view name) const {
    for (const auto& [v, n] : entries_)
      if (n == name) return v;
    return std::nullopt;
  }
  std::vector<std::string> all() const {
    std::vector<std::string> out;
    for (const auto& e : entries_) out.emplace_back(e.second);
    return out;
  }
  // "a, b or c": for "must be a, b or c, got 'x'".
  std::string choices() const {
    std::string s;
    for (std::size_t i = 0; i < N; ++i) {
      if (i > 0) s += i + 1 == N ? " or " : ", ";
      s += entries_[i].second;
    }
    return s;
  }

 private:
  std::array<std::pair<E, std::string_view>, N> entries_;
};

}  // namespace smbc::core
