include(GoogleTest)

function(dronesim_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE DRONESIM_SOURCE_ROOT="${PROJECT_SOURCE_DIR}"
                                             DRONESIM_BINARY="$<TARGET_FILE:dronesim>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# controllers/: Eigen only.
dronesim_test(test_pid SOURCES test_pid.cpp LIBS dronesim_controllers)
dronesim_test(test_attitude SOURCES test_attitude.cpp LIBS dronesim_controllers)
dronesim_test(test_metrics SOURCES test_metrics.cpp LIBS dronesim_controllers)
dronesim_test(test_trajectory SOURCES test_trajectory.cpp LIBS dronesim_controllers)
dronesim_test(test_assignment SOURCES test_assignment.cpp LIBS dronesim_controllers)
# drones/ and engine/.
dronesim_test(test_mixer SOURCES test_mixer.cpp LIBS dronesim_drones)
dronesim_test(test_physics SOURCES test_physics.cpp LIBS dronesim_engine)
dronesim_test(test_scene SOURCES test_scene.cpp LIBS dronesim_engine)
dronesim_test(test_closed_loop SOURCES test_closed_loop.cpp LIBS dronesim_engine)
dronesim_test(test_cli SOURCES test_cli.cpp LIBS dronesim_engine)
add_dependencies(test_cli dronesim)
dronesim_test(test_lqr SOURCES test_lqr.cpp LIBS dronesim_controllers)
dronesim_test(test_ziegler_nichols SOURCES test_ziegler_nichols.cpp LIBS dronesim_engine)
dronesim_test(test_session SOURCES test_session.cpp LIBS dronesim_engine)
dronesim_test(test_telemetry SOURCES test_telemetry.cpp LIBS dronesim_engine)
dronesim_test(test_plots SOURCES test_plots.cpp LIBS dronesim_engine)
dronesim_test(test_urdf SOURCES test_urdf.cpp LIBS dronesim_render_list)
dronesim_test(test_accuracy SOURCES test_accuracy.cpp LIBS dronesim_engine)
dronesim_test(test_downwash SOURCES test_downwash.cpp LIBS dronesim_engine)
dronesim_test(test_separation SOURCES test_separation.cpp LIBS dronesim_engine)
dronesim_test(test_swarm SOURCES test_swarm.cpp LIBS dronesim_engine)
dronesim_test(test_worlds SOURCES test_worlds.cpp LIBS dronesim_engine)
dronesim_test(test_envs SOURCES test_envs.cpp LIBS dronesim_engine)
dronesim_test(test_flight_quality SOURCES test_flight_quality.cpp LIBS dronesim_interaction)
dronesim_test(test_camera SOURCES test_camera.cpp LIBS dronesim_render)
dronesim_test(test_render_list SOURCES test_render_list.cpp LIBS dronesim_render_list)
dronesim_test(test_interaction SOURCES test_interaction.cpp LIBS dronesim_interaction)

# Rendering through EGL (llvmpipe on CI). The goldens are compared, never skipped.
dronesim_test(test_render SOURCES test_render.cpp LIBS dronesim_render)
target_compile_definitions(test_render PRIVATE DRONESIM_TEST_OUTPUT="${PROJECT_BINARY_DIR}/test-output")
dronesim_test(test_onboard SOURCES test_onboard.cpp LIBS dronesim_render)
target_compile_definitions(test_onboard PRIVATE DRONESIM_TEST_OUTPUT="${PROJECT_BINARY_DIR}/test-output")
# The GUI: panel golden (headless), the window under xvfb-run, record in the window -> replay.
dronesim_test(test_gui SOURCES test_gui.cpp LIBS dronesim_gui)
target_compile_definitions(test_gui PRIVATE DRONESIM_TEST_OUTPUT="${PROJECT_BINARY_DIR}/test-output")
add_dependencies(test_gui dronesim)
# Regenerates the goldens on purpose; look at tests/golden/*.png before committing them.
add_custom_target(update-goldens
  COMMAND ${CMAKE_COMMAND} -E env DRONESIM_UPDATE_GOLDENS=1 $<TARGET_FILE:test_render> --gtest_filter=Golden.*
  COMMAND ${CMAKE_COMMAND} -E env DRONESIM_UPDATE_GOLDENS=1 $<TARGET_FILE:test_gui> --gtest_filter=Golden.*
  COMMAND ${CMAKE_COMMAND} -E env DRONESIM_UPDATE_GOLDENS=1 $<TARGET_FILE:test_onboard> --gtest_filter=Golden.*
  DEPENDS test_render test_gui test_onboard
  COMMENT "Re-rendering tests/golden/*.png")

# Soak, shortened: 100 drones for 60 s of simulated time, twice; steady memory and identical
# summaries. The full hour: tools/soak.py (README "Reliability").
add_test(NAME Soak.Shortened
         COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/soak.py --duration 60 --binary $<TARGET_FILE:dronesim>)
set_tests_properties(Soak.Shortened PROPERTIES TIMEOUT 600)

# dronesim as an installed C++ library: examples/cpp built against a staged install (DESTDIR).
# Not in the sanitizer build, whose libraries need the sanitizers' runtime to link (the
# example's build knows nothing of it); the packaging is the same.
if(NOT DRONESIM_SANITIZE)
  # 1e5 drones, one tick, files written and the process gone well inside the time-out (the
  # quadratic teardown took 460 s here; now about 9 s, most of it loading).
  add_test(NAME Reliability.AHundredThousandDronesExitPromptly
           COMMAND $<TARGET_FILE:dronesim> run ${PROJECT_SOURCE_DIR}/tests/scenes/grid_100k.yaml --no-plots
                   --out ${PROJECT_BINARY_DIR}/test-output/grid_100k)
  set_tests_properties(Reliability.AHundredThousandDronesExitPromptly PROPERTIES TIMEOUT 120)
  add_test(NAME Install.OutOfTreeExampleBuildsAgainstTheInstalledTree
           COMMAND ${PROJECT_SOURCE_DIR}/tests/install_example.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(Install.OutOfTreeExampleBuildsAgainstTheInstalledTree PROPERTIES TIMEOUT 600)
endif()

# Python-driven tests (pytest, Debian python3-pytest): one CTest test per `def test_...` in each
# file, so that ctest -j spreads them and names the one that failed.
find_package(Python3 COMPONENTS Interpreter)
option(DRONESIM_REQUIRE_PYTEST "Fail the configure step when pytest is missing (CI)" OFF)
set(have_pytest FALSE)
if(Python3_Interpreter_FOUND)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest" RESULT_VARIABLE pytest_rc OUTPUT_QUIET ERROR_QUIET)
  if(pytest_rc EQUAL 0)
    set(have_pytest TRUE)
  endif()
endif()
if(NOT have_pytest AND DRONESIM_REQUIRE_PYTEST)
  message(FATAL_ERROR "pytest is missing for ${Python3_EXECUTABLE} (Debian: python3-pytest; tools/setup.sh installs it)")
elseif(NOT have_pytest)
  message(WARNING "pytest not found: the Python-driven tests (tests/python) are not registered")
endif()
function(dronesim_pytest file prefix)
  if(NOT have_pytest)
    return()
  endif()
  set(path ${CMAKE_CURRENT_SOURCE_DIR}/python/${file})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${path})
  file(STRINGS ${path} defs REGEX "^def test_")
  foreach(def ${defs})
    string(REGEX REPLACE "^def (test_[A-Za-z0-9_]+).*" "\\1" name "${def}")
    add_test(NAME ${prefix}.${name}
             COMMAND ${CMAKE_COMMAND} -E env DRONESIM_BIN=$<TARGET_FILE:dronesim> ${ARGN}
                     ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${path}::${name}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    # A test pytest skips (e.g. the gymnasium one, where gymnasium is absent) shows as skipped.
    set_tests_properties(${prefix}.${name} PROPERTIES TIMEOUT 600 SKIP_REGULAR_EXPRESSION "[0-9]+ skipped")
  endforeach()
endfunction()
dronesim_pytest(test_sweep.py Sweep)
# The Python module (built when python3-dev and pybind11-dev are there; CI requires it).
if(TARGET dronesim_python)
  dronesim_pytest(test_python.py Python PYTHONPATH=${PROJECT_BINARY_DIR}/python)
  dronesim_pytest(test_sensors.py PythonSensors PYTHONPATH=${PROJECT_BINARY_DIR}/python)
  dronesim_pytest(test_envs.py PythonEnvs PYTHONPATH=${PROJECT_BINARY_DIR}/python)
endif()
