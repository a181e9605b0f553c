#include "engine/separation.hpp"

#include <algorithm>

#include "engine/cell_grid.hpp"

namespace dronesim {

void SeparationTracker::consider(double t, std::size_t i, std::size_t j, double d) {
  last_ = std::min(last_, d);
  // Strictly smaller: the first time a minimum is reached is the one reported.
  if (d < min_) {
    min_ = d;
    a_ = std::min(i, j);
    b_ = std::max(i, j);
    t_ = t;
  }
}

void SeparationTracker::add(double t, const std::vector<Eigen::Vector3d>& p, const std::vector<bool>& active) {
  const std::size_t n = p.size();
  last_ = std::numeric_limits<double>::infinity();
  if (n <= kBruteForce) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!active[i]) continue;
      for (std::size_t j = i + 1; j < n; ++j) {
        if (active[j]) consider(t, i, j, (p[i] - p[j]).norm());
      }
    }
    return;
  }
  // Cells of kNearby: every pair within kNearby lies in neighbouring cells.
  CellGrid grid(kNearby);
  for (std::size_t i = 0; i < n; ++i) {
    if (active[i] && p[i].allFinite()) grid.insert(grid.key(p[i]), i);
  }
  for (const auto& cell : grid.cells()) {
    // Not a structured binding: clang 14 (the sanitizer build) cannot capture one in a lambda.
    const std::vector<std::size_t>& members = cell.second;
    grid.for_each_neighbour_cell(cell.first, [&](const std::vector<std::size_t>& near) {
      for (std::size_t i : members) {
        for (std::size_t j : near) {
          if (i < j) {
            const double d = (p[i] - p[j]).norm();
            if (d <= kNearby) consider(t, i, j, d);
          }
        }
      }
    });
  }
}

}  // namespace dronesim
