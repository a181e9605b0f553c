# dronesim from another C++ project: an installed dronesim (cmake --install), found by
# find_package. Build: cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.25)
project(dronesim_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(dronesim 0.1 REQUIRED)
add_executable(hover_bench main.cpp)
target_link_libraries(hover_bench PRIVATE dronesim::engine)
# Where the installed scenes are, for the example's default argument.
target_compile_definitions(hover_bench PRIVATE DRONESIM_DATA_DIR="${dronesim_DATA_DIR}")
