seed: 3
scene: ../scenes/concrete_tunnel.yaml
trajectory: {facing: floor, standoff_m: 1.0, distance_m: 2.0, speed_mps: 0.5}
module:
  gyro: {range_dps: 500}
  i2c_clock_hz: 100000
  logger_clock_ppm: -20
faults:
  lidar: {dropout_rate_hz: 0.5, dropout_s: 0.3, spike_probability: 0.1, spike_extra_m: 2, stuck_at_s: 1, stuck_for_s: 0.5, bias_drift_m_per_s: 0.001}
  i2c: {missed_read_probability: 0.1, late_read_probability: 0.05, late_read_s: 0.3, read_jitter_s: 0.004}
  px4flow: {boot_time_s: 4290, reboot_at_s: 1.5, reboot_s: 0.5}
  camera: {flash_rate_hz: 0.2, flash_s: 0.05, flash_gain: 100, fog_start_s: 1, fog_per_s: 0.05, fog_max: 0.8, drop_probability: 0.02}
  gyro: {stuck_at_s: 1, stuck_for_s: 0.2, bias_step_at_s: 1.5, bias_step_rad_s: [0, 0.01, 0]}
