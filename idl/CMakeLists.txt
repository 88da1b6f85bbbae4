# ugv_idl: C++ types and DDS type support generated from ugv_packets.idl
# (the control path) and ugv_telemetry.idl (the viewers' topics; it
# includes ugv_packets.idl, hence -I).
#
# fastddsgen runs at build time, whenever the .idl changes, into
# ${CMAKE_CURRENT_BINARY_DIR}/generated (never into the source tree).
# `-replace` is required: without it fastddsgen keeps existing files and the
# build would silently compile stale types. fastddsgen also refuses an
# output directory that does not exist, hence the make_directory step.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(UGV_FASTDDSGEN fastddsgen REQUIRED)

set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(idl_files)
set(gen_sources)
set(gen_headers)
foreach(stem ugv_packets ugv_telemetry)
  list(APPEND idl_files ${CMAKE_CURRENT_SOURCE_DIR}/${stem}.idl)
  list(APPEND gen_sources ${gen_dir}/${stem}.cxx ${gen_dir}/${stem}PubSubTypes.cxx)
  list(APPEND gen_headers ${gen_dir}/${stem}.h ${gen_dir}/${stem}PubSubTypes.h)
endforeach()

add_custom_command(
  OUTPUT ${gen_sources} ${gen_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  COMMAND ${UGV_FASTDDSGEN} -replace -d ${gen_dir} -I ${CMAKE_CURRENT_SOURCE_DIR} ${idl_files}
  DEPENDS ${idl_files}
  COMMENT "fastddsgen: generating DDS types from ugv_packets.idl and ugv_telemetry.idl"
  VERBATIM)

add_library(ugv_idl STATIC ${gen_sources} ${gen_headers})
# SYSTEM: warnings from the generated headers must not leak into our code,
# which stays -Wall -Wextra clean.
target_include_directories(ugv_idl SYSTEM PUBLIC ${gen_dir})
target_link_libraries(ugv_idl PUBLIC fastrtps fastcdr)
set_target_properties(ugv_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
