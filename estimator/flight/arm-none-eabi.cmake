# Cross-compiling the flight estimators with Debian's gcc-arm-none-eabi and newlib.
# FLIGHT_CPU: cortex-m4 (single-precision FPU, fpv4-sp-d16: a Teensy 3.5/3.6) or cortex-m7
# (double-precision FPU, fpv5-d16: a Teensy 4.x).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
set(FLIGHT_CPU cortex-m4 CACHE STRING "cortex-m4 or cortex-m7")
if(FLIGHT_CPU STREQUAL "cortex-m4")
  set(cpu_flags "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16")
elseif(FLIGHT_CPU STREQUAL "cortex-m7")
  set(cpu_flags "-mcpu=cortex-m7 -mthumb -mfloat-abi=hard -mfpu=fpv5-d16")
else()
  message(FATAL_ERROR "FLIGHT_CPU must be cortex-m4 or cortex-m7, got '${FLIGHT_CPU}'")
endif()
set(CMAKE_CXX_FLAGS_INIT "${cpu_flags}")
set(CMAKE_C_FLAGS_INIT "${cpu_flags}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${cpu_flags}")
