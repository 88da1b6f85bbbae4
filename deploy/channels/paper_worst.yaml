# The paper's worst channel row (Experiment 3): S->C 5 dB, 50 ms maximum
# latency (PER 0.696); C->A stays nominal.
channel:
  sensor_to_controller: {snr_db: 5, max_delay_ms: 50, loss_model: paper}
