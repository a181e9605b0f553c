# Reading configuration files: checked YAML access (one-line FILE:LINE:COL errors, unknown keys
# with a suggestion) and the controller block shared by model files and scenes.
add_library(dronesim_config
  yaml_map.cpp
  controller_config.cpp
  assets.cpp
  overrides.cpp
)
target_include_directories(dronesim_config PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/dronesim>)
target_compile_definitions(dronesim_config PRIVATE DRONESIM_SOURCE_ROOT="${DRONESIM_SOURCE_ROOT}")
target_link_libraries(dronesim_config PUBLIC dronesim_controllers yaml-cpp)
