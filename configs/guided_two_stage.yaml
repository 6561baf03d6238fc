title: Two-stage launcher, stage 2 guided by a linear-tangent law to a 200 km circular orbit
constants: {mu_m3_s2: 3.986004418e14, earth_radius_m: 6378137.0, g0_m_s2: 9.80665}  # optional
launch: {elevation_deg: 85.0}
integration: {method: rk4, step_s: 0.01}
stages:                    # firing order; masses include the upper stage
  - {name: "1", total_mass_t: 150.0, burnout_mass_t: 45.0, thrust_tf: 220.0, isp_s: 285.0, burn_s: 136.0, coast_s: 2.0}
  - {name: "2", total_mass_t: 30.0, burnout_mass_t: 3.6, thrust_tf: 25.0, isp_s: 320.0, burn_s: 338.0, coast_s: 0.0}
attitude_program:          # stage 1 only: stage 2 steers by guidance
  - {from_s: 10, to_s: 20, pitch_deg_s: 1.0}
  - {from_s: 20, to_s: 136, pitch_deg_s: 0.35}
guidance:
  stages: ["2"]            # stage 2 burns to cutoff; burn_s is its propellant limit
  target: {altitude_km: 200.0, flight_path_angle_deg: 0.0}   # speed: circular at the altitude
  cycle_s: 1.0
instruments:               # per axis [x, y, z]
  gyro:          {drift_deg_h: [0.1, 0.1, 0.1], g_drift_deg_h_g: [1.0, 0, 0], scale_factor: [5.0e-4, 5.0e-4, 5.0e-4]}
  accelerometer: {bias_g: [1.0e-4, 1.0e-4, 1.0e-4], scale_factor: [5.0e-4, 5.0e-4, 5.0e-4]}
vehicle_dispersions:       # 1 sigma; each key a source of the dispersion table of its own
  - {stage: "1", thrust_pct: 1.0, isp_pct: 0.5}
  - {stage: "2", thrust_pct: 1.0, isp_pct: 0.3, pitch_misalignment_deg: 0.1, yaw_misalignment_deg: 0.1}
