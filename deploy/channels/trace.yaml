# Replays a packet trace on S->C, one row per packet (dropped, delay in
# slots), wrapping at its end. traces/bursty.csv is a synthetic example of
# 1000 packets: 10 fades of 12 lost packets, delays 0-5 slots otherwise.
# Relative paths are resolved against this file's folder.
channel:
  sensor_to_controller:
    loss_model: trace
    trace_file: traces/bursty.csv
