# World, time stepping, wind, scene loading, telemetry and the headless runner.
add_library(dronesim_engine
  scene.cpp
  world.cpp
  flight_world.cpp
  parallel.cpp
  telemetry.cpp
  session.cpp
  downwash.cpp
  separation.cpp
  swarm.cpp
  tunable.cpp
  input.cpp
  snapshot.cpp
  runner.cpp
  analyze.cpp
  ziegler_nichols.cpp
  mesh.cpp
  plots.cpp
  obstacles.cpp
  dryden.cpp
  sensors.cpp
  ray_cast.cpp
  env_core.cpp
)
target_include_directories(dronesim_engine PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/dronesim>)
target_compile_definitions(dronesim_engine PRIVATE DRONESIM_SOURCE_ROOT="${DRONESIM_SOURCE_ROOT}")
find_package(Threads REQUIRED)
find_package(assimp REQUIRED)
target_link_libraries(dronesim_engine PUBLIC dronesim_drones nlohmann_json::nlohmann_json Threads::Threads PRIVATE assimp::assimp)

