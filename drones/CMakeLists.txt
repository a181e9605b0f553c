# Quadrotor model: parameters, rotors and motors, mixer, the Bullet body.
add_library(dronesim_drones
  mixer.cpp
  model.cpp
  quadrotor.cpp
  sensor_desc.cpp
)
target_include_directories(dronesim_drones PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(dronesim_drones SYSTEM PUBLIC ${BULLET_INCLUDE_DIRS})
target_link_libraries(dronesim_drones PUBLIC dronesim_config dronesim_controllers PkgConfig::BULLET)
