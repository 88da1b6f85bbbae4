find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per area; every .cpp in tests/<area>/ belongs to it.
function(ugv_test_area area)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${area} ${sources})
  target_link_libraries(test_${area} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_${area} PRIVATE
    UGV_SOURCE_DIR="${PROJECT_SOURCE_DIR}" UGV_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(test_${area} DISCOVERY_TIMEOUT 60)
endfunction()

ugv_test_area(common ugv_common)
ugv_test_area(sensor ugv_sensor)
ugv_test_area(channel ugv_channel)
ugv_test_area(controller ugv_controller)
ugv_test_area(actuator ugv_actuator)
ugv_test_area(config ugv_config)
ugv_test_area(sim ugv_simcore)
ugv_test_area(acceptance ugv_simcore)
if(TARGET ugv_dds)
  ugv_test_area(dds ugv_dds)
  add_subdirectory(netns)
endif()
if(TARGET ugv_node)
  # Unit tests of the distributed shell, and tests that launch the built
  # processes (each test in its own DDS domain, loopback only).
  ugv_test_area(distributed ugv_node ugv_simcore)
  add_dependencies(test_distributed ugv_sim ugv_merge ugv_sensor_app ugv_channel_app ugv_controller_app
                   ugv_actuator_app)
endif()
# The paper's experiments (deploy/experiments/ with --quick).
add_subdirectory(experiments)
