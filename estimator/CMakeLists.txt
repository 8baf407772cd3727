add_library(tunnelsim_estimator
  sensor_log.cpp
  measurement.cpp
  paper.cpp
  hold_last.cpp
  imu_prediction.cpp
  kalman.cpp
  estimators.cpp
  external.cpp
  score.cpp
)
add_library(tunnelsim::estimator ALIAS tunnelsim_estimator)
target_include_directories(tunnelsim_estimator PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tunnelsim_estimator PRIVATE fmt::fmt ${CMAKE_DL_LIBS})
