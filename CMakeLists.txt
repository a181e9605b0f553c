cmake_minimum_required(VERSION 3.25)
project(dronesim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(DRONESIM_WERROR "Treat warnings as errors" OFF)
# The libraries also go into the Python module (a shared object), so all code is position independent.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
option(DRONESIM_TESTS "Build the tests" ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(DRONESIM_WERROR)
  add_compile_options(-Werror)
endif()

# AddressSanitizer + UndefinedBehaviorSanitizer (the "asan" preset). float-cast-overflow is
# named because GCC leaves it out of "undefined"; an out-of-range float->integer cast is
# exactly the class of bug the loaders must not have. Any UB report aborts the test.
option(DRONESIM_SANITIZE "Build with ASan and UBSan" OFF)
if(DRONESIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow
                      -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
  add_compile_definitions(DRONESIM_SANITIZE)
endif()
# libFuzzer targets (fuzz/), clang only. Everything is built with coverage instrumentation
# so the fuzzer sees the loaders' branches; only the fuzz executables link libFuzzer's main.
option(DRONESIM_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(DRONESIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DRONESIM_FUZZ needs clang (libFuzzer); configure with CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG QUIET)
find_package(PkgConfig REQUIRED)
# Double-precision Bullet: the float64 build ships its own pkg-config file.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)

# Where the binaries look for assets/ and scenes/ when not told otherwise.
set(DRONESIM_SOURCE_ROOT "${CMAKE_CURRENT_SOURCE_DIR}")
include(GNUInstallDirs)

add_subdirectory(controllers)
add_subdirectory(config)
add_subdirectory(drones)
add_subdirectory(engine)
add_subdirectory(render)
add_subdirectory(gui)
add_subdirectory(app)
add_subdirectory(bench)
add_subdirectory(python)

# dronesim as a C++ library: `cmake --install build [--prefix P]` puts the headers under
# P/include/dronesim, the static libraries, the dronesim binary, assets/ and scenes/ under
# P/share/dronesim, and P/lib/cmake/dronesim/dronesimConfig.cmake, so that another project's
# find_package(dronesim) gives dronesim::engine, dronesim::render and the rest (examples/cpp/).
set(dronesim_libraries dronesim_controllers dronesim_config dronesim_drones dronesim_engine dronesim_render_list dronesim_render)
foreach(lib IN LISTS dronesim_libraries)
  string(REPLACE "dronesim_" "" short ${lib})
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${short})
endforeach()
install(TARGETS ${dronesim_libraries} EXPORT dronesimTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS dronesim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY controllers config drones engine render DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dronesim FILES_MATCHING PATTERN "*.hpp")
install(DIRECTORY assets scenes DESTINATION ${CMAKE_INSTALL_DATADIR}/dronesim)
install(EXPORT dronesimTargets NAMESPACE dronesim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dronesim)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/dronesimConfig.cmake.in ${PROJECT_BINARY_DIR}/dronesimConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dronesim PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dronesimConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/dronesimConfig.cmake ${PROJECT_BINARY_DIR}/dronesimConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dronesim)

if(DRONESIM_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(DRONESIM_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()
