// Shortest paths over an 8-connected grid (Dijkstra 1959), the project's one grid search: the suites'
// reference path (sim/suites.hpp) and the controller's route (control/route.hpp).
//   1. Cells are indexed row-major, index = row * width + col. A move into a neighbour costs its
//      length (1 or sqrt 2 cells, times `step`) times the cost of the cell entered: 1 for free
//      floor, more near obstacles, +infinity for a blocked cell.
//   2. Dijkstra's settled set grows from the source in order of distance; a binary heap with
//      positions (decrease-key) holds the open cells, so that it never holds a cell twice and its
//      storage, sized once by resize(), is reused by every run: a run allocates nothing.
//   3. The search may be confined to a window of the grid, and may stop once a target is settled.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace smbc::core {

// A rectangle of cells [col0, col1) x [row0, row1).
struct CellWindow {
  int col0 = 0, row0 = 0, col1 = 0, row1 = 0;
  bool contains(int col, int row) const { return col >= col0 && col < col1 && row >= row0 && row < row1; }
};

class GridSearch {
 public:
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  GridSearch() = default;
  GridSearch(int width, int height) { resize(width, height); }

  // Sizes the storage for a width x height grid (allocates); forgets the last run.
  void resize(int width, int height) {
    width_ = width;
    height_ = height;
    const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    dist_.assign(n, kInf);
    pos_.assign(n, kUnseen);
    heap_.assign(n, 0);
    touched_.assign(n, 0);
    touched_count_ = 0;
  }

  // Distances from `source` within `window` (clipped to the grid); cell_cost(index) -> double as in
  // step 1. Stops once `target` is settled (-1: settles every reachable cell). A source outside the
  // window reaches nothing.
  template <class CellCost>
  void run(int source, double step, CellCost&& cell_cost, CellWindow window, int target = -1) {
    clear();
    window.col0 = std::max(window.col0, 0);
    window.row0 = std::max(window.row0, 0);
    window.col1 = std::min(window.col1, width_);
    window.row1 = std::min(window.row1, height_);
    if (source < 0 || source >= width_ * height_ || !window.contains(source % width_, source / width_)) return;
    const double diagonal = step * std::sqrt(2.0);
    improve(source, 0.0);
    while (size_ > 0) {
      const int id = pop();
      if (id == target) return;
      const double d = dist_[static_cast<std::size_t>(id)];
      const int col = id % width_, row = id / width_;
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          if ((dr == 0 && dc == 0) || !window.contains(col + dc, row + dr)) continue;
          const int next = id + dr * width_ + dc;
          if (pos_[static_cast<std::size_t>(next)] == kSettled) continue;
          const double c = cell_cost(next);
          if (!(c < kInf)) continue;
          improve(next, d + (dr != 0 && dc != 0 ? diagonal : step) * c);
        }
    }
  }
  // The whole grid as the window.
  template <class CellCost>
  void run(int source, double step, CellCost&& cell_cost, int target = -1) {
    run(source, step, cell_cost, CellWindow{0, 0, width_, height_}, target);
  }

  // The last run's distance of a cell: +infinity when it was not reached (or not settled before the
  // target was).
  double distance(int index) const { return dist_[static_cast<std::size_t>(index)]; }

 private:
  static constexpr std::int32_t kUnseen = -1;
  static constexpr std::int32_t kSettled = -2;

  // Only the cells the last run touched are reset, so that a small window on a large grid costs
  // only its own cells.
  void clear() {
    for (std::size_t k = 0; k < touched_count_; ++k) {
      const std::size_t id = static_cast<std::size_t>(touched_[k]);
      dist_[id] = kInf;
      pos_[id] = kUnseen;
    }
    touched_count_ = 0;
    size_ = 0;
  }
  void improve(int id, double d) {
    const std::size_t i = static_cast<std::size_t>(id);
    if (!(d < dist_[i])) return;
    if (pos_[i] == kUnseen) {
      touched_[touched_count_++] = id;
      pos_[i] = static_cast<std::int32_t>(size_);
      heap_[size_++] = id;
    }
    dist_[i] = d;
    sift_up(static_cast<std::size_t>(pos_[i]));
  }
  int pop() {
    const int top = heap_[0];
    pos_[static_cast<std::size_t>(top)] = kSettled;
    if (--size_ > 0) {
      place(0, heap_[size_]);
      sift_down(0);
    }
    return top;
  }
  double key(std::size_t k) const { return dist_[static_cast<std::size_t>(heap_[k])]; }
  void place(std::size_t k, int id) {
    heap_[k] = id;
    pos_[static_cast<std::size_t>(id)] = static_cast<std::int32_t>(k);
  }
  void sift_up(std::size_t k) {
    const int id = heap_[k];
    const double d = dist_[static_cast<std::size_t>(id)];
    while (k > 0) {
      const std::size_t parent = (k - 1) / 2;
      if (!(d < key(parent))) break;
      place(k, heap_[parent]);
      k = parent;
    }
    place(k, id);
  }
  void sift_down(std::size_t k) {
    const int id = heap_[k];
    const double d = dist_[static_cast<std::size_t>(id)];
    for (;;) {
      std::size_t child = 2 * k + 1;
      if (child >= size_) break;
      if (child + 1 < size_ && key(child + 1) < key(child)) ++child;
      if (!(key(child) < d)) break;
      place(k, heap_[child]);
      k = child;
    }
    place(k, id);
  }

  int width_ = 0, height_ = 0;
  std::vector<double> dist_;
  std::vector<std::int32_t> pos_;  // index in heap_, kUnseen or kSettled
  std::vector<int> heap_;
  std::size_t size_ = 0;
  std::vector<int> touched_;
  std::size_t touched_count_ = 0;
};

}  // namespace smbc::core
