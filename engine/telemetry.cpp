#include "engine/telemetry.hpp"

#include <filesystem>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <stdexcept>

namespace dronesim {

const char* TelemetryWriter::header() {
  return "t,drone,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,x_ref,y_ref,z_ref,w1,w2,w3,w4,"
         "thrust,tau_x,tau_y,tau_z,att_err,saturated,crashed,wind_x,wind_y,wind_z\n";
}

TelemetryWriter::TelemetryWriter(std::string path) : path_(std::move(path)), tmp_(path_ + ".tmp") {
  file_ = std::fopen(tmp_.c_str(), "wb");
  if (!file_) throw std::runtime_error("cannot write " + tmp_ + ": " + std::strerror(errno));
  buffer_.reserve(1 << 20);
  buffer_ += header();
}

TelemetryWriter::~TelemetryWriter() {
  if (file_) {
    std::fclose(file_);
    std::remove(tmp_.c_str());
  }
}

void append_number(std::string& out, double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}

void TelemetryWriter::put(double v) {
  append_number(buffer_, v);
  buffer_ += ',';
}

void TelemetryWriter::put(const char* s) {
  buffer_ += s;
  buffer_ += ',';
}

void TelemetryWriter::write(const World& world) {
  const double t = world.time();
  for (std::size_t i = 0; i < world.size(); ++i) {
    const DroneRuntime& d = world.drone(i);
    const ctrl::State s = d.quad->state();
    put(t);
    put(d.desc->name.c_str());
    for (int k = 0; k < 3; ++k) put(s.p_W[k]);
    for (int k = 0; k < 3; ++k) put(s.v_W[k]);
    put(s.q_WB.w());
    put(s.q_WB.x());
    put(s.q_WB.y());
    put(s.q_WB.z());
    for (int k = 0; k < 3; ++k) put(s.w_B[k]);
    for (int k = 0; k < 3; ++k) put(d.setpoint.p_W[k]);
    for (int k = 0; k < 4; ++k) put(d.quad->rotor_speeds()[k]);
    put(d.last_wrench.thrust);
    for (int k = 0; k < 3; ++k) put(d.last_wrench.torque_B[k]);
    put(d.controller->diagnostics().attitude_error(s.q_WB));
    put(d.last_saturated ? "1" : "0");
    put(d.crashed ? "1" : "0");
    for (int k = 0; k < 3; ++k) put(d.air_W[k]);
    buffer_.back() = '\n';
  }
  if (buffer_.size() > (1 << 20) - 4096) flush();
}

void TelemetryWriter::flush() {
  if (!buffer_.empty() && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) {
    throw std::runtime_error("cannot write " + tmp_ + ": " + std::strerror(errno));
  }
  buffer_.clear();
}

void TelemetryWriter::restart() {
  buffer_.clear();
  file_ = std::freopen(tmp_.c_str(), "wb", file_);  // truncates
  if (!file_) {
    // The stream is closed either way; leave nothing half-written behind.
    const std::string why = std::strerror(errno);
    std::remove(tmp_.c_str());
    throw std::runtime_error("cannot write " + tmp_ + ": " + why);
  }
  buffer_ += header();
}

void TelemetryWriter::commit() {
  flush();
  const bool ok = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok || std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    std::remove(tmp_.c_str());
    throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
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
