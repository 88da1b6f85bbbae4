# The lock-step circle as a four-host run: one network namespace per process,
# bridged in a fifth (netns_lockstep_test.sh). Needs root and iproute2; exits
# 77 (skipped) where namespaces cannot be created.
add_test(NAME netns.lockstep_circle_four_hosts
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_lockstep_test.sh
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(netns.lockstep_circle_four_hosts PROPERTIES
                     ENVIRONMENT UGV_BUILD_DIR=${PROJECT_BINARY_DIR}
                     SKIP_RETURN_CODE 77
                     RUN_SERIAL TRUE LABELS "netns;serial"
                     TIMEOUT 180)

# The same four-host run with DDS-Security (netns_secure_lockstep_test.sh).
add_test(NAME netns.secure_lockstep_circle_four_hosts
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_secure_lockstep_test.sh
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(netns.secure_lockstep_circle_four_hosts PROPERTIES
                     ENVIRONMENT UGV_BUILD_DIR=${PROJECT_BINARY_DIR}
                     SKIP_RETURN_CODE 77
                     RUN_SERIAL TRUE LABELS "netns;serial"
                     TIMEOUT 180)
