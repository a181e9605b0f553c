// A uniform grid of cubic cells over 3D points, for finding the pairs within one cell width of
// each other in linear time: every such pair lies in the same or neighbouring cells (27 of them).
// Cells are kept in an ordered map, so the order in which pairs are visited (and with it which of
// equally near pairs is reported first) does not depend on hashing.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <map>
#include <vector>

#include <Eigen/Dense>

namespace dronesim {

class CellGrid {
 public:
  using Key = std::array<long long, 3>;

  /// `cell`: the cells' width, m (at least the largest distance of interest). Points must lie
  /// within about 1e15 cells of the origin, so that their keys fit a long long.
  explicit CellGrid(double cell) : cell_(cell) {}

  Key key(const Eigen::Vector3d& p) const {
    return {static_cast<long long>(std::floor(p.x() / cell_)), static_cast<long long>(std::floor(p.y() / cell_)),
            static_cast<long long>(std::floor(p.z() / cell_))};
  }
  void insert(const Key& k, std::size_t index) { cells_[k].push_back(index); }
  const std::map<Key, std::vector<std::size_t>>& cells() const { return cells_; }

  /// Calls f(members) for each non-empty cell of the 3 x 3 x 3 block about k, dx, then dy, then
  /// dz from -1 to 1.
  template <class F>
  void for_each_neighbour_cell(const Key& k, F&& f) const {
    for (long long dx = -1; dx <= 1; ++dx) {
      for (long long dy = -1; dy <= 1; ++dy) {
        for (long long dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find({k[0] + dx, k[1] + dy, k[2] + dz});
          if (it != cells_.end()) f(it->second);
        }
      }
    }
  }

 private:
  double cell_;
  std::map<Key, std::vector<std::size_t>> cells_;
};

}  // namespace dronesim
