// The fields a person may change while drones fly (panel widgets and scripted `set` events),
// with their ranges: one table for the sliders, the typed values and the scripted events, so
// that a value out of range, negative or NaN is refused in one place, before any controller.
// Controller fields use the scene file's names (gains.kp, lqr.q, ...); see scenes/README.md.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "controllers/controller.hpp"
#include "engine/input.hpp"
#include "engine/scene.hpp"

namespace dronesim {

struct FieldSpec {
  enum class Scope { controller, drone, world };
  enum class Type { number, toggle, choice };
  std::string name;  ///< e.g. "gains.kp"
  Scope scope = Scope::controller;
  Type type = Type::number;
  int size = 1;                      ///< numbers per value
  double min = 0.0;                  ///< smallest value allowed
  bool min_open = false;             ///< min itself is not allowed
  double max = 0.0;                  ///< largest value allowed
  std::vector<std::string> choices;  ///< Type::choice
  std::string unit;
};

const std::vector<FieldSpec>& field_specs();
/// nullptr for an unknown name.
const FieldSpec* find_field(std::string_view name);

/// Why `value` does not fit `spec` ("" when it does): wrong count, not finite, out of range,
/// not one of the choices.
std::string check_value(const FieldSpec& spec, const FieldValue& value);

/// Sets a controller field on `config` after check_value; returns the reason when refused
/// (and leaves `config` as it was).
std::string apply_controller_field(ctrl::ControllerConfig& config, std::string_view field, const FieldValue& value);
/// Reads a controller field (numbers, or the choice's name).
FieldValue controller_field(const ctrl::ControllerConfig& config, std::string_view field);

/// Sets a world field (wind.velocity, wind.turbulence); returns the reason when refused.
std::string apply_world_field(WindDesc& wind, std::string_view field, const FieldValue& value);

}  // namespace dronesim
