find_package(GTest REQUIRED)
include(GoogleTest)
# The checks written in Python read YAML (and the experiments plot).
set(UGV_SYSTEM_PYTHON /usr/bin/python3 CACHE FILEPATH "Python 3 with python3-matplotlib, -yaml and -pil")

# Tests mirror the sources: tests/<dir>/.../<name>_test.cpp tests <dir>/.../<name>.
# One test executable per area, test_<area>, built from every .cpp below
# tests/<dir> (sub-folders included), except sub-folders that are areas of
# their own (EXCLUDE).
# Tests whose names match SERIAL (a gtest filter, e.g. "Realtime*") run with
# nothing else beside them (RUN_SERIAL): they measure wall-clock deadlines.
# Tests whose names match SLOW get the label slow (ctest -LE slow skips them).
# PREFIX goes before every test's ctest name (e.g. "foreign.": ctest -R foreign).
# FIXTURE makes every test of the area require that ctest fixture.
#   ugv_test_area(area dir [EXCLUDE subdir...] [SERIAL filter] [SLOW filter] [PREFIX p] [FIXTURE f] DEPS lib...)
function(ugv_test_area area dir)
  cmake_parse_arguments(arg "" "SERIAL;SLOW;PREFIX;FIXTURE" "EXCLUDE;DEPS" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  foreach(sub ${arg_EXCLUDE})
    list(FILTER sources EXCLUDE REGEX "^${CMAKE_CURRENT_SOURCE_DIR}/${dir}/${sub}/")
  endforeach()
  if(NOT sources)
    return()
  endif()
  add_executable(test_${area} ${sources})
  target_link_libraries(test_${area} PRIVATE ${arg_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_${area} PRIVATE
    UGV_SOURCE_DIR="${PROJECT_SOURCE_DIR}" UGV_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set(discover DISCOVERY_TIMEOUT 60 TEST_PREFIX "${arg_PREFIX}")
  set(fixture "")
  if(arg_FIXTURE)
    set(fixture FIXTURES_REQUIRED ${arg_FIXTURE})
  endif()
  if(arg_SERIAL)
    gtest_discover_tests(test_${area} ${discover} TEST_FILTER "-${arg_SERIAL}" PROPERTIES ${fixture})
    gtest_discover_tests(test_${area} ${discover} TEST_FILTER "${arg_SERIAL}"
                         PROPERTIES RUN_SERIAL TRUE LABELS serial ${fixture})
  elseif(arg_SLOW)
    gtest_discover_tests(test_${area} ${discover} TEST_FILTER "-${arg_SLOW}" PROPERTIES ${fixture})
    gtest_discover_tests(test_${area} ${discover} TEST_FILTER "${arg_SLOW}" PROPERTIES LABELS slow ${fixture})
  else()
    gtest_discover_tests(test_${area} ${discover} PROPERTIES ${fixture})
  endif()
endfunction()

ugv_test_area(common common EXCLUDE dds DEPS ugv_common)
ugv_test_area(sensor sensor DEPS ugv_sensor)
ugv_test_area(channel channel DEPS ugv_channel)
ugv_test_area(controller controller DEPS ugv_controller)
ugv_test_area(actuator actuator DEPS ugv_actuator)
ugv_test_area(scenario scenario DEPS ugv_scenario)
ugv_test_area(sim sim DEPS ugv_simcore)
# Seeds 6-20 of the nominal scenarios (and 6-10 of the eight without its fourth
# moving obstacle): about 50 runs of 1-30 s each. Each
# run records its error in acceptance_runs/; after them all, the medians over
# seeds 1-20 are checked (skipped unless all 20 ran).
set(acceptance_runs ${PROJECT_BINARY_DIR}/acceptance_runs)
ugv_test_area(acceptance acceptance SLOW "UntunedSeeds/*" FIXTURE acceptance_runs DEPS ugv_simcore)
target_compile_definitions(test_acceptance PRIVATE UGV_ACCEPTANCE_RUNS_DIR="${acceptance_runs}")
add_test(NAME acceptance.clear_recorded_runs COMMAND ${CMAKE_COMMAND} -E rm -rf ${acceptance_runs})
set_tests_properties(acceptance.clear_recorded_runs PROPERTIES FIXTURES_SETUP acceptance_runs)
add_test(NAME acceptance.medians_over_seeds_1_to_20
         COMMAND ${UGV_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/acceptance/check_medians.py ${acceptance_runs})
set_tests_properties(acceptance.medians_over_seeds_1_to_20 PROPERTIES
                     FIXTURES_CLEANUP acceptance_runs SKIP_RETURN_CODE 77 LABELS slow)
if(TARGET ugv_dds)
  ugv_test_area(dds common/dds DEPS ugv_dds)
  add_subdirectory(netns)
endif()
if(TARGET ugv_node)
  # Unit tests of the distributed shell.
  ugv_test_area(node node DEPS ugv_node)
  ugv_test_area(monitor monitor DEPS ugv_monitor)
  # Tests that launch the built processes (each test in its own DDS domain,
  # loopback only).
  ugv_test_area(distributed distributed SERIAL "Realtime*" DEPS ugv_node ugv_simcore)
  add_dependencies(test_distributed ugv_sim ugv_merge ugv_sensor_app ugv_channel_app ugv_controller_app
                   ugv_actuator_app ugv_monitor_app)
  # A foreign-vendor attacker (Eclipse Cyclone DDS) against default and
  # secure lock-step runs: ctest -R foreign.
  add_subdirectory(foreign/cyclone)
  ugv_test_area(foreign foreign PREFIX "foreign." DEPS ugv_node ugv_simcore)
  add_dependencies(test_foreign ugv_cyclone_attacker ugv_sim ugv_merge ugv_sensor_app ugv_channel_app
                   ugv_controller_app ugv_actuator_app)
  # The 50 s circle in real time on loopback, against ugv_sim.
  add_test(NAME distributed.realtime_circle_50s
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/distributed/realtime_circle_test.sh
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(distributed.realtime_circle_50s PROPERTIES
                       ENVIRONMENT UGV_BUILD_DIR=${PROJECT_BINARY_DIR}
                       RUN_SERIAL TRUE LABELS "serial;slow" TIMEOUT 240)
endif()
# The paper's experiments (deploy/experiments/ with --quick).
add_subdirectory(experiments)

# Dependencies point down (README "Architecture"): any #include that points
# up or sideways fails this test.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME architecture.layering
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layering_check.py ${PROJECT_SOURCE_DIR})

# Every deploy/ script answers --help with its usage and no side effect, and
# refuses misuse with exit 2.
add_test(NAME deploy.scripts_answer_help
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deploy/help_test.sh)

# The systemd unit of a role (deploy/systemd/): systemd parses it, it restarts
# a failed process, and it runs the command line the README shows.
add_test(NAME deploy.systemd_units
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/deploy/systemd_units_test.py
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(deploy.systemd_units PROPERTIES LABELS "quick")
