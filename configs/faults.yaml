# What each sensor and bus fault does to each estimator: the field's best case (the passenger
# tunnel's floor under the LEDs, 20 m) once healthy and once per fault, each cell the
# estimator's error against the run's own truth. docs/faults.md's table is this batch's table.md:
#   tools/tunnelsim batch configs/faults.yaml --out out/faults --jobs 2
# Every fault's keys and units: docs/faults.md.
base: passenger_tunnel.yaml
overrides:
  trajectory.distance_m: 20.0
  # So that the gyro's faults reach an estimator: the standard one subtracts the gyro integral.
  estimators.standard.gyro_compensation: true
matrix:
  - name: fault
    key: faults
    values:
      none: {}
      lidar_dropouts: {lidar: {dropout_rate_hz: 0.5, dropout_s: 0.5}}
      lidar_spikes: {lidar: {spike_probability: 0.05, spike_extra_m: 3.0}}
      lidar_stuck: {lidar: {stuck_at_s: 10, stuck_for_s: 10}}
      lidar_drift: {lidar: {bias_drift_m_per_s: 0.005}}
      missed_reads: {i2c: {missed_read_probability: 0.1}}
      late_reads: {i2c: {late_read_probability: 0.05, late_read_s: 0.3}}
      read_jitter: {i2c: {read_jitter_s: 0.005}}
      stalled_logger: {i2c: {late_read_probability: 0.02, late_read_s: 12}}
      clock_wrap: {px4flow: {boot_time_s: 4280}}
      reboot: {px4flow: {reboot_at_s: 15, reboot_s: 1.0}}
      lamp_flashes: {camera: {flash_rate_hz: 0.2, flash_s: 0.1}}
      lens_fog: {camera: {fog_start_s: 5, fog_per_s: 0.02, fog_max: 0.9}}
      dropped_frames: {camera: {drop_probability: 0.05}}
      gyro_stuck: {gyro: {stuck_at_s: 10, stuck_for_s: 1}}
      gyro_bias_step: {gyro: {bias_step_at_s: 10, bias_step_rad_s: [0, 0.02, 0]}}
  - name: run
    key: seed
    values: {reference: 1}
table: {rows: fault, columns: run, value: error_m}
