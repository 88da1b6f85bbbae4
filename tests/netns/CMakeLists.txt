# The lock-step circle as a four-host run: one network namespace per process,
# bridged in a fifth (netns_lockstep_test.sh). Needs root and iproute2; exits
# 77 (skipped) where namespaces cannot be created. Each test makes its own
# namespaces, so the lock-step ones (no wall clock asserted) run beside other
# tests; the real-time one and the loss bench (wall times) run alone.
add_test(NAME netns.lockstep_circle_four_hosts
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_lockstep_test.sh
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(netns.lockstep_circle_four_hosts PROPERTIES
                     ENVIRONMENT UGV_BUILD_DIR=${PROJECT_BINARY_DIR}
                     SKIP_RETURN_CODE 77
                     LABELS "quick;netns"
                     TIMEOUT 180)

# The same four-host run with DDS-Security (netns_secure_lockstep_test.sh).
add_test(NAME netns.secure_lockstep_circle_four_hosts
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_secure_lockstep_test.sh
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(netns.secure_lockstep_circle_four_hosts PROPERTIES
                     ENVIRONMENT UGV_BUILD_DIR=${PROJECT_BINARY_DIR}
                     SKIP_RETURN_CODE 77
                     LABELS "full;netns"
                     TIMEOUT 180)

# The delay injected below DDS (this kernel has no sch_netem): nfqueue_delay
# holds NFQUEUE'd packets for a fixed time. Built only where
# libnetfilter_queue is found (Debian: libnetfilter-queue-dev).
find_package(PkgConfig)
if(PkgConfig_FOUND)
  pkg_check_modules(NETFILTER_QUEUE IMPORTED_TARGET libnetfilter_queue)
endif()
if(NETFILTER_QUEUE_FOUND)
  add_executable(nfqueue_delay nfqueue_delay.cpp)
  target_link_libraries(nfqueue_delay PRIVATE PkgConfig::NETFILTER_QUEUE)
  set_target_properties(nfqueue_delay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  # The vehicle / ground-station layout in real time over a link with 2 ms
  # one-way delay and 5 % loss (netns_realtime_test.sh).
  add_test(NAME netns.realtime_vehicle_ground_station
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_realtime_test.sh
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(netns.realtime_vehicle_ground_station PROPERTIES
                       ENVIRONMENT UGV_BUILD_DIR=${PROJECT_BINARY_DIR}
                       SKIP_RETURN_CODE 77
                       RUN_SERIAL TRUE LABELS "full;netns;serial"
                       TIMEOUT 300)
else()
  message(STATUS "libnetfilter_queue not found: no nfqueue_delay, no real-time network-namespace test")
endif()
# Restarts lose no data: a process of a four-host lock-step run killed with
# SIGKILL mid-run and started again (netns_restart_test.sh ROLE SLOT).
foreach(victim actuator:500 controller:500 channel:300)
  string(REPLACE ":" ";" victim_slot ${victim})
  list(GET victim_slot 0 role)
  list(GET victim_slot 1 slot)
  add_test(NAME netns.restart_${role}_lockstep
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_restart_test.sh ${role} ${slot}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(netns.restart_${role}_lockstep PROPERTIES
                       ENVIRONMENT UGV_BUILD_DIR=${PROJECT_BINARY_DIR}
                       SKIP_RETURN_CODE 77
                       LABELS "full;netns"
                       TIMEOUT 180)
endforeach()
# Lock-step under 5 % frame loss between the hosts stays byte-identical
# (netns_loss_bench.sh; its wall times are figures for docs/distributed.md,
# not asserted).
add_test(NAME netns.lockstep_five_percent_loss
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_loss_bench.sh --duration 3 0 5
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(netns.lockstep_five_percent_loss PROPERTIES
                     ENVIRONMENT UGV_BUILD_DIR=${PROJECT_BINARY_DIR}
                     SKIP_RETURN_CODE 77
                     RUN_SERIAL TRUE LABELS "full;netns;serial"
                     TIMEOUT 300)
# A campaign (deploy/experiments/campaign.py) on a Dask scheduler and two
# workers on three hosts with no shared folder, one worker killed with
# SIGKILL mid-campaign (netns_campaign_test.sh).
add_test(NAME netns.campaign_two_workers_one_killed
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_campaign_test.sh
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(netns.campaign_two_workers_one_killed PROPERTIES
                     ENVIRONMENT "UGV_BUILD_DIR=${PROJECT_BINARY_DIR};UGV_SYSTEM_PYTHON=${UGV_SYSTEM_PYTHON}"
                     SKIP_RETURN_CODE 77 PROCESSORS 2
                     LABELS "netns;full" TIMEOUT 180)
