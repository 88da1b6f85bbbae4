find_package(GTest REQUIRED)
include(GoogleTest)
# The checks written in Python read YAML (and the experiments plot).
set(UGV_SYSTEM_PYTHON /usr/bin/python3 CACHE FILEPATH "Python 3 with python3-matplotlib, -yaml and -pil")

# Test tiers: every ctest test carries exactly one of the labels
#   quick  `deploy/test.sh` (`ctest -L quick`): every unit test and one
#          end-to-end run of each kind, a few minutes in all;
#   full   added by `deploy/test.sh --full` (and CI): the statistics over
#          seeds, the long fault drills and the experiments.
# tests.every_test_has_one_tier (tier_check.py) fails on a test with none or
# both. Tests added with add_test() name their tier in LABELS themselves.

# Tests mirror the sources: tests/<dir>/.../<name>_test.cpp tests <dir>/.../<name>.
# One test executable per area, test_<area>, built from every .cpp below
# tests/<dir> (sub-folders included), except sub-folders that are areas of
# their own (EXCLUDE). Its tests are discovered once; at ctest time each
# discovered name (PREFIX included) is matched against two CMake regexes:
#   FULL    the test is in the full tier (default: quick);
#   SERIAL  the test runs with nothing else beside it (RUN_SERIAL, label
#           serial): it measures wall-clock deadlines.
# PREFIX goes before every test's ctest name (e.g. "foreign.": ctest -R foreign).
# FIXTURE makes every test of the area require that ctest fixture.
#   ugv_test_area(area dir [EXCLUDE subdir...] [FULL regex] [SERIAL regex] [PREFIX p] [FIXTURE f] DEPS lib...)
function(ugv_test_area area dir)
  cmake_parse_arguments(arg "" "FULL;SERIAL;PREFIX;FIXTURE" "EXCLUDE;DEPS" ${ARGN})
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
  set(fixture "")
  if(arg_FIXTURE)
    set(fixture PROPERTIES FIXTURES_REQUIRED ${arg_FIXTURE})
  endif()
  gtest_discover_tests(test_${area} DISCOVERY_TIMEOUT 60 TEST_PREFIX "${arg_PREFIX}"
                       TEST_LIST test_${area}_TESTS ${fixture})
  # Read after the discovered tests (TEST_INCLUDE_FILES keeps its order).
  set(full_regex "${arg_FULL}")
  set(serial_regex "${arg_SERIAL}")
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/tier_labels.cmake.in
                 ${CMAKE_CURRENT_BINARY_DIR}/test_${area}_tiers.cmake @ONLY)
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/test_${area}_tiers.cmake)
endfunction()

ugv_test_area(common common EXCLUDE dds DEPS ugv_common)
ugv_test_area(sensor sensor DEPS ugv_sensor)
ugv_test_area(channel channel DEPS ugv_channel)
ugv_test_area(controller controller DEPS ugv_controller)
ugv_test_area(actuator actuator DEPS ugv_actuator)
ugv_test_area(scenario scenario DEPS ugv_scenario)
ugv_test_area(foxglove foxglove DEPS ugv_foxglove)
ugv_test_area(sim sim DEPS ugv_simcore)
# The acceptance statistics (full tier): the nominal scenarios over seeds
# 1-20 (and 1-10 of the eight without its fourth moving obstacle), the worst
# channel and the ablations, about 80 runs of 1-30 s each. Each seeded run
# records its error in acceptance_runs/; after them all, the medians over
# seeds 1-20 are checked (skipped unless all 20 ran).
set(acceptance_runs ${PROJECT_BINARY_DIR}/acceptance_runs)
ugv_test_area(acceptance acceptance FULL ".*" FIXTURE acceptance_runs DEPS ugv_simcore)
target_compile_definitions(test_acceptance PRIVATE UGV_ACCEPTANCE_RUNS_DIR="${acceptance_runs}")
add_test(NAME acceptance.clear_recorded_runs COMMAND ${CMAKE_COMMAND} -E rm -rf ${acceptance_runs})
set_tests_properties(acceptance.clear_recorded_runs PROPERTIES FIXTURES_SETUP acceptance_runs LABELS full)
add_test(NAME acceptance.medians_over_seeds_1_to_20
         COMMAND ${UGV_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/acceptance/check_medians.py ${acceptance_runs})
set_tests_properties(acceptance.medians_over_seeds_1_to_20 PROPERTIES
                     FIXTURES_CLEANUP acceptance_runs SKIP_RETURN_CODE 77 LABELS full)
if(TARGET ugv_dds)
  ugv_test_area(dds common/dds DEPS ugv_dds)
  add_subdirectory(netns)
endif()
if(TARGET ugv_node)
  # Unit tests of the distributed shell.
  ugv_test_area(node node DEPS ugv_node)
  ugv_test_area(monitor monitor DEPS ugv_monitor)
  # Tests that launch the built processes (each test in its own DDS domain,
  # loopback only). The quick tier keeps one run of each kind: lock-step
  # equal to ugv_sim (the point scenario), a real-time loopback run, a
  # --secure lock-step run, the contests, the start-up and packet faults and
  # every bad-input check; the other scenarios, the long fault drills, the
  # real-time restarts and the monitor run in the full tier.
  set(distributed_full
      "PaperScenarios/LockstepEqualsSim[.]MergedTrajectoryIsByteIdentical/\"(circle|eight)\""
      "Lockstep[.]TwoConcurrentRunsInDifferentDomainsStayApart"
      "Faults[.]AStallShorterThanTheTimeoutDoesNotEndTheRun"
      "Faults[.](KilledControllerEndsTheOthers|SigtermEndsAProcessCleanly)"
      # A resumed process can abort inside Fast DDS 2.9.1 (docs/design.md,
      # Known gaps): kept out of the quick tier a newcomer runs.
      "Faults/LongStall[.]"
      "Rogue[.]"
      "SecureRun[.]TheSensorsCertificateCannotClaimTheController"
      "Realtime[.](RestartedController|ARestartedController)"
      "Realtime/RealtimeRestart[.]"
      "RealtimeContest[.]"
      "RealtimeMonitor[.]"
      # The lock-step rejoin: the actuator's stays quick (7-9 s each).
      "Lockstep/Rejoin[.].*/\"(sensor|channel|controller)\"")
  list(JOIN distributed_full "|" distributed_full)
  ugv_test_area(distributed distributed FULL "^(${distributed_full})" SERIAL "^Realtime" DEPS ugv_node ugv_simcore)
  add_dependencies(test_distributed ugv_sim ugv_merge ugv_sensor_app ugv_channel_app ugv_controller_app
                   ugv_actuator_app ugv_monitor_app)
  # A foreign-vendor attacker (Eclipse Cyclone DDS) against default and
  # secure lock-step runs: ctest -R foreign.
  add_subdirectory(foreign/cyclone)
  # Quick tier: a claim to the actuator role mid-run; the hostile samples,
  # the early claim and the secure run in the full tier.
  ugv_test_area(foreign foreign PREFIX "foreign."
                FULL "^foreign[.]CycloneAttacker[.](HostileSamples|AControllerClaimBefore|SeesNothingOfASecureRun)"
                DEPS ugv_node ugv_simcore)
  add_dependencies(test_foreign ugv_cyclone_attacker ugv_sim ugv_merge ugv_sensor_app ugv_channel_app
                   ugv_controller_app ugv_actuator_app)
  # The 50 s circle in real time on loopback, against ugv_sim.
  add_test(NAME distributed.realtime_circle_50s
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/distributed/realtime_circle_test.sh
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(distributed.realtime_circle_50s PROPERTIES
                       ENVIRONMENT UGV_BUILD_DIR=${PROJECT_BINARY_DIR}
                       RUN_SERIAL TRUE LABELS "full;serial" TIMEOUT 240)
  # The guided controller in real time: byte for byte ugv_sim's when nothing was late.
  add_test(NAME distributed.realtime_guided_identity
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/distributed/realtime_guided_test.sh
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(distributed.realtime_guided_identity PROPERTIES
                       ENVIRONMENT UGV_BUILD_DIR=${PROJECT_BINARY_DIR} SKIP_RETURN_CODE 77
                       RUN_SERIAL TRUE LABELS "full;serial" TIMEOUT 300)
  # Foxglove: run.mcap read by @mcap/core, from ugv_sim and ugv_merge
  # (tests/foxglove/, npm packages installed by deploy/setup.sh).
  add_test(NAME foxglove.mcap_recordings COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/foxglove/mcap_test.sh)
  set_tests_properties(foxglove.mcap_recordings PROPERTIES
                       ENVIRONMENT UGV_BUILD_DIR=${PROJECT_BINARY_DIR} LABELS "full" TIMEOUT 300)
  # ugv_monitor --foxglove during a real-time run, read by @foxglove/ws-protocol.
  add_test(NAME foxglove.live_realtime COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/foxglove/live_test.sh)
  add_test(NAME foxglove.live_realtime_secure COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/foxglove/live_test.sh --secure)
  # Bad clients (hostile_clients.js) against ugv_monitor --foxglove during a lock-step run.
  # Serial: it asserts that the ten clients that read get every message but
  # those the monitor counted dropped for them, which a host starved by other
  # tests beside it makes many (one node process reads eleven sockets of 24
  # MB each): in one CI run with tests beside it all ten fell behind the 256
  # KiB limit together and lost 442 messages; serial, a stall once cost 132.
  add_test(NAME foxglove.hostile_clients COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/foxglove/hostile_test.sh)
  set_tests_properties(foxglove.hostile_clients PROPERTIES
                       ENVIRONMENT UGV_BUILD_DIR=${PROJECT_BINARY_DIR} RUN_SERIAL TRUE LABELS "full;serial" TIMEOUT 300)
  set_tests_properties(foxglove.live_realtime foxglove.live_realtime_secure PROPERTIES
                       ENVIRONMENT UGV_BUILD_DIR=${PROJECT_BINARY_DIR} RUN_SERIAL TRUE LABELS "full;serial" TIMEOUT 120)
endif()
# The paper's experiments (deploy/experiments/ with --quick).
add_subdirectory(experiments)

# Dependencies point down (README "Architecture"): any #include that points
# up or sideways fails this test.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME architecture.layering
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layering_check.py ${PROJECT_SOURCE_DIR})
set_tests_properties(architecture.layering PROPERTIES LABELS quick)

# Every test is in exactly one tier, quick or full (see ugv_test_area).
add_test(NAME tests.every_test_has_one_tier
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tier_check.py ${PROJECT_BINARY_DIR})
set_tests_properties(tests.every_test_has_one_tier PROPERTIES LABELS quick)

# Every deploy/ script answers --help with its usage and no side effect, and
# refuses misuse with exit 2.
add_test(NAME deploy.scripts_answer_help
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deploy/help_test.sh)
set_tests_properties(deploy.scripts_answer_help PROPERTIES ENVIRONMENT UGV_SYSTEM_PYTHON=${UGV_SYSTEM_PYTHON} LABELS quick)

# The systemd unit of a role (deploy/systemd/): systemd parses it, it restarts
# a failed process, and it runs the command line the README shows.
add_test(NAME deploy.systemd_units
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/deploy/systemd_units_test.py
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(deploy.systemd_units PROPERTIES LABELS "quick")
