# The interaction layer (input events -> session commands): no ImGui, no GLFW, so that headless
# runs and tests use the same path as the window.
add_library(dronesim_interaction interaction.cpp pacing.cpp)
target_link_libraries(dronesim_interaction PUBLIC dronesim_render)

# The window and the panel: Dear ImGui (Debian's libimgui-dev) with its GLFW and OpenGL3
# backends, which Debian ships as sources; GL entry points through libepoxy.
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(X11 REQUIRED IMPORTED_TARGET x11)  # the display-lost handler (display_lost.hpp)
set(IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends)
add_library(dronesim_gui
  panel.cpp
  camera_inset.cpp
  overlay.cpp
  window.cpp
  display_lost.cpp
  ${IMGUI_BACKENDS}/imgui_impl_opengl3.cpp
  ${IMGUI_BACKENDS}/imgui_impl_glfw.cpp
)
# Not our code: built as shipped, without our warning flags; the OpenGL3 backend takes epoxy's
# declarations instead of its own loader.
set_source_files_properties(${IMGUI_BACKENDS}/imgui_impl_opengl3.cpp ${IMGUI_BACKENDS}/imgui_impl_glfw.cpp
  PROPERTIES COMPILE_OPTIONS "-w;-include;epoxy/gl.h" COMPILE_DEFINITIONS IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
target_include_directories(dronesim_gui PUBLIC /usr/include/imgui/backends)
target_link_libraries(dronesim_gui PUBLIC dronesim_interaction PkgConfig::IMGUI PkgConfig::GLFW PkgConfig::EPOXY PkgConfig::X11)
