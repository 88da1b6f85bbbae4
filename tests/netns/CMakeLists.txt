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
# A process of a four-host lock-step run killed with SIGKILL mid-run and
# started again at once rejoins it: every process exits 0 and the merged
# trajectory.csv is ugv_sim's (netns_restart_test.sh ROLE SLOT DURATION).
# Each role in a 3 s circle (about 30 s each on a loaded 2-core host), and
# the controller, whose state is the largest, in the acceptance's 20 s circle
# (about 105 s). ctest -R Rejoin is the loopback variant (quick).
foreach(variant actuator:150:3:full controller:150:3:full channel:120:3:full sensor:120:3:full
                controller:700:20:full)
  string(REPLACE ":" ";" fields ${variant})
  list(GET fields 0 role)
  list(GET fields 1 slot)
  list(GET fields 2 duration)
  list(GET fields 3 tier)
  add_test(NAME netns.restart_${role}_lockstep_${duration}s
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_restart_test.sh ${role} ${slot} ${duration}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(netns.restart_${role}_lockstep_${duration}s PROPERTIES
                       ENVIRONMENT UGV_BUILD_DIR=${PROJECT_BINARY_DIR}
                       SKIP_RETURN_CODE 77
                       LABELS "${tier};netns"
                       TIMEOUT 400)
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
# Four hosts in real time: the controller killed and restarted 0.3 s or 2 s
# later is a restart, not a contest; a live second controller is a contest
# (netns_realtime_restart_test.sh), plain and --secure. The restarts run the
# whole 50 s circle (the mean error is over the run); the contests 8 s.
foreach(variant restart:0.3:plain restart:2:plain restart:0.3:secure restart:2:secure second::plain second::secure)
  string(REPLACE ":" ";" fields ${variant})
  list(GET fields 0 mode)
  list(GET fields 1 delay)
  list(GET fields 2 profile)
  set(arguments ${mode})
  set(name netns.realtime_${mode})
  if(mode STREQUAL "restart")
    list(APPEND arguments ${delay})
    set(name ${name}_after_${delay}s)
  endif()
  if(profile STREQUAL "secure")
    list(APPEND arguments --secure)
    set(name ${name}_secure)
  endif()
  if(mode STREQUAL "second")
    list(APPEND arguments 8)
  endif()
  add_test(NAME ${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_realtime_restart_test.sh ${arguments}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES
                       ENVIRONMENT UGV_BUILD_DIR=${PROJECT_BINARY_DIR}
                       SKIP_RETURN_CODE 77
                       RUN_SERIAL TRUE LABELS "full;netns;serial"
                       TIMEOUT 300)
endforeach()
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
