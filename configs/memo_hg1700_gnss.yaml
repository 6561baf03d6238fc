title: TM-225 vehicle with the HG1700 (configs/imu/hg1700.yaml) and GNSS position, 5 m at 1 Hz, the whole flight
constants: {mu_m3_s2: 3.986004418e14, earth_radius_m: 6378137.0, g0_m_s2: 9.80665}  # optional
launch: {elevation_deg: 80.0}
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
instruments: imu/hg1700.yaml
# The navigation computer updates its inertial solution with GNSS position
# (5 m 1 sigma per axis, once a second, lift-off to injection) and estimates
# the gyro drifts and accelerometer biases (docs/config.md "Aiding").
aiding:
  gnss: {position_sigma_m: 5.0, interval_s: 1.0}
  estimate: [gyro.drift, accelerometer.bias]
