cmake_minimum_required(VERSION 3.16)
project(ugv_wncs_testbed VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra)

option(UGV_BUILD_TESTS "Build the GoogleTest suite" ON)
option(UGV_BUILD_DDS "Build the Fast DDS processes" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
# libnlopt-dev and libnlopt-cxx-dev both install an NLoptConfig; either target works
# with nlopt.hpp, which is a header-only wrapper over the C API.
if(TARGET NLopt::nlopt_cxx)
  set(UGV_NLOPT_TARGET NLopt::nlopt_cxx)
else()
  set(UGV_NLOPT_TARGET NLopt::nlopt)
endif()
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)

# Algorithm libraries: plain C++, no transport, no wall clock.
# Each directory is one library; its sources are every .cpp in it.
function(ugv_library name dir)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(sources)
    add_library(${name} STATIC ${sources})
    target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${name} PUBLIC ${ARGN})
  else()  # header-only
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${ARGN})
  endif()
endfunction()

ugv_library(ugv_common common Eigen3::Eigen yaml-cpp spdlog::spdlog)
ugv_library(ugv_sensor sensor ugv_common)
ugv_library(ugv_channel channel ugv_common)
ugv_library(ugv_controller controller ugv_common ${UGV_NLOPT_TARGET})
ugv_library(ugv_actuator actuator ugv_common)
# Scenario YAML -> every component's Options; shared by all executables.
ugv_library(ugv_config common/config ugv_sensor ugv_channel ugv_controller ugv_actuator)
ugv_library(ugv_simcore sim/core ugv_config)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim/ugv_sim.cpp)
  add_executable(ugv_sim sim/ugv_sim.cpp)
  target_link_libraries(ugv_sim PRIVATE ugv_simcore CLI11::CLI11)
endif()

if(UGV_BUILD_DDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/idl/CMakeLists.txt)
  add_subdirectory(idl)
  ugv_library(ugv_dds common/dds ugv_idl fastrtps)
  # Shell of the distributed processes: CLI, peers, start-up, liveness,
  # packet checks, per-slot parts. The default profile is also looked up in
  # this source tree.
  ugv_library(ugv_node common/node ugv_dds ugv_config CLI11::CLI11)
  target_compile_definitions(ugv_node PRIVATE UGV_REPO_ROOT="${CMAKE_CURRENT_SOURCE_DIR}")
  # One executable per role, ugv_<role> (target ugv_<role>_app: the library
  # has the plain name); the mains live in <role>/app/, outside the
  # algorithm libraries' globs.
  foreach(role sensor channel controller actuator)
    add_executable(ugv_${role}_app ${role}/app/ugv_${role}.cpp)
    set_target_properties(ugv_${role}_app PROPERTIES OUTPUT_NAME ugv_${role})
    target_link_libraries(ugv_${role}_app PRIVATE ugv_node)
  endforeach()
  add_executable(ugv_merge sim/ugv_merge.cpp)
  target_link_libraries(ugv_merge PRIVATE ugv_simcore ugv_node)
endif()

if(UGV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

add_subdirectory(bench)
