# Benchmarks (Google Benchmark); built with the project, not run by ctest.
find_package(benchmark REQUIRED)
add_executable(dronesim_bench bench.cpp)
target_link_libraries(dronesim_bench PRIVATE dronesim_render benchmark::benchmark)
target_compile_definitions(dronesim_bench PRIVATE DRONESIM_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
