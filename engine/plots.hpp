// plots.png: what a run looked like, drawn by gnuplot from samples the session keeps as it runs.
// Up to kPerDrone drones, each drone's position against its reference per axis, attitude error,
// thrust and rotor speeds (the [w_min, w_max] range shaded); beyond, the swarm's aggregates over
// time: worst and median tracking error, closest approach, crashed count and the spread of
// rotor speeds. Memory is bounded however long the run: past 2 kMaxSamples samples every other
// one is dropped and the stride doubles, so a plot holds kMaxSamples to 2 kMaxSamples points.
#pragma once

#include <string>
#include <vector>

namespace dronesim {

class World;

class PlotRecorder {
 public:
  static constexpr std::size_t kPerDrone = 8;       ///< more drones than this: the swarm's aggregates
  static constexpr std::size_t kMaxSamples = 2000;  ///< points per curve, at least (when the run has them)

  /// One sample of the world (at the log rate); `closest` is the closest pair's distance now, m
  /// (infinity when no pair was within the search's reach).
  void add(const World& world, double closest);
  /// A reset: the run starts again.
  void clear();
  std::size_t samples() const { return rows_.size() / (width_ ? width_ : 1); }

  /// The gnuplot script, its data inline, that draws the plots into `png` (a file name gnuplot
  /// is given verbatim).
  std::string script(const World& world, const std::string& title, const std::string& png) const;

 private:
  std::size_t width_ = 0;  ///< numbers per sample
  long stride_ = 1;        ///< log samples per kept sample
  long seen_ = 0;          ///< log samples offered since the start
  std::vector<double> rows_;
};

/// Runs gnuplot on `script_file` in folder `dir`; returns "" or why nothing was drawn (not
/// installed, or gnuplot's first line of complaint). Its output goes to `log_file` (relative to
/// dir; "" discards it).
std::string run_gnuplot(const std::string& dir, const std::string& script_file, const std::string& log_file);

/// Double-quoted for gnuplot (which reads backslash escapes in "...").
std::string gnuplot_string(const std::string& s);

}  // namespace dronesim
