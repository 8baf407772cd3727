add_library(tunnelsim_sim
  random.cpp
  # the world it moves through
  world/trajectory.cpp
  world/flight.cpp
  # what the module carries
  module/camera_sensor.cpp
  module/px4flow.cpp
  module/px4flow_avx2.cpp
  module/px4flow_i2c.cpp
  module/klt_flow.cpp
  module/lidar.cpp
  module/gyro.cpp
  module/imu.cpp
  module/faults.cpp
  module/px4flow_board.cpp
  module/read_schedule.cpp
  # the harness that runs and judges it
  harness/config_binder.cpp
  harness/config.cpp
  harness/scenario.cpp
  harness/run_output.cpp
  harness/contact_sheet.cpp
  harness/batch.cpp
  harness/run_queue.cpp
  harness/check.cpp
  harness/fit.cpp
  harness/tune.cpp
  harness/report.cpp
  harness/flight_options.cpp
  harness/run_cost.cpp
)
add_library(tunnelsim::sim ALIAS tunnelsim_sim)
# The camera's per-pixel pass: sqrt and lrint are inlined only where they may skip errno (never read).
set_source_files_properties(module/camera_sensor.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
target_include_directories(tunnelsim_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tunnelsim_sim
  PUBLIC tunnelsim::estimator tunnelsim::render Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
         opencv_core opencv_imgproc opencv_imgcodecs opencv_video opencv_features2d
  PRIVATE fmt::fmt NLopt::nlopt)
