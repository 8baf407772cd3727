add_library(tunnelsim_sim
  random.cpp
  trajectory.cpp
  camera_sensor.cpp
  px4flow.cpp
  px4flow_avx2.cpp
  px4flow_i2c.cpp
  klt_flow.cpp
  lidar.cpp
  config_binder.cpp
  config.cpp
  scenario.cpp
  run_output.cpp
  contact_sheet.cpp
  batch.cpp
  check.cpp
  fit.cpp
)
add_library(tunnelsim::sim ALIAS tunnelsim_sim)
target_include_directories(tunnelsim_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tunnelsim_sim
  PUBLIC tunnelsim::estimator tunnelsim::render Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
         opencv_core opencv_imgproc opencv_imgcodecs opencv_video opencv_features2d
  PRIVATE fmt::fmt)
