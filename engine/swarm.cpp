#include "engine/swarm.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include "config/controller_config.hpp"
#include "controllers/assignment.hpp"
#include "engine/cell_grid.hpp"

namespace dronesim {

std::vector<Eigen::Vector3d> layout_slots(const LayoutDesc& g, std::size_t count, std::string& why) {
  std::vector<Eigen::Vector3d> out;
  const auto n = static_cast<double>(count);
  switch (g.kind) {
    case LayoutDesc::Kind::grid:
    case LayoutDesc::Kind::line: {
      const auto cols = g.kind == LayoutDesc::Kind::line ? count : static_cast<std::size_t>(std::ceil(std::sqrt(n)));
      const std::size_t rows = (count + cols - 1) / cols;
      for (std::size_t k = 0; k < count; ++k) {
        const double x = (static_cast<double>(k % cols) - 0.5 * static_cast<double>(cols - 1)) * g.spacing;
        const double y = (static_cast<double>(k / cols) - 0.5 * static_cast<double>(rows - 1)) * g.spacing;
        out.push_back(g.base + Eigen::Vector3d(x, y, 0.0));
      }
      break;
    }
    case LayoutDesc::Kind::circle:
    case LayoutDesc::Kind::helix: {
      const double radius = g.radius.value_or(std::max(g.spacing, g.spacing * n / (2.0 * M_PI)));
      const double per_turn = g.per_turn.value_or(n);
      for (std::size_t k = 0; k < count; ++k) {
        const double th = 2.0 * M_PI * static_cast<double>(k) / per_turn;
        out.push_back(g.base + Eigen::Vector3d(radius * std::cos(th), radius * std::sin(th), g.rise * static_cast<double>(k)));
      }
      break;
    }
    case LayoutDesc::Kind::random: {
      std::mt19937_64 rng(g.seed);
      std::uniform_real_distribution<double> u(0.0, 1.0);
      // The slots placed so far, in cells of the spacing: a candidate closer than the spacing to
      // one of them has it in its own or a neighbouring cell, so only those are compared (every
      // slot was compared before: quadratic, 25 s for 1e5 drones). The same draws are accepted.
      CellGrid placed_cells(g.spacing);
      for (std::size_t k = 0; k < count; ++k) {
        bool placed = false;
        for (int attempt = 0; attempt < 1000 && !placed; ++attempt) {
          const Eigen::Vector3d p = g.base + g.box_min + Eigen::Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(g.box_max - g.box_min);
          const CellGrid::Key key = placed_cells.key(p);
          placed = true;
          placed_cells.for_each_neighbour_cell(key, [&](const std::vector<std::size_t>& members) {
            for (std::size_t q : members) placed = placed && (p - out[q]).norm() >= g.spacing;
          });
          if (placed) {
            placed_cells.insert(key, out.size());
            out.push_back(p);
          }
        }
        if (!placed) {
          why = "too small for " + std::to_string(count) + " drones " + ctrl::format_number(g.spacing) + " m apart";
          return {};
        }
      }
      break;
    }
    case LayoutDesc::Kind::points:
      for (const Eigen::Vector3d& p : g.points) out.push_back(g.base + p);
      break;
  }
  return out;
}

std::optional<std::pair<std::size_t, std::size_t>> first_overlap(const std::vector<DroneDesc>& drones, std::size_t count) {
  const std::size_t n = std::min(count, drones.size());
  double cell = 1e-3;
  for (std::size_t i = 0; i < n; ++i) cell = std::max(cell, 2.0 * drones[i].model->collision_half_extents.maxCoeff());
  CellGrid grid(cell);
  for (std::size_t i = 0; i < n; ++i) {
    const DroneDesc& a = drones[i];
    const CellGrid::Key k = grid.key(a.init.p_W);
    std::optional<std::size_t> hit;
    grid.for_each_neighbour_cell(k, [&](const std::vector<std::size_t>& near) {
      for (std::size_t j : near) {
        if (hit) return;
        const DroneDesc& b = drones[j];
        const Eigen::Vector3d gap =
            (a.init.p_W - b.init.p_W).cwiseAbs() - (a.model->collision_half_extents + b.model->collision_half_extents);
        if ((gap.array() < 0.0).all()) hit = j;
      }
    });
    if (hit) return std::make_pair(i, *hit);
    grid.insert(k, i);
  }
  return std::nullopt;
}

std::vector<EventDesc> formation_change(const std::vector<int>& members, std::vector<Eigen::Vector3d>& slots,
                                        const std::vector<Eigen::Vector3d>& next, double t, long tick, double transit) {
  const std::size_t n = members.size();
  Eigen::MatrixXd cost(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t j = 0; j < n; ++j) cost(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j)) = (slots[k] - next[j]).norm();
  }
  const std::vector<int> slot = ctrl::min_cost_assignment(cost);
  std::vector<EventDesc> out;
  out.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    EventDesc ev;
    ev.t = t;
    ev.tick = tick;
    ev.drone = members[k];
    ev.kind = EventDesc::Kind::trajectory;
    TrajectoryDesc tr;
    const Eigen::Vector3d& to = next[static_cast<std::size_t>(slot[k])];
    tr.shape = ctrl::make_line(slots[k], to, transit);
    tr.start = t;
    ev.trajectory = std::make_shared<const TrajectoryDesc>(tr);
    out.push_back(std::move(ev));
    slots[k] = to;
  }
  return out;
}

}  // namespace dronesim
