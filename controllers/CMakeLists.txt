# Pure control math: Eigen only (no Bullet, no GL).
add_library(dronesim_controllers
  pid.cpp
  position_control.cpp
  attitude_control.cpp
  controller.cpp
  metrics.cpp
  care.cpp
  linearize.cpp
  lqr.cpp
  analysis.cpp
  trajectory.cpp
  assignment.cpp
)
target_include_directories(dronesim_controllers PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/dronesim>)
target_link_libraries(dronesim_controllers PUBLIC Eigen3::Eigen)
