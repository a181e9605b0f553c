#include "engine/input.hpp"

namespace dronesim {

const std::vector<KeyInfo>& key_table() {
  static const std::vector<KeyInfo> keys = {
      {"f", "F", "follow the selection"},
      {"v", "V", "reset the view to the scene's camera"},
      {"c", "C", "centre the view on the selection"},
      {"g", "G", "click picks the ground / the target plane"},
      {"space", "Space", "pause / resume"},
      {"period", ". (period)", "single step while paused"},
      {"r", "R", "reset"},
      {"p", "P", "push the selection"},
      {"a", "A", "select all"},
      {"tab", "Tab", "select the next drone"},
      {"f1", "F1 / H", "this help"},
  };
  return keys;
}

const std::vector<std::string>& known_keys() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const KeyInfo& k : key_table()) out.emplace_back(k.name);
    return out;
  }();
  return names;
}

}  // namespace dronesim
