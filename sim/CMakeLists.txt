# tunnelsim::sim simulates one run: the world, the module's parts, their configuration, and
# the scenario that drives them. tunnelsim::experiments runs many: batches, checks, fits,
# tuning and reports (and is the only part that links NLopt).
add_library(tunnelsim_sim
  random.cpp
  # the world it moves through
  world/trajectory.cpp
  world/quadrotor.cpp
  world/recorded_trajectory.cpp
  # what the module carries
  module/camera_sensor.cpp
  module/lens.cpp
  module/module_options.cpp
  module/parts.cpp
  module/px4flow.cpp
  module/px4flow_avx2.cpp
  module/px4flow_i2c.cpp
  module/px4flow_gyro.cpp
  module/klt_flow.cpp
  module/lidar.cpp
  module/gyro.cpp
  module/imu.cpp
  module/faults.cpp
  module/pmw3901.cpp
  module/px4flow_board.cpp
  module/read_schedule.cpp
  module/lights.cpp
  module/exposure.cpp
  module/lidar_target.cpp
  # every option as YAML, in and out
  config/binder.cpp
  config/scene_keys.cpp
  config/world_keys.cpp
  config/module_keys.cpp
  config/estimator_keys.cpp
  config/scenario_yaml.cpp
  config/flight_header.cpp
  config/config_reference.cpp
  # one run
  run/scenario.cpp
  run/run_result.cpp
  run/run_output.cpp
  run/contact_sheet.cpp
  run/run_cost.cpp
)
add_library(tunnelsim::sim ALIAS tunnelsim_sim)
# The camera's per-pixel pass: sqrt and lrint are inlined only where they may skip errno (never read).
set_source_files_properties(module/camera_sensor.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
target_include_directories(tunnelsim_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tunnelsim_sim
  PUBLIC tunnelsim::estimator tunnelsim::render Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
         opencv_core opencv_imgproc opencv_imgcodecs opencv_video opencv_features2d
  PRIVATE fmt::fmt)

add_library(tunnelsim_experiments
  experiments/batch_spec.cpp
  experiments/run_records.cpp
  experiments/folder_lock.cpp
  experiments/worker_pool.cpp
  experiments/batch.cpp
  experiments/batch_tables.cpp
  experiments/batch_cost.cpp
  experiments/run_queue.cpp
  experiments/check.cpp
  experiments/fit.cpp
  experiments/tune_spec.cpp
  experiments/tune.cpp
  experiments/design.cpp
  experiments/report.cpp
)
add_library(tunnelsim::experiments ALIAS tunnelsim_experiments)
target_link_libraries(tunnelsim_experiments PUBLIC tunnelsim::sim PRIVATE fmt::fmt NLopt::nlopt)
