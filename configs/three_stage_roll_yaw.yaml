title: three stages, roll and yaw rates, 70 deg elevation (not from the memo)
# A suborbital test vehicle (injection at 536 km, e = 0.41) that exercises
# what the memo's planar case does not: roll and yaw rates, three stages,
# another elevation, and every coefficient on every axis, alignment included.
launch: {elevation_deg: 70.0}
integration: {method: rk4, step_s: 0.01}
stages:
  - {name: A, total_mass_t: 40.0, burnout_mass_t: 16.0, thrust_tf: 110.0, isp_s: 275.0, burn_s: 60.0, coast_s: 5.0}
  - {name: B, total_mass_t: 12.0, burnout_mass_t: 5.0, thrust_tf: 30.0, isp_s: 300.0, burn_s: 70.0, coast_s: 200.0}
  - {name: C, total_mass_t: 2.5, burnout_mass_t: 0.9, thrust_tf: 4.0, isp_s: 275.0, burn_s: 110.0}
attitude_program:
  - {from_s: 5, to_s: 15, roll_deg_s: 2.0}
  - {from_s: 15, to_s: 30, pitch_deg_s: 1.5}
  - {from_s: 30, to_s: 130, pitch_deg_s: 0.2, yaw_deg_s: 0.05}
  - {from_s: 135, to_s: 335, pitch_deg_s: 0.08, roll_deg_s: -0.1}
  - {from_s: 335, to_s: 445, pitch_deg_s: 0.05, yaw_deg_s: -0.02}
instruments:
  initial_misalignment_deg: [0.01, 0.02, 0.03]
  gyro:          {drift_deg_h: [0.1, 0.2, 0.3], g_drift_deg_h_g: [1.0, 0.5, 0.2], g2_drift_deg_h_g2: [0.15, 0.1, 0.05], scale_factor: [5.0e-4, 3.0e-4, 2.0e-4]}
  accelerometer: {bias_g: [1.0e-4, 2.0e-4, 3.0e-4], pulse_rebalance: [1.0e-4, 1.0e-4, 1.0e-4], scale_factor: [5.0e-4, 2.0e-4, 1.0e-4]}
