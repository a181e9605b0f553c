# World, time stepping, wind, scene loading, telemetry and the headless runner.
add_library(dronesim_engine
  scene.cpp
  world.cpp
  parallel.cpp
  telemetry.cpp
  session.cpp
  runner.cpp
  analyze.cpp
  tuning.cpp
)
target_include_directories(dronesim_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(dronesim_engine PRIVATE DRONESIM_SOURCE_ROOT="${DRONESIM_SOURCE_ROOT}")
find_package(Threads REQUIRED)
target_link_libraries(dronesim_engine PUBLIC dronesim_drones nlohmann_json::nlohmann_json Threads::Threads)

# Rendering: kept apart so that `dronesim run` without frames needs no GL at run time.
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
find_package(assimp REQUIRED)
find_package(PNG REQUIRED)
add_library(dronesim_render
  gl_context.cpp
  image.cpp
  renderer.cpp
  capture.cpp
)
target_compile_definitions(dronesim_render PRIVATE DRONESIM_SOURCE_ROOT="${DRONESIM_SOURCE_ROOT}")
target_link_libraries(dronesim_render PUBLIC dronesim_engine PNG::PNG PRIVATE PkgConfig::EPOXY assimp::assimp)
