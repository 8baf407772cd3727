cmake_minimum_required(VERSION 3.25)
project(tunnelsim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(TUNNELSIM_BUILD_TESTS "Build the GoogleTest suites" ON)

# Every dependency comes from Debian's packages (tools/bootstrap installs them).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs video features2d)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(benchmark REQUIRED)

add_compile_options(-Wall -Wextra -Wpedantic)

add_subdirectory(estimator)
add_subdirectory(render)
add_subdirectory(sim)
add_subdirectory(tools)

if(TUNNELSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
