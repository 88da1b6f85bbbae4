# The paper's nominal links (Table "communication channel status comparison",
# 15 dB row at 50 ms): S->C 15 dB, 50 ms; C->A 20 dB, 10 ms. Layer it on a
# scenario: ugv_sim --config deploy/scenarios/X.yaml --config deploy/channels/paper_nominal.yaml
channel:
  sensor_to_controller: {snr_db: 15, max_delay_ms: 50, loss_model: paper}
  controller_to_actuator: {snr_db: 20, max_delay_ms: 10, loss_model: paper}
