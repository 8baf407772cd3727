# A UAV-like flight down the field test's venue, for the estimators' table: no gait, a take-off
# to 1.2 m/s and a stop (trapezoid at 0.5 m/s²), height wander, the attitude loop's nod and
# roll (a few degrees at 2–3 Hz: the flow sees rotation the gyro sees too), and motor
# vibration on the accelerometer (1.5 m/s² at 160 Hz, aliased by its 500 Hz sampling). Floor
# 1.45 m below, with and without the LEDs, every estimator with and without gyro compensation
# (the Kalman filter's default is with; the others' without).
base: passenger_tunnel.yaml
overrides:
  trajectory.standoff_by_facing_m.floor: 1.45   # a UAV's height over the floor, not the walker's
  trajectory.speed_mps: 1.2
  trajectory.profile: trapezoid
  trajectory.accel_mps2: 0.5
  trajectory.surge_fraction: 0.0
  trajectory.heave_amplitude_m: 0.05
  trajectory.heave_frequency_hz: 0.3
  trajectory.nod_amplitude_deg: 2.0
  trajectory.nod_frequency_hz: 2.5
  trajectory.roll_amplitude_deg: 1.5
  trajectory.roll_frequency_hz: 2.0
  module.imu.vibration_mps2: 1.5
  module.imu.vibration_hz: 160.0
matrix:
  - name: lighting
    key: module.lighting
    values: [leds, no_leds]
  - name: gyro
    key: estimators
    values:
      uncompensated:
        standard: {gyro_compensation: false}
        prediction: {gyro_compensation: false}
        hold_last: {gyro_compensation: false}
        imu_prediction: {gyro_compensation: false}
        kalman: {gyro_compensation: false}
      compensated:
        standard: {gyro_compensation: true}
        prediction: {gyro_compensation: true}
        hold_last: {gyro_compensation: true}
        imu_prediction: {gyro_compensation: true}
        kalman: {gyro_compensation: true}
  - name: seed
    key: seed
    values: [1, 2]
table: {rows: lighting, columns: gyro}
