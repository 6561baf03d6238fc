title: TM-225 nominal flown back from its own samples (an imported trajectory)
# configs/memo_trajectory.csv was written by
#   strapdown_budget --table trajectory --every 5 configs/nominal.yaml
# (a sample every 5 s and a repeated pair at every event). Flying it back
# gives configs/nominal.yaml's budget to about 1e-4 (docs/trajectory.md);
# every 0.1 s, to 1e-10.
trajectory:
  file: memo_trajectory.csv   # relative to this file
  gravity: point_mass         # or j2
  g_sensitive_axis: x         # e1, e2 loaded along body x, the memo vehicle's thrust axis (default: own)
integration: {method: rk4, step_s: 0.01}
instruments:
  gyro:          {drift_deg_h: [0.1, 0.1, 0.1], g_drift_deg_h_g: [1.0, 0, 0], g2_drift_deg_h_g2: [0.15, 0, 0], scale_factor: [5.0e-4, 5.0e-4, 5.0e-4]}
  accelerometer: {bias_g: [1.0e-4, 1.0e-4, 1.0e-4], pulse_rebalance: [1.0e-4, 1.0e-4, 1.0e-4], scale_factor: [5.0e-4, 5.0e-4, 5.0e-4]}
