# The experiment scripts of deploy/experiments/ with --quick (about 1 min
# each on two cores), outputs in <build>/experiments/<name>/: their tables and
# plots, and a few results they must show (check_experiment.py). They run the
# Debian interpreter (UGV_SYSTEM_PYTHON), which has matplotlib, yaml and PIL, and use both cores,
# so CTest runs them one at a time (PROCESSORS 2).
foreach(name compare_methods horizon_sweep channel_sweep margin_sweep plot_run)
  add_test(NAME experiments.${name}
           COMMAND ${UGV_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_experiment.py ${name}
                   ${PROJECT_BINARY_DIR}/experiments/${name})
  set_tests_properties(experiments.${name} PROPERTIES
                       ENVIRONMENT UGV_BUILD_DIR=${PROJECT_BINARY_DIR}
                       PROCESSORS 2 TIMEOUT 600 LABELS "full;experiments")
endforeach()

# check_<name>.py, each on its own real runs (ugv_sim, one core):
#   tracking_bound: hand-derived synthetic cases, bad input, and the nominal
#     eight run (then the bound at the default grid; about 30 s);
#   summary: summary.py (the end of run_scenario.sh and main.sh) on a short run;
#   unicycle_path: a hand-derived swerve, a 5 s point run checked against the
#     plant's limits, the safety radius and tracking_bound's lower side, and
#     bad input (about 20 s);
#   tune_methods: tune_methods.py pid, its table and best.yaml against the
#     keep-the-defaults rule and design.md's PID figure (a few seconds:
#     PID runs need no solver).
foreach(name tracking_bound summary unicycle_path tune_methods)
  add_test(NAME experiments.${name}
           COMMAND ${UGV_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_${name}.py
                   ${PROJECT_BINARY_DIR}/experiments/${name})
  set_tests_properties(experiments.${name} PROPERTIES
                       ENVIRONMENT UGV_BUILD_DIR=${PROJECT_BINARY_DIR}
                       TIMEOUT 180 LABELS "full;experiments")
endforeach()

# host_probe.py: cyclictest's spikes as stalls, which misses a stall
# explains on a hand-laid run, and the probe for 3 s (check_host_probe.py,
# about 5 s; root, for SCHED_FIFO 99).
add_test(NAME experiments.host_probe
         COMMAND ${UGV_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_host_probe.py)
set_tests_properties(experiments.host_probe PROPERTIES TIMEOUT 60 LABELS "quick;experiments")

# campaign.py: bad campaign files exit 2 naming the key, before Dask starts
# (check_campaign_file.py, about 3 s); and on
# real short PID / LQR runs, SIGINT and resume on the local cluster, a
# failed run recorded and retried, and a loopback cluster refusing a worker
# of another build, and a lock-step run named by the merge's run id
# (check_campaign_runs.py, 30-60 s on two cores).
add_test(NAME experiments.campaign_file
         COMMAND ${UGV_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_campaign_file.py
                 ${PROJECT_BINARY_DIR}/experiments/campaign_file)
set_tests_properties(experiments.campaign_file PROPERTIES TIMEOUT 60 LABELS "quick;experiments")
add_test(NAME experiments.campaign_runs
         COMMAND ${UGV_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_campaign_runs.py
                 ${PROJECT_BINARY_DIR}/experiments/campaign_runs)
set_tests_properties(experiments.campaign_runs PROPERTIES
                     ENVIRONMENT UGV_BUILD_DIR=${PROJECT_BINARY_DIR}
                     PROCESSORS 2 TIMEOUT 300 LABELS "full;experiments")

# realtime_table.py (the README's real-time table) on one short pair: its
# row is what the two runs' files say, its summary that row, bad arguments
# exit 2 (check_realtime_table.py, about 15 s; a real-time run: serial).
add_test(NAME experiments.realtime_table
         COMMAND ${UGV_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_realtime_table.py
                 ${PROJECT_BINARY_DIR}/experiments/realtime_table)
set_tests_properties(experiments.realtime_table PROPERTIES
                     ENVIRONMENT UGV_BUILD_DIR=${PROJECT_BINARY_DIR}
                     RUN_SERIAL TRUE TIMEOUT 180 LABELS "full;experiments;serial")
