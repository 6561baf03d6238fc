title: TM-225 vehicle from 28.5 deg N, 80.6 deg W, due east, with the Earth's rotation and J2, targeted to a circular 1000 km orbit
constants: {mu_m3_s2: 3.986004418e14, earth_radius_m: 6378137.0, g0_m_s2: 9.80665}  # optional
launch: {elevation_deg: 80.0, latitude_deg: 28.5, longitude_deg: -80.6, azimuth_deg: 90.0, earth_rotation: true, gravity: j2}
integration: {method: rk4, step_s: 0.01}          # method: rk4 | cvode
stages:                                           # firing order
  - {name: "1", total_mass_t: 51.53, burnout_mass_t: 21.13, thrust_tf: 146.0, isp_s: 260.0, burn_s: 54.0, coast_s: 1.0}
  - {name: "2", total_mass_t: 15.07, burnout_mass_t: 6.42, thrust_tf: 44.0, isp_s: 275.0, burn_s: 54.0, coast_s: 1.0}
  - {name: "3", total_mass_t: 4.27, burnout_mass_t: 1.77, thrust_tf: 5.0, isp_s: 285.0, burn_s: 142.0, coast_s: 524.0}
  - {name: "4", total_mass_t: 1.03, burnout_mass_t: 0.39, thrust_tf: 5.2, isp_s: 275.0, burn_s: 34.0, coast_s: 0.0}
attitude_program:          # body rates in deg/s on [from_s, to_s); roll/pitch/yaw default 0
  - {from_s: 0, to_s: 10, pitch_deg_s: 0.0}
  - {from_s: 10, to_s: 20, pitch_deg_s: 3.2}
  - {from_s: 20, to_s: 40, pitch_deg_s: 0.0}
  - {from_s: 40, to_s: 55, pitch_deg_s: 0.328}
  - {from_s: 55, to_s: 75, pitch_deg_s: 0.212}
  - {from_s: 75, to_s: 110, pitch_deg_s: 0.4}
  - {from_s: 110, to_s: 252, pitch_deg_s: 0.0}
  - {from_s: 252, to_s: 752, pitch_deg_s: 0.1006}
  - {from_s: 752, to_s: 776, pitch_deg_s: 0.0}
  - {from_s: 776, to_s: 810, pitch_deg_s: 0.0}
instruments:               # per axis [x, y, z]
  gyro:          {drift_deg_h: [0.1, 0.1, 0.1], g_drift_deg_h_g: [1.0, 0, 0], g2_drift_deg_h_g2: [0.15, 0, 0], scale_factor: [5.0e-4, 5.0e-4, 5.0e-4]}
  accelerometer: {bias_g: [1.0e-4, 1.0e-4, 1.0e-4], pulse_rebalance: [1.0e-4, 1.0e-4, 1.0e-4], scale_factor: [5.0e-4, 5.0e-4, 5.0e-4]}
targeting:                 # solved before any table; --table targeting shows the solution
  orbit: {circular_altitude_km: 1000.0}          # a, ex, ey: three conditions
  free:                    # a block list (a [ ] list needs each name quoted: 'stages[3].burn_s')
    - stages[3].burn_s
    - attitude_program[7].pitch_deg_s
    - stages[2].coast_s
