# The estimators as flight code, a project of its own: for the host (the reference), or with
# arm-none-eabi.cmake for a Cortex-M4F (Teensy 3.x class) or M7 (Teensy 4.x class) run under
# QEMU's MPS2 boards. tools/flight_test builds every variant and compares them.
#   cmake -S estimator/flight -B build-flight/m7-double -DCMAKE_TOOLCHAIN_FILE=estimator/flight/arm-none-eabi.cmake \
#         -DFLIGHT_CPU=cortex-m7 -DFLIGHT_REAL=double
cmake_minimum_required(VERSION 3.16)
project(tunnelsim_flight CXX)

set(FLIGHT_REAL double CACHE STRING "the estimators' arithmetic: double or float")
set(FLIGHT_OPTIONS_HEADER "${CMAKE_CURRENT_SOURCE_DIR}/default_options.hpp" CACHE FILEPATH
    "header defining kFlightOptions (tunnelsim flight-options writes one from a best.yaml)")
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

get_filename_component(estimator_dir "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)
get_filename_component(source_root "${estimator_dir}/.." ABSOLUTE)
# The update path only: no log reader, no scoring, no factory (they allocate and throw).
add_executable(flight_replay
  replay_main.cpp
  ${estimator_dir}/measurement.cpp
  ${estimator_dir}/paper.cpp
  ${estimator_dir}/hold_last.cpp
  ${estimator_dir}/imu_prediction.cpp
  ${estimator_dir}/kalman.cpp)
target_include_directories(flight_replay PRIVATE ${source_root} ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(flight_replay PRIVATE "TUNNELSIM_FLIGHT_OPTIONS_HEADER=\"${FLIGHT_OPTIONS_HEADER}\"")
if(FLIGHT_REAL STREQUAL "float")
  target_compile_definitions(flight_replay PRIVATE TUNNELSIM_ESTIMATOR_FLOAT)
elseif(NOT FLIGHT_REAL STREQUAL "double")
  message(FATAL_ERROR "FLIGHT_REAL must be double or float, got '${FLIGHT_REAL}'")
endif()
# The same arithmetic everywhere: no fused multiply-adds (a contraction rounds once where the
# source rounds twice), no errno from sqrt.
target_compile_options(flight_replay PRIVATE -O2 -ffp-contract=off -fno-math-errno -fno-exceptions -fno-rtti
                                             -Wall -Wextra -Werror=double-promotion)
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  target_sources(flight_replay PRIVATE io_semihosting.cpp startup.cpp)
  target_link_options(flight_replay PRIVATE -T${CMAKE_CURRENT_SOURCE_DIR}/mps2.ld -nostartfiles --specs=nano.specs
                                            --specs=nosys.specs -Wl,--gc-sections -Wl,-Map=flight_replay.map)
  target_link_libraries(flight_replay PRIVATE m)
  set_target_properties(flight_replay PROPERTIES SUFFIX ".elf")
else()
  target_sources(flight_replay PRIVATE io_host.cpp)
endif()
