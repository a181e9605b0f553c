# Quadrotor model: parameters, rotors and motors, mixer, the Bullet body.
add_library(dronesim_drones
  input_error.cpp
  mixer.cpp
  model.cpp
  quadrotor.cpp
)
target_include_directories(dronesim_drones PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(dronesim_drones SYSTEM PUBLIC ${BULLET_INCLUDE_DIRS})
target_link_libraries(dronesim_drones PUBLIC dronesim_controllers yaml-cpp PkgConfig::BULLET)
