add_library(tunnelsim_estimator
  sensor_log.cpp
  measurement.cpp
  paper.cpp
  hold_last.cpp
  imu_prediction.cpp
  kalman.cpp
  estimators.cpp
  external.cpp
  packed_bytes.cpp
  ulog.cpp
  dataflash.cpp
  autopilot_log.cpp
  flown_path.cpp
  px4_ulog.cpp
  mavlink.cpp
  score.cpp
)
add_library(tunnelsim::estimator ALIAS tunnelsim_estimator)
target_include_directories(tunnelsim_estimator PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/tunnelsim>)
target_link_libraries(tunnelsim_estimator PRIVATE fmt::fmt ${CMAKE_DL_LIBS})

# Installed as the CMake package TunnelSim (find_package(TunnelSim); tunnelsim::estimator): the
# estimators, the log reader and scoring for a user's own C++, with the plug-in ABI's header.
set_target_properties(tunnelsim_estimator PROPERTIES EXPORT_NAME estimator)
install(TARGETS tunnelsim_estimator EXPORT TunnelSimTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES estimators.hpp external.hpp hold_last.hpp imu_prediction.hpp kalman.hpp measurement.hpp paper.hpp
              readout.hpp score.hpp sensor_log.hpp packed_bytes.hpp ulog.hpp dataflash.hpp log_fields.hpp autopilot_log.hpp flown_path.hpp px4_ulog.hpp mavlink.hpp plugin_abi.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tunnelsim/estimator)
set(package_dir ${CMAKE_INSTALL_LIBDIR}/cmake/TunnelSim)
install(EXPORT TunnelSimTargets NAMESPACE tunnelsim:: DESTINATION ${package_dir})
configure_package_config_file(TunnelSimConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/TunnelSimConfig.cmake
                              INSTALL_DESTINATION ${package_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/TunnelSimConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/TunnelSimConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/TunnelSimConfigVersion.cmake
        DESTINATION ${package_dir})
