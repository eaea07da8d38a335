#pragma once
// A uniform grid over agent positions, rebuilt every substep by counting sort, so that
// finding the neighbours an agent can perceive costs O(1) per agent: cells of 1 m, and a
// query visits only the cells under the box of the agent's field of view.

#include <algorithm>
#include <cmath>
#include <vector>

#include "socnav/sim/social_force.h"
#include "socnav/sim/types.h"

namespace socnav::sim {

/// Up to this many agents a plain double loop beats building the grid.
inline constexpr std::size_t kPlainLoopAgents = 32;

/// What the grid holds of a world's bodies: those in the scene (not waiting offstage).
inline bool in_scene(const Body& b) { return !offstage(b.position); }

class NeighbourGrid {
 public:
  /// Sorts the `bodies` that `keep` accepts into cells at least `cell_m` wide; allocates
  /// only when the crowd grows.
  template <typename Keep>
  void build(const std::vector<Body>& bodies, double cell_m, Keep&& keep) {
    const std::size_t n = bodies.size();
    double min_x = 0.0, max_x = 0.0, min_y = 0.0, max_y = 0.0;
    bool first = true;
    std::size_t kept = 0;
    for (const Body& b : bodies) {
      if (!keep(b)) continue;
      ++kept;
      // a non-finite position (the world ends that episode) must not break the grid
      if (!std::isfinite(b.position.x()) || !std::isfinite(b.position.y())) continue;
      if (first) {
        min_x = max_x = b.position.x();
        min_y = max_y = b.position.y();
        first = false;
      }
      min_x = std::min(min_x, b.position.x());
      max_x = std::max(max_x, b.position.x());
      min_y = std::min(min_y, b.position.y());
      max_y = std::max(max_y, b.position.y());
    }
    // widen the cells if a spread-out crowd would need too many of them
    cell_m_ = cell_m;
    const double max_cells = 16.0 * double(n) + 64.0;
    while (((max_x - min_x) / cell_m_ + 1.0) * ((max_y - min_y) / cell_m_ + 1.0) > max_cells) cell_m_ *= 2.0;
    origin_x_ = min_x;
    origin_y_ = min_y;
    nx_ = int((max_x - min_x) / cell_m_) + 1;
    ny_ = int((max_y - min_y) / cell_m_) + 1;

    cell_start_.assign(std::size_t(nx_) * ny_ + 1, 0);
    cell_of_.resize(n);
    items_.resize(kept);
    for (std::size_t i = 0; i < n; ++i) {
      cell_of_[i] = keep(bodies[i]) ? cell_index(cell_x(bodies[i].position.x()), cell_y(bodies[i].position.y())) : -1;
      if (cell_of_[i] >= 0) ++cell_start_[cell_of_[i] + 1];
    }
    for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
    fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
    // a copy in cell order, so that a query reads contiguous memory
    sorted_.resize(kept);
    for (std::size_t i = 0; i < n; ++i) {
      if (cell_of_[i] < 0) continue;
      const int slot = fill_[cell_of_[i]]++;
      items_[slot] = int(i);
      sorted_[slot] = bodies[i];
    }
  }

  /// Calls `visit(j, body_j)` for every agent in the cells that overlap the box [lo, hi].
  template <typename Visit>
  void for_each_in_box(const Vec2& lo, const Vec2& hi, Visit&& visit) const {
    const int x0 = cell_x(lo.x()), x1 = cell_x(hi.x());
    for (int y = cell_y(lo.y()); y <= cell_y(hi.y()); ++y) {
      for (int x = x0; x <= x1; ++x) {
        const int c = cell_index(x, y);
        for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k) visit(items_[k], sorted_[k]);
      }
    }
  }

 private:
  static int clamp_cell(double c, int count) {
    if (!(c >= 0.0)) return 0;  // also NaN
    return c >= double(count - 1) ? count - 1 : int(c);
  }
  int cell_x(double x) const { return clamp_cell((x - origin_x_) / cell_m_, nx_); }
  int cell_y(double y) const { return clamp_cell((y - origin_y_) / cell_m_, ny_); }
  int cell_index(int x, int y) const { return y * nx_ + x; }

  double cell_m_ = 1.0, origin_x_ = 0.0, origin_y_ = 0.0;
  int nx_ = 1, ny_ = 1;
  std::vector<int> cell_start_, fill_, cell_of_, items_;
  std::vector<Body> sorted_;
};

}  // namespace socnav::sim
