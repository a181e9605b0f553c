# Rendering: OpenGL on a world snapshot, the camera, EGL context, images, frame/video capture.
# Kept apart from the engine so that `dronesim run` without frames needs no GL at run time.
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET GLOBAL epoxy)
find_package(PNG REQUIRED)
# The GL-free half: the camera and the render list (what a view draws), tested without a context.
add_library(dronesim_render_list
  camera.cpp
  render_list.cpp
)
target_link_libraries(dronesim_render_list PUBLIC dronesim_engine)
add_library(dronesim_render
  gl_context.cpp
  image.cpp
  renderer.cpp
  capture.cpp
  onboard.cpp
)
target_compile_definitions(dronesim_render PRIVATE DRONESIM_SOURCE_ROOT="${DRONESIM_SOURCE_ROOT}")
target_link_libraries(dronesim_render PUBLIC dronesim_render_list PNG::PNG PkgConfig::EPOXY)
