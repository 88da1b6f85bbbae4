# Bursty loss on S->C: a Gilbert-Elliott chain that enters the bad state with
# probability 0.03 per packet and leaves it with 0.2 (5 packets on average),
# losing nothing in the good state and 85 % in the bad one. Stationary loss
# rate 0.111, about the paper's 15 dB link (0.112), but in bursts of 3.1
# packets on average instead of 1.1.
channel:
  sensor_to_controller:
    loss_model: gilbert_elliott
    gilbert_elliott: {p_good_to_bad: 0.03, p_bad_to_good: 0.2, loss_good: 0.0, loss_bad: 0.85}
