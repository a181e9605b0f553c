// Random numbers that are the same on every platform and cheap to keep one of per drone or per
// sensor: SplitMix64 (8 bytes of state; Steele, Lea and Flood 2014, passes BigCrush) and a
// Box-Muller normal (std::normal_distribution differs between standard libraries).
#pragma once

#include <cmath>
#include <cstdint>

namespace dronesim {

struct SplitMix64 {
  std::uint64_t state = 0;
  void seed(std::uint64_t s) { state = s; }
  std::uint64_t operator()() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
};

/// A well-mixed seed for stream `stream` of a run seeded `seed` (drones' gusts, each sensor).
inline std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) {
  SplitMix64 g{seed ^ (0xd1b54a32d192ed03ULL * (stream + 1))};
  g();
  return g();
}

/// Standard normal from two uniform draws (Box-Muller).
template <typename Rng>
double standard_normal(Rng& rng) {
  const double u1 = (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
  const double u2 = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

}  // namespace dronesim
