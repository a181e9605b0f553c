// Bad-input reporting and checked YAML field access shared by the model and scene loaders.
// Every error is one line "FILE:LINE:COL: FIELD: what is wrong" (line and column 1-based).
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace dronesim {

class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, int line, int col, const std::string& field, const std::string& what);
  const std::string& field() const { return field_; }
  int line() const { return line_; }

 private:
  std::string field_;
  int line_;
};

/// Input files (scenes, models, linear systems, recordings) larger than this are refused.
inline constexpr std::uintmax_t kMaxInputBytes = 16u << 20;

/// Loads a YAML file (one document, a regular file within kMaxInputBytes); unreadable files,
/// syntax errors, duplicate keys and second documents become InputError.
YAML::Node load_yaml_file(const std::string& path);

/// A YAML mapping read with checks: every key must be known; every value the right type,
/// finite, and within its bounds. `path` names the map in messages ("drones[0].controller").
class YamlMap {
 public:
  YamlMap(const YAML::Node& node, std::string file, std::string path, std::initializer_list<std::string_view> keys);

  bool has(std::string_view key) const;
  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }
  std::string field(std::string_view key) const;

  double number(std::string_view key, std::optional<double> fallback = std::nullopt) const;
  double positive(std::string_view key, std::optional<double> fallback = std::nullopt) const;
  double non_negative(std::string_view key, std::optional<double> fallback = std::nullopt) const;
  int positive_int(std::string_view key, std::optional<int> fallback = std::nullopt) const;
  bool boolean(std::string_view key, std::optional<bool> fallback = std::nullopt) const;
  std::string string(std::string_view key, std::optional<std::string> fallback = std::nullopt) const;
  Eigen::VectorXd vector(std::string_view key, int size, std::optional<Eigen::VectorXd> fallback = std::nullopt) const;
  Eigen::Vector3d vec3(std::string_view key, std::optional<Eigen::Vector3d> fallback = std::nullopt) const;
  /// A nested map with its own allowed keys.
  YamlMap map(std::string_view key, std::initializer_list<std::string_view> keys) const;

  /// A finite number at an arbitrary node (e.g. a matrix entry), reported as `field`.
  double number_at(const YAML::Node& n, const std::string& field) const;

  /// Error at the value of `key` (or at this map when the key is absent).
  [[noreturn]] void fail(std::string_view key, const std::string& what) const;
  /// Error at an arbitrary node.
  [[noreturn]] void fail_at(const YAML::Node& at, const std::string& field, const std::string& what) const;

 private:
  YAML::Node required(std::string_view key) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
};

}  // namespace dronesim
