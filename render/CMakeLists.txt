# Rendering: OpenGL on a world snapshot, the camera, EGL context, images, frame/video capture.
# Kept apart from the engine so that `dronesim run` without frames needs no GL at run time.
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET GLOBAL epoxy)
find_package(assimp REQUIRED)
find_package(PNG REQUIRED)
add_library(dronesim_render
  camera.cpp
  gl_context.cpp
  image.cpp
  renderer.cpp
  capture.cpp
)
target_compile_definitions(dronesim_render PRIVATE DRONESIM_SOURCE_ROOT="${DRONESIM_SOURCE_ROOT}")
target_link_libraries(dronesim_render PUBLIC dronesim_engine PNG::PNG PkgConfig::EPOXY PRIVATE assimp::assimp)
