# ugv_idl: C++ types and DDS type support generated from ugv_packets.idl.
#
# fastddsgen runs at build time, whenever the .idl changes, into
# ${CMAKE_CURRENT_BINARY_DIR}/generated (never into the source tree).
# `-replace` is required: without it fastddsgen keeps existing files and the
# build would silently compile stale types. fastddsgen also refuses an
# output directory that does not exist, hence the make_directory step.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(UGV_FASTDDSGEN fastddsgen REQUIRED)

set(idl_file ${CMAKE_CURRENT_SOURCE_DIR}/ugv_packets.idl)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(gen_sources ${gen_dir}/ugv_packets.cxx ${gen_dir}/ugv_packetsPubSubTypes.cxx)
set(gen_headers ${gen_dir}/ugv_packets.h ${gen_dir}/ugv_packetsPubSubTypes.h)

add_custom_command(
  OUTPUT ${gen_sources} ${gen_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  COMMAND ${UGV_FASTDDSGEN} -replace -d ${gen_dir} ${idl_file}
  DEPENDS ${idl_file}
  COMMENT "fastddsgen: generating DDS types from ugv_packets.idl"
  VERBATIM)

add_library(ugv_idl STATIC ${gen_sources} ${gen_headers})
# SYSTEM: warnings from the generated headers must not leak into our code,
# which stays -Wall -Wextra clean.
target_include_directories(ugv_idl SYSTEM PUBLIC ${gen_dir})
target_link_libraries(ugv_idl PUBLIC fastrtps fastcdr)
set_target_properties(ugv_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
