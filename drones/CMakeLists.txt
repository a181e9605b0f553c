# Quadrotor model: parameters, rotors and motors, mixer, the Bullet body.
add_library(dronesim_drones
  mixer.cpp
  model.cpp
  quadrotor.cpp
  sensor_desc.cpp
  urdf.cpp
)
# URDF models: urdfdom for links, joints and inertials; TinyXML (which urdfdom uses) for the rest.
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom console_bridge tinyxml)
target_include_directories(dronesim_drones PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/dronesim>)
target_include_directories(dronesim_drones SYSTEM PUBLIC ${BULLET_INCLUDE_DIRS})
target_link_libraries(dronesim_drones PUBLIC dronesim_config dronesim_controllers PkgConfig::BULLET PRIVATE PkgConfig::URDFDOM)
