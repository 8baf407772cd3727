# The real target: a quadrotor flying the module down the DTSS trunk sewer
# (scenes/dtss_sewer.yaml: 6 m HDPE-lined pipe, used water flowing along the invert), the
# camera and lidar facing down at the water 1.5 m below. Take-off into 1 m/s, cruise, stop;
# the position loop wanders a few centimetres, the attitude loop rocks 0.5° at 4 Hz, the rotors
# shake the airframe at 150 Hz and the accelerometer at 160 Hz; a 0.3 m/s² draught along the
# tunnel. Every estimator also runs with its gyro compensation the other way.
seed: 1
scene: ../scenes/dtss_sewer.yaml
trajectory:
  carrier: quadrotor
  facing: floor
  standoff_m: 1.5
  start_x_m: 5.0
  distance_m: 20.0
  speed_mps: 1.0
  profile: trapezoid
  accel_mps2: 0.5
  flight:
    hover_s: 1.0
    drift_m: 0.05
    height_wander_m: 0.03
    wander_period_s: 6.0
    attitude_oscillation_deg: 0.5
    attitude_oscillation_hz: 4.0
    motor_vibration_deg: 0.02
    motor_vibration_hz: 150.0
    draught_mps2: 0.3
    gust_mps2: 0.1
module:
  lighting: leds
  imu:
    vibration_mps2: 1.5
    vibration_hz: 160.0
  camera:
    render_samples_per_binned_px: 1
    surface_cache: true
    motion_blur_px_per_sample: 4
estimators:
  compare_gyro_compensation: true
