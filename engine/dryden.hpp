// Dryden turbulence, MIL-F-8785C low-altitude model (MIL-F-8785C, 1980, sec. 3.7.2; also
// MIL-HDBK-1797, and MATLAB's "Dryden Wind Turbulence Model (Continuous)"). With h in feet:
//   L_w = h,   L_u = L_v = h / (0.177 + 0.000823 h)^1.2,
//   sigma_w = 0.1 W20,   sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4,
// W20 the wind speed at 20 ft (light 15 kt, moderate 30 kt, severe 45 kt). The gusts are white
// noise through the spec's forming filters, with V the airspeed:
//   H_u(s) = sigma_u sqrt(2 L_u / (pi V)) / (1 + (L_u / V) s),
//   H_v(s) = sigma_v sqrt(L_v / (pi V)) (1 + sqrt(3) (L_v / V) s) / (1 + (L_v / V) s)^2, H_w alike.
// Discrete form, exact for u: an AR(1) process with a = exp(-dt / T), T = L / V, of variance
// sigma^2. For v and w the filter is split as (1 + sqrt3 T s) / (1 + T s)^2 =
// [1 / (1 + T s)] [sqrt3 + (1 - sqrt3) / (1 + T s)]: x1 is a unit AR(1) process, x2 is x1 through
// one more lag, and y = (sqrt3 x1 + (1 - sqrt3) x2) / sqrt2 (the split filter passes twice the
// variance of its first stage: the integral of (1 + 3u^2) / (1 + u^2)^2 is 2 pi against pi).
// Their autocorrelations are sigma^2 e^(-tau/T) (u) and sigma^2 (1 - tau / 2T) e^(-tau/T) (v, w).
//
// Where the model's assumptions break, the values are held (and scenes/README.md says so):
//  - below 10 ft (3.05 m) the spec gives no low-altitude values (L_w = h would vanish at the
//    ground and the time scale with it): the 10 ft scales are used; above 1000 ft (304.8 m),
//    the 1000 ft ones (the spec's medium/high-altitude model takes over there);
//  - at hover in calm air (V -> 0) Taylor's frozen-turbulence hypothesis, that the drone flies
//    through a frozen field at V, has nothing to fly through: T = L / V would grow without bound
//    and the gusts freeze into a constant. V is floored at kMinAirspeed, so the field still
//    changes on the time scale L / 1 m/s; the variances stay the spec's.
#pragma once

#include <Eigen/Dense>

namespace dronesim {

struct DrydenScales {
  double sigma_u = 0.0, sigma_v = 0.0, sigma_w = 0.0;  ///< m/s
  double L_u = 0.0, L_v = 0.0, L_w = 0.0;              ///< m
};

/// The scales at height `height` (m above the ground), clamped to 10..1000 ft; w20 in m/s.
DrydenScales dryden_scales(double w20, double height);

class DrydenGust {
 public:
  static constexpr double kMinAirspeed = 1.0;  ///< m/s

  /// One step of dt: `n` holds three independent standard normal draws (u, v, w). Returns the
  /// gust (u, v, w): u along the mean wind (horizontal), v to its left, w up.
  Eigen::Vector3d step(const DrydenScales& s, double airspeed, double dt, const Eigen::Vector3d& n);
  /// Starts in the stationary state (not at zero): `n` holds five standard normal draws.
  void start(const Eigen::Matrix<double, 5, 1>& n);
  Eigen::Vector3d value(const DrydenScales& s) const;

 private:
  double u_ = 0.0;              // unit variance
  double v1_ = 0.0, v2_ = 0.0;  // the split filter's two stages (unit first stage)
  double w1_ = 0.0, w2_ = 0.0;
};

/// The gust frame: u along the horizontal mean wind (world x when it is calm), v = z x u, w = z.
Eigen::Matrix3d gust_frame(const Eigen::Vector3d& mean_wind);

}  // namespace dronesim
