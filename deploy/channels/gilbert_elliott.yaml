# Bursty loss on S->C: a Gilbert-Elliott chain that enters the bad state once
# in 50 packets and leaves it after 4 on average, losing 1 % in the good state
# and 80 % in the bad one: stationary loss rate 0.1 in bursts of 3.8 packets
# (the paper's 15 dB link loses 0.112, independently).
channel:
  sensor_to_controller:
    loss_model: gilbert_elliott
    gilbert_elliott: {p_good_to_bad: 0.02, p_bad_to_good: 0.25, loss_good: 0.01, loss_bad: 0.8}
