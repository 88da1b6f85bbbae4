# Benchmarks: built always, run by hand (see docs/results.md). Never part of ctest,
# because wall-clock figures on a shared machine are not assertions.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE ugv_simcore)
endforeach()
