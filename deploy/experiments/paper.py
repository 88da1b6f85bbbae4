"""The paper's reported figures, in one place: the experiment scripts and
summary.py put ours beside them.
"""

# Paper, Tables "Experiment 1/2: comparative table ... in terms of performance":
# multi-core processing time (ms), average Euclidean distance error (cm), step
# heading error (deg), collision avoidance.
METHODS = {
    ("circle", "mpc"): (32.47, 22.38, 2.214, "✓"), ("circle", "pid"): (0.025, 80.97, 4.671, "NA"),
    ("circle", "lqr"): (76.88, 24.54, 1.499, "NA"), ("circle", "mpc_basic"): (42.80, 42.41, 2.170, "✗"),
    ("eight", "mpc"): (33.92, 13.48, 0.405, "✓"), ("eight", "pid"): (0.026, 81.37, 4.776, "NA"),
    ("eight", "lqr"): (89.30, 25.42, 2.714, "NA"), ("eight", "mpc_basic"): (41.04, 22.99, 2.796, "✗"),
}

# Paper, Table "Experiment 3: communication channel status comparison":
# (SNR dB, S-C max latency ms) -> (S-C PER, steady-state position error cm,
# steady-state heading error deg); collision avoidance is ✓ in every row.
CHANNELS = {
    (5, 10): (0.696, 1.36, 0.3275), (5, 30): (0.696, 1.44, 0.0495), (5, 50): (0.696, 1.89, 0.7269),
    (10, 10): (0.312, 1.26, 0.172), (10, 30): (0.312, 1.70, 0.2181), (10, 50): (0.312, 1.09, 0.2619),
    (15, 10): (0.112, 1.65, 0.1151), (15, 30): (0.112, 1.38, 0.4905), (15, 50): (0.112, 1.82, 0.0475),
    (20, 10): (0.037, 1.26, 0.1688), (20, 30): (0.037, 1.60, 0.7086), (20, 50): (0.037, 1.18, 0.5819),
    (100, 10): (0.0, 1.60, 0.8037), (100, 30): (0.0, 1.37, 0.0411), (100, 50): (0.0, 1.24, 0.1117),
}

# The nominal channel of Experiments 1 and 2 and of the point run's nominal
# row: S->C 15 dB at 50 ms, C->A 20 dB at 10 ms.
NOMINAL = (15, 50)


def per_at(snr_db):
    """The paper's packet error rate at a mean SNR it tabulates (L 100, R 1), else None."""
    for (snr, _), row in CHANNELS.items():
        if snr == snr_db:
            return row[0]
    return None
