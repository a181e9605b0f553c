// The points of a plotted trace, less those that change nothing visible.
#pragma once

#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace dronesim {

/// Distance from point p to the segment a-b (to the nearer end beyond its ends).
template <class P>
float distance_to_segment(const P& p, const P& a, const P& b) {
  const float dx = b.x - a.x, dy = b.y - a.y, ex = p.x - a.x, ey = p.y - a.y;
  const float len2 = dx * dx + dy * dy;
  const float t = len2 > 0.0f ? (ex * dx + ey * dy) / len2 : 0.0f;
  if (t <= 0.0f) return std::hypot(ex, ey);
  if (t >= 1.0f) return std::hypot(p.x - b.x, p.y - b.y);
  return std::abs(ex * dy - ey * dx) / std::sqrt(len2);
}

/// The polyline through `pts` without the points that lie within `tolerance` of the segment
/// joining the points kept on either side of them (Ramer-Douglas-Peucker): every point left out
/// is within `tolerance` of the line drawn, and the ends and the extremes are kept. A flat or
/// straight run becomes one segment. (ImGui draws a 2-pixel line as two triangles a segment, and
/// llvmpipe pays per triangle: a plot's traces were a tenth of the window's frame.)
template <class P>
std::vector<P> simplify_polyline(const std::vector<P>& pts, float tolerance) {
  const std::size_t n = pts.size();
  if (n < 3) return pts;
  std::vector<char> keep(n, 0);
  keep[0] = keep[n - 1] = 1;
  std::vector<std::pair<std::size_t, std::size_t>> spans{{0, n - 1}};
  while (!spans.empty()) {
    const auto [a, b] = spans.back();
    spans.pop_back();
    float worst = -1.0f;
    std::size_t at = a;
    for (std::size_t i = a + 1; i < b; ++i) {
      const float d = distance_to_segment(pts[i], pts[a], pts[b]);
      if (d > worst) worst = d, at = i;
    }
    if (worst > tolerance) {
      keep[at] = 1;
      spans.emplace_back(a, at);
      spans.emplace_back(at, b);
    }
  }
  std::vector<P> out;
  for (std::size_t i = 0; i < n; ++i) {
    if (keep[i]) out.push_back(pts[i]);
  }
  return out;
}

}  // namespace dronesim
