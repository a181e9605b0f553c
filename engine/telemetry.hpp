// telemetry.csv: one row per drone per log tick. Columns (SI, world frame except w*):
//   t,drone,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,x_ref,y_ref,z_ref,w1,w2,w3,w4,
//   thrust,tau_x,tau_y,tau_z,att_err,saturated,crashed,wind_x,wind_y,wind_z
// thrust/tau: the controller's last wrench (N, N*m); att_err: angle to the desired attitude
// (rad); saturated, crashed: 0/1; wind_*: the air's velocity at the drone (the steady wind plus
// its gusts, whichever model), m/s. Numbers are written shortest-round-trip (std::to_chars), so
// the file is byte-identical for identical runs.
#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "engine/world.hpp"

namespace dronesim {

/// Rows are taken from the world on the caller's thread (plain copies of what they show) and
/// converted, formatted and written by a thread of the writer's own, in order: the file's bytes
/// are the same as if it were all done in write(), and the simulation does not wait for the
/// formatting (about 2 us a row) where a second core is free. An I/O error on that thread is
/// thrown by the next write(), restart() or commit().
class TelemetryWriter {
 public:
  /// Opens path + ".tmp"; commit() renames it to path. Throws std::runtime_error on I/O failure.
  explicit TelemetryWriter(std::string path);
  ~TelemetryWriter();  ///< an uncommitted file is removed
  TelemetryWriter(const TelemetryWriter&) = delete;
  TelemetryWriter& operator=(const TelemetryWriter&) = delete;

  void write(const World& world);  ///< one row for every drone at the world's current time
  /// Drops every row written so far (the file is the header again): a reset starts a new run,
  /// and one file holds one run, its time column increasing, as summary.json describes it.
  void restart();
  void commit();

  static const char* header();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Appends v in its shortest round-trip form (std::to_chars): every number the output files hold,
/// so identical runs give identical bytes.
void append_number(std::string& out, double v);

/// Writes `text` to path + ".tmp" and renames it onto path.
void write_file_atomically(const std::string& path, const std::string& text);
/// The run's output folder `dir`, made with its parents and checked before any work is done: a
/// std::runtime_error with one line, "--out DIR: cannot create: ...", "--out DIR: cannot write
/// in it: ..." or "--out DIR: NAME is a folder, in the way of the file", otherwise nothing.
void prepare_out_dir(const std::string& dir, const std::vector<std::string>& files);
/// The last of those checks alone (before the files are put in place at the end of a run).
void check_nothing_in_the_way(const std::string& dir, const std::vector<std::string>& files);
/// Writes `text` to path + ".tmp" and returns that name (the caller renames or removes it).
std::string write_temporary(const std::string& path, const std::string& text);

}  // namespace dronesim
