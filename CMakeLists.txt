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
find_package(Threads REQUIRED)

# One library per directory: every .cpp below it, sub-folders included, so a
# new sub-folder can never drop out of its target. Folders that are libraries
# (or executables) of their own are named after EXCLUDE; an `app/` folder
# (a role's executable) is always left out.
#   ugv_library(name dir [EXCLUDE subdir...] DEPS dep...)
function(ugv_library name dir)
  cmake_parse_arguments(arg "" "" "EXCLUDE;DEPS" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  list(FILTER sources EXCLUDE REGEX "^${CMAKE_CURRENT_SOURCE_DIR}/${dir}/(.*/)?app/")
  foreach(sub ${arg_EXCLUDE})
    list(FILTER sources EXCLUDE REGEX "^${CMAKE_CURRENT_SOURCE_DIR}/${dir}/${sub}/")
  endforeach()
  if(sources)
    add_library(${name} STATIC ${sources})
    target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${name} PUBLIC ${arg_DEPS})
  else()  # header-only
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${arg_DEPS})
  endif()
endfunction()

# The layers, bottom up (README "Architecture"; tests/layering_check.py
# enforces them): common/ -> the four roles -> scenario/ -> sim/core/ and
# node/ -> the executables. Algorithm libraries are plain C++: no transport,
# no wall clock.
ugv_library(ugv_common common EXCLUDE dds DEPS Eigen3::Eigen spdlog::spdlog)
ugv_library(ugv_sensor sensor DEPS ugv_common)
ugv_library(ugv_channel channel DEPS ugv_common)
ugv_library(ugv_controller controller DEPS ugv_common ${UGV_NLOPT_TARGET} Threads::Threads)
ugv_library(ugv_actuator actuator DEPS ugv_common)
# Scenario YAML -> every component's Options; shared by all executables.
ugv_library(ugv_scenario scenario DEPS ugv_sensor ugv_channel ugv_controller ugv_actuator yaml-cpp CLI11::CLI11)
# What a run shows in Foxglove: channels, JSON encoding, the MCAP writer.
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)  # CRC-32
find_package(zstd REQUIRED)  # chunk compression
ugv_library(ugv_foxglove foxglove DEPS ugv_common nlohmann_json::nlohmann_json ZLIB::ZLIB zstd::libzstd_shared)
ugv_library(ugv_simcore sim/core DEPS ugv_scenario ugv_foxglove)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim/ugv_sim.cpp)
  add_executable(ugv_sim sim/ugv_sim.cpp)
  target_link_libraries(ugv_sim PRIVATE ugv_simcore CLI11::CLI11)
endif()

if(UGV_BUILD_DDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/idl/CMakeLists.txt)
  add_subdirectory(idl)
  # OpenSSL: the security material is checked before a secure participant exists.
  find_package(OpenSSL REQUIRED)
  ugv_library(ugv_dds common/dds DEPS ugv_common ugv_idl fastrtps OpenSSL::Crypto)
  # Shell of the distributed processes: CLI, peers, start-up, liveness,
  # packet checks, per-slot parts. The default profile is also looked up in
  # this source tree.
  ugv_library(ugv_node node DEPS ugv_dds ugv_scenario CLI11::CLI11)
  target_compile_definitions(ugv_node PRIVATE UGV_REPO_ROOT="${CMAKE_CURRENT_SOURCE_DIR}")
  # One executable per role, ugv_<role> (target ugv_<role>_app: the library
  # has the plain name); the mains live in <role>/app/, which the algorithm
  # libraries leave out.
  foreach(role sensor channel controller actuator)
    add_executable(ugv_${role}_app ${role}/app/ugv_${role}.cpp)
    set_target_properties(ugv_${role}_app PROPERTIES OUTPUT_NAME ugv_${role})
    target_link_libraries(ugv_${role}_app PRIVATE ugv_node)
  endforeach()
  add_executable(ugv_merge sim/ugv_merge.cpp)
  target_link_libraries(ugv_merge PRIVATE ugv_simcore ugv_node)
  # Live inspection of a run (a passive reader): the rate and watch
  # calculations in monitor/, the DDS shell in monitor/app/.
  # --foxglove: the Foxglove WebSocket protocol over websocketpp (standalone asio).
  find_package(Threads REQUIRED)
  ugv_library(ugv_monitor monitor DEPS ugv_node ugv_foxglove Threads::Threads)
  add_executable(ugv_monitor_app monitor/app/ugv_monitor.cpp)
  set_target_properties(ugv_monitor_app PROPERTIES OUTPUT_NAME ugv_monitor)
  target_link_libraries(ugv_monitor_app PRIVATE ugv_monitor)
endif()

if(UGV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

add_subdirectory(bench)
