# ugv_cyclone_attacker: the foreign-vendor attacker of tests/foreign (a C
# program over Eclipse Cyclone DDS, Debian's cyclonedds-dev; its types are
# generated from idl/ugv_packets.idl by Cyclone's idlc, cyclonedds-tools, at
# build time). Built into the top of the build tree beside the processes.
enable_language(C)
find_package(CycloneDDS REQUIRED)
# -t (NO_TYPE_INFO): no XTypes type information, so Fast DDS 2.9 (which
# sends none for these types) matches by type name; final, as fastddsgen's.
idlc_generate(TARGET ugv_cyclone_types FILES ${PROJECT_SOURCE_DIR}/idl/ugv_packets.idl
              DEFAULT_EXTENSIBILITY final NO_TYPE_INFO)
add_executable(ugv_cyclone_attacker attacker.c hostile.c)
set_target_properties(ugv_cyclone_attacker PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(ugv_cyclone_attacker PRIVATE ugv_cyclone_types CycloneDDS::ddsc)
