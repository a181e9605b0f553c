#include "engine/telemetry.hpp"

#include <filesystem>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <deque>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace dronesim {

const char* TelemetryWriter::header() {
  return "t,drone,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,x_ref,y_ref,z_ref,w1,w2,w3,w4,"
         "thrust,tau_x,tau_y,tau_z,att_err,saturated,crashed,wind_x,wind_y,wind_z\n";
}

namespace {

/// One row as taken from the world: copies only (what state() and attitude_error() read).
struct Row {
  double t;
  std::uint32_t drone;
  bool saturated, crashed;
  Quadrotor::StateSample x;
  Eigen::Vector3d p_ref;
  Eigen::Vector4d rotors;
  ctrl::Wrench wrench;
  ctrl::ControllerDiagnostics diagnostics;
  Eigen::Vector3d air_W;
};

/// Rows handed to the writer's thread together, with the drones' names they refer to.
struct Batch {
  std::vector<Row> rows;
  std::shared_ptr<const std::vector<std::string>> names;
};

constexpr std::size_t kBatchRows = 512;       // rows handed over at once (about 250 kB)
constexpr std::size_t kBatchesInFlight = 4;   // the caller waits beyond this (memory stays bounded)
constexpr std::size_t kFileBuffer = 1 << 20;  // bytes formatted before each fwrite

}  // namespace

struct TelemetryWriter::Impl {
  std::string path, tmp;
  std::FILE* file = nullptr;

  // The caller's side.
  Batch current;
  std::vector<const DroneDesc*> descs;  ///< whose names current.names holds

  // Shared with the writer's thread, under mu.
  std::mutex mu;
  std::condition_variable cv;
  std::deque<Batch> queue;
  std::vector<std::vector<Row>> spare;  ///< written batches' storage, for the next ones (no page faults)
  std::size_t in_flight = kBatchesInFlight;  ///< batches queued before the caller waits (two log ticks' worth)
  bool writing = false;                      ///< the thread holds a batch
  bool stop = false;
  std::exception_ptr error;
  std::thread thread;

  // The thread's own.
  std::string buffer;

  void put(double v) {
    append_number(buffer, v);
    buffer += ',';
  }
  void put(const std::string& s) {
    buffer += s;
    buffer += ',';
  }

  void format(const Row& r, const std::vector<std::string>& names) {
    const ctrl::State s = Quadrotor::state_of(r.x);
    put(r.t);
    put(names[r.drone]);
    for (int k = 0; k < 3; ++k) put(s.p_W[k]);
    for (int k = 0; k < 3; ++k) put(s.v_W[k]);
    put(s.q_WB.w());
    put(s.q_WB.x());
    put(s.q_WB.y());
    put(s.q_WB.z());
    for (int k = 0; k < 3; ++k) put(s.w_B[k]);
    for (int k = 0; k < 3; ++k) put(r.p_ref[k]);
    for (int k = 0; k < 4; ++k) put(r.rotors[k]);
    put(r.wrench.thrust);
    for (int k = 0; k < 3; ++k) put(r.wrench.torque_B[k]);
    put(r.diagnostics.attitude_error(s.q_WB));
    buffer += r.saturated ? "1," : "0,";
    buffer += r.crashed ? "1," : "0,";
    for (int k = 0; k < 3; ++k) put(r.air_W[k]);
    buffer.back() = '\n';
  }

  void flush_buffer() {
    if (!buffer.empty() && std::fwrite(buffer.data(), 1, buffer.size(), file) != buffer.size()) {
      throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(errno));
    }
    buffer.clear();
  }

  void run() {
    std::unique_lock<std::mutex> lock(mu);
    for (;;) {
      cv.wait(lock, [this] { return stop || !queue.empty(); });
      if (stop) return;
      Batch b = std::move(queue.front());
      queue.pop_front();
      writing = true;
      lock.unlock();
      std::exception_ptr failed;
      try {
        for (const Row& r : b.rows) {
          format(r, *b.names);
          if (buffer.size() > kFileBuffer) flush_buffer();
        }
        if (b.rows.empty()) flush_buffer();  // an empty batch: everything before it to the file
      } catch (...) {
        failed = std::current_exception();
      }
      b.rows.clear();
      lock.lock();
      spare.push_back(std::move(b.rows));
      writing = false;
      if (failed && !error) error = failed;
      if (error) queue.clear();
      cv.notify_all();
    }
  }

  /// Hands the rows taken so far to the thread (waits while it is kBatchesInFlight behind).
  void submit() {
    std::unique_lock<std::mutex> lock(mu);
    cv.wait(lock, [this] { return error || queue.size() < in_flight; });
    rethrow();
    queue.push_back(Batch{std::move(current.rows), current.names});
    if (spare.empty()) {
      current.rows = {};
      current.rows.reserve(kBatchRows);
    } else {
      current.rows = std::move(spare.back());
      spare.pop_back();
    }
    cv.notify_all();
  }

  /// Waits until the thread has written everything handed to it, up to the file's stdio buffer.
  void drain() {
    if (!current.rows.empty()) submit();
    submit();  // an empty batch: the thread's buffer goes to the file
    std::unique_lock<std::mutex> lock(mu);
    cv.wait(lock, [this] { return error || (queue.empty() && !writing); });
    rethrow();
  }

  void rethrow() {
    if (error) std::rethrow_exception(error);
  }

  void stop_thread() {
    {
      std::lock_guard<std::mutex> lock(mu);
      stop = true;
    }
    cv.notify_all();
    if (thread.joinable()) thread.join();
  }
};

TelemetryWriter::TelemetryWriter(std::string path) : impl_(std::make_unique<Impl>()) {
  Impl& w = *impl_;
  w.path = std::move(path);
  w.tmp = w.path + ".tmp";
  w.file = std::fopen(w.tmp.c_str(), "wb");
  if (!w.file) throw std::runtime_error("cannot write " + w.tmp + ": " + std::strerror(errno));
  w.buffer.reserve(kFileBuffer + 4096);
  w.buffer += header();
  // Every batch's storage made and touched now: the memory in use is the same from the first row on.
  for (std::size_t k = 0; k <= kBatchesInFlight + 1; ++k) {
    std::vector<Row> rows(kBatchRows);
    rows.clear();
    (k == 0 ? w.current.rows : w.spare.emplace_back()) = std::move(rows);
  }
  w.thread = std::thread([&w] { w.run(); });
}

TelemetryWriter::~TelemetryWriter() {
  impl_->stop_thread();
  if (impl_->file) {
    std::fclose(impl_->file);
    std::remove(impl_->tmp.c_str());
  }
}

void append_number(std::string& out, double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}

void TelemetryWriter::write(const World& world) {
  Impl& w = *impl_;
  // The names, copied when the drones change (a pointer comparison a drone otherwise).
  bool same = w.current.names && w.descs.size() == world.size();
  for (std::size_t i = 0; same && i < world.size(); ++i) same = w.descs[i] == world.drone(i).desc;
  if (!same) {
    auto names = std::make_shared<std::vector<std::string>>();
    w.descs.clear();
    for (std::size_t i = 0; i < world.size(); ++i) {
      w.descs.push_back(world.drone(i).desc);
      names->push_back(world.drone(i).desc->name);
    }
    if (!w.current.rows.empty()) w.submit();  // rows taken so far keep the names they had
    w.current.names = std::move(names);
  }
  // A large swarm's rows of two log ticks may wait for the thread, so that it formats the one
  // while the world steps to the next (about 2 us a row: 20 ms for 10 000 drones).
  w.in_flight = std::max(kBatchesInFlight, 2 * (world.size() / kBatchRows + 1));
  const double t = world.time();
  for (std::size_t i = 0; i < world.size(); ++i) {
    const DroneRuntime& d = world.drone(i);
    w.current.rows.push_back(Row{t, static_cast<std::uint32_t>(i), d.last_saturated, d.crashed, d.quad->sample(), d.setpoint.p_W,
                                 d.quad->rotor_speeds(), d.last_wrench, d.controller->diagnostics(), d.air_W});
    if (w.current.rows.size() >= kBatchRows) w.submit();
  }
}

void TelemetryWriter::restart() {
  Impl& w = *impl_;
  w.current.rows.clear();
  w.drain();
  w.file = std::freopen(w.tmp.c_str(), "wb", w.file);  // truncates
  if (!w.file) {
    // The stream is closed either way; leave nothing half-written behind.
    const std::string why = std::strerror(errno);
    std::remove(w.tmp.c_str());
    throw std::runtime_error("cannot write " + w.tmp + ": " + why);
  }
  w.buffer += header();  // the thread is idle until the next batch
}

void TelemetryWriter::commit() {
  Impl& w = *impl_;
  w.drain();
  w.stop_thread();
  const bool ok = std::fclose(w.file) == 0;
  w.file = nullptr;
  if (!ok || std::rename(w.tmp.c_str(), w.path.c_str()) != 0) {
    std::remove(w.tmp.c_str());
    throw std::runtime_error("cannot write " + w.path + ": " + std::strerror(errno));
  }
}

std::string write_temporary(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(errno));
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  }
  return tmp;
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = write_temporary(path, text);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  }
}

void check_nothing_in_the_way(const std::string& dir, const std::vector<std::string>& files) {
  for (const std::string& name : files) {
    std::error_code ec;
    if (std::filesystem::is_directory(dir + "/" + name, ec)) {
      throw std::runtime_error("--out " + dir + ": " + name + " is a folder, in the way of the file");
    }
  }
}

void prepare_out_dir(const std::string& dir, const std::vector<std::string>& files) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("--out " + dir + ": cannot create: " + ec.message());
  if (!std::filesystem::is_directory(dir, ec)) throw std::runtime_error("--out " + dir + ": not a folder");
  // Writable: a file made and removed (access(2) answers for the real user, not the effective one).
  const std::string probe = dir + "/.dronesim-probe";
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (!f) throw std::runtime_error("--out " + dir + ": cannot write in it: " + std::strerror(errno));
  std::fclose(f);
  std::remove(probe.c_str());
  check_nothing_in_the_way(dir, files);
}

}  // namespace dronesim
