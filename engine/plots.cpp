#include "engine/plots.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <set>

#include "config/assets.hpp"
#include "engine/telemetry.hpp"
#include "engine/world.hpp"

namespace dronesim {

namespace {

constexpr int kPerDroneColumns = 13;  ///< x y z, x_ref y_ref z_ref, att_err, thrust, w1..w4, crashed
constexpr int kSwarmColumns = 7;      ///< worst, median error; closest; crashed; rotor min, median, max

/// gnuplot's missing value for what is not a number (no pair near, no drone flying).
std::string number(double v) {
  if (!std::isfinite(v)) return "NaN";
  std::string s;
  append_number(s, v);
  return s;
}

std::string hex_colour(const Eigen::Vector3d& c) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(std::lround(std::clamp(c.x(), 0.0, 1.0) * 255)),
                static_cast<int>(std::lround(std::clamp(c.y(), 0.0, 1.0) * 255)),
                static_cast<int>(std::lround(std::clamp(c.z(), 0.0, 1.0) * 255)));
  return buf;
}

double median(std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

std::string gnuplot_string(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    if (c == '\n') {
      q += "\\n";
      continue;
    }
    q += c;
  }
  return q + "\"";
}

void PlotRecorder::clear() {
  rows_.clear();
  stride_ = 1;
  seen_ = 0;
}

void PlotRecorder::add(const World& w, double closest) {
  const std::size_t n = w.size();
  const bool per_drone = n <= kPerDrone;
  width_ = 1 + (per_drone ? kPerDroneColumns * n : kSwarmColumns);
  if (seen_++ % stride_ != 0) return;
  rows_.push_back(w.time());
  if (per_drone) {
    for (std::size_t i = 0; i < n; ++i) {
      const DroneRuntime& d = w.drone(i);
      const ctrl::State s = d.quad->state();
      for (int k = 0; k < 3; ++k) rows_.push_back(s.p_W[k]);
      for (int k = 0; k < 3; ++k) rows_.push_back(d.setpoint.p_W[k]);
      rows_.push_back(d.controller->diagnostics().attitude_error(s.q_WB));
      rows_.push_back(d.last_wrench.thrust);
      for (int k = 0; k < 4; ++k) rows_.push_back(d.quad->rotor_speeds()[k]);
      rows_.push_back(d.crashed ? 1.0 : 0.0);
    }
  } else {
    std::vector<double> errors, speeds;
    errors.reserve(n);
    speeds.reserve(n);
    double worst = std::numeric_limits<double>::quiet_NaN(), lo = worst, hi = worst;
    int crashed = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const DroneRuntime& d = w.drone(i);
      if (d.crashed) {
        ++crashed;
        continue;
      }
      const double e = (d.quad->position() - d.setpoint.p_W).norm();
      errors.push_back(e);
      if (!(e <= worst)) worst = e;  // NaN-safe: the first one sets it
      const Eigen::Vector4d rs = d.quad->rotor_speeds();
      speeds.push_back(rs.mean());
      if (!(rs.minCoeff() >= lo)) lo = rs.minCoeff();
      if (!(rs.maxCoeff() <= hi)) hi = rs.maxCoeff();
    }
    rows_.push_back(worst);
    rows_.push_back(median(errors));
    rows_.push_back(closest);
    rows_.push_back(crashed);
    rows_.push_back(lo);
    rows_.push_back(median(speeds));
    rows_.push_back(hi);
  }
  if (samples() >= 2 * kMaxSamples) {
    // Keep every other sample: the kept ones are those a doubled stride would have taken.
    std::size_t out = 0;
    for (std::size_t r = 0; r < samples(); r += 2, ++out) {
      std::copy_n(rows_.begin() + static_cast<std::ptrdiff_t>(r * width_), width_, rows_.begin() + static_cast<std::ptrdiff_t>(out * width_));
    }
    rows_.resize(out * width_);
    stride_ *= 2;
  }
}

std::string PlotRecorder::script(const World& w, const std::string& title, const std::string& png) const {
  const std::size_t n = w.size();
  const bool per_drone = n <= kPerDrone;
  std::string gp;
  gp += std::string("set terminal pngcairo size ") + (per_drone ? "1600,1100" : "1600,800") + " font \",11\"\n";
  gp += "set output " + gnuplot_string(png) + "\n";
  gp += "set termoption noenhanced\nset datafile missing \"NaN\"\nset grid\nset key top right opaque\nset xlabel \"t (s)\"\n";
  gp += "$d << EOD\n";
  for (std::size_t r = 0; r < samples(); ++r) {
    for (std::size_t c = 0; c < width_; ++c) gp += (c ? " " : "") + number(rows_[r * width_ + c]);
    gp += '\n';
  }
  gp += "EOD\n";

  // The rotor range: of the one model, or spanning every model's when they differ.
  double w_min = std::numeric_limits<double>::infinity(), w_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    w_min = std::min(w_min, w.drone(i).desc->model->w_min);
    w_max = std::max(w_max, w.drone(i).desc->model->w_max);
  }
  if (n == 0) w_min = 0.0;
  const double pad = 0.05 * (w_max - w_min);
  const std::string band = "set object 1 rectangle from graph 0, first " + number(w_min) + " to graph 1, first " + number(w_max) +
                           " fillcolor rgb \"#e6eef8\" fillstyle solid 1.0 noborder behind\n";
  const std::string rotor_range = "set yrange [" + number(w_min - pad) + ":" + number(w_max + pad) + "]\n";
  bool one_range = true;
  for (std::size_t i = 0; i < n; ++i) {
    one_range = one_range && w.drone(i).desc->model->w_min == w_min && w.drone(i).desc->model->w_max == w_max;
  }
  const std::string band_label = "shaded: [w_min, w_max] = [" + number(w_min) + ", " + number(w_max) + "]" + (one_range ? "" : " (all models)");

  gp += std::string("set multiplot layout ") + (per_drone ? "3,2" : "2,2") + " title " + gnuplot_string(title) + " font \",14\"\n";
  if (per_drone) {
    // Each drone in its scene colour when the colours tell them apart, else gnuplot's own.
    std::set<std::string> colours;
    for (std::size_t i = 0; i < n; ++i) colours.insert(hex_colour(w.drone(i).desc->color));
    const bool own = colours.size() == n;
    auto lc = [&](std::size_t i) { return own ? "lc rgb \"" + hex_colour(w.drone(i).desc->color) + "\"" : "lc " + std::to_string(i + 1); };
    auto col = [](std::size_t i, int k) { return std::to_string(2 + kPerDroneColumns * static_cast<int>(i) + k); };
    const char* axes[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      gp += "set title \"position " + std::string(axes[a]) + " (m): solid flown, dashed reference\"\nset ylabel \"" + axes[a] + " (m)\"\n";
      gp += "plot ";
      for (std::size_t i = 0; i < n; ++i) {
        gp += std::string(i ? ", " : "") + "$d using 1:" + col(i, a) + " with lines lw 2 " + lc(i) + " title " +
              (a == 0 ? gnuplot_string(w.drone(i).desc->name) : std::string("\"\"")) + ", $d using 1:" + col(i, 3 + a) +
              " with lines lw 1.5 dt 2 " + lc(i) + " notitle";
      }
      gp += "\n";
    }
    gp += "set title \"attitude error: angle between R and R_d\"\nset ylabel \"deg\"\nplot ";
    for (std::size_t i = 0; i < n; ++i) {
      gp += std::string(i ? ", " : "") + "$d using 1:($" + col(i, 6) + "*180/pi) with lines lw 2 " + lc(i) + " notitle";
    }
    gp += "\nset title \"thrust commanded (N)\"\nset ylabel \"N\"\nplot ";
    for (std::size_t i = 0; i < n; ++i) {
      gp += std::string(i ? ", " : "") + "$d using 1:" + col(i, 7) + " with lines lw 2 " + lc(i) + " notitle";
    }
    gp += "\nset title " + gnuplot_string("rotor speeds (rad/s); " + band_label) + "\nset ylabel \"rad/s\"\n" + band + rotor_range + "plot ";
    for (std::size_t i = 0; i < n; ++i) {
      for (int k = 0; k < 4; ++k) {
        gp += std::string(i || k ? ", " : "") + "$d using 1:" + col(i, 8 + k) + " with lines lw 1 " + lc(i) + " notitle";
      }
    }
    gp += "\n";
  } else {
    gp += "set title \"tracking error |p - p_ref| of the drones flying (m)\"\nset ylabel \"m\"\n";
    gp += "plot $d using 1:2 with lines lw 2 lc rgb \"#c0392b\" title \"worst\", $d using 1:3 with lines lw 2 lc rgb \"#2471a3\" title \"median\"\n";
    gp += "set title \"closest approach of two drone centres (m; a gap: no pair within 2 m)\"\nset ylabel \"m\"\n";
    gp += "plot $d using 1:4 with lines lw 2 lc rgb \"#7d3c98\" notitle\n";
    gp += "set title \"drones crashed (of " + std::to_string(n) + ")\"\nset ylabel \"count\"\nset yrange [0:*]\n";
    gp += "plot $d using 1:5 with steps lw 2 lc rgb \"#444444\" notitle\nset yrange [*:*]\n";
    gp += "set title " + gnuplot_string("rotor speeds (rad/s), all drones; " + band_label) + "\nset ylabel \"rad/s\"\n" + band + rotor_range;
    gp += "plot $d using 1:6:8 with filledcurves fillcolor rgb \"#9ab8d8\" fillstyle solid 0.6 noborder title \"lowest to highest rotor\", ";
    gp += "$d using 1:7 with lines lw 2 lc rgb \"#1b4f72\" title \"median drone's mean\"\n";
  }
  gp += "unset multiplot\n";
  return gp;
}

std::string run_gnuplot(const std::string& dir, const std::string& script_file, const std::string& log_file) {
  const std::string gnuplot = find_on_path("gnuplot");
  if (gnuplot.empty()) return "gnuplot is not installed (Debian: apt install gnuplot-nox)";
  const std::string log = log_file.empty() ? std::string(".gnuplot.log.tmp") : log_file;
  const pid_t pid = fork();
  if (pid < 0) return "gnuplot could not be started";
  if (pid == 0) {
    if (chdir(dir.c_str()) != 0) _exit(127);
    // Its warnings (e.g. an empty range when every value is equal) go to a log, not the terminal.
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
    }
    execl(gnuplot.c_str(), "gnuplot", script_file.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int wstatus = 0;
  waitpid(pid, &wstatus, 0);
  const bool ok = WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0;
  std::string why;
  if (!ok) {
    why = "gnuplot failed";
    std::ifstream in(dir + "/" + log);
    std::string line;
    while (std::getline(in, line)) {
      if (line.find_first_not_of(" \t^") != std::string::npos) {
        if (line.size() > 200) line = line.substr(0, 200) + "...";
        why += ": " + line;
        break;
      }
    }
    if (!log_file.empty()) why += " (" + log_file + ")";
  }
  if (log_file.empty()) std::remove((dir + "/" + log).c_str());
  return why;
}

}  // namespace dronesim
