// An estimator test bench's first step, outside dronesim's tree: load a scene, step it, read
// the state. Usage: hover_bench [SCENE.yaml] [SECONDS]
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "engine/scene.hpp"
#include "engine/session.hpp"

int main(int argc, char** argv) {
  const std::string scene_file = argc > 1 ? argv[1] : std::string(DRONESIM_DATA_DIR) + "/scenes/default.yaml";
  const double seconds = argc > 2 ? std::atof(argv[2]) : 2.0;
  try {
    const dronesim::Scene scene = dronesim::load_scene(scene_file);
    dronesim::Session session(scene, {});  // no output folder: nothing written
    session.step_until(seconds);
    const dronesim::World& world = session.world();
    std::printf("%s: t = %.3f s, %zu drones\n", scene.name.c_str(), world.time(), world.size());
    for (std::size_t i = 0; i < world.size(); ++i) {
      const dronesim::DroneRuntime& d = world.drone(i);
      const auto x = d.quad->state();
      std::printf("%s p = [%.4f, %.4f, %.4f] m, v = [%.4f, %.4f, %.4f] m/s, target [%.4f, %.4f, %.4f]\n", d.desc->name.c_str(),
                  x.p_W.x(), x.p_W.y(), x.p_W.z(), x.v_W.x(), x.v_W.y(), x.v_W.z(), d.setpoint.p_W.x(), d.setpoint.p_W.y(),
                  d.setpoint.p_W.z());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hover_bench: %s\n", e.what());
    return 2;
  }
  return 0;
}
