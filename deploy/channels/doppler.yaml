# Time-correlated Rayleigh fading on S->C: Clarke/Jakes at a 2 Hz maximum
# Doppler (walking speed at 2.4 GHz is about 8 Hz); consecutive 10 ms blocks
# correlate with J0(2 pi 2 Hz 10 ms) = 0.996, so losses come in long fades.
# Under loss_model paper the PER stays the paper's (0.112 at 15 dB).
channel:
  sensor_to_controller:
    fading: {doppler_hz: 2}
