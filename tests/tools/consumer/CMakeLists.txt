# A user's own C++ built against the installed harness: find_package(TunnelSim) and the
# estimators and log reader it exports (tests/tools/package_test builds it).
cmake_minimum_required(VERSION 3.25)
project(tunnelsim_consumer CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(TunnelSim 0.1 REQUIRED)
add_executable(replay_standard replay_standard.cpp)
target_link_libraries(replay_standard PRIVATE tunnelsim::estimator)
