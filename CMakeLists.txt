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
option(TUNNELSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (tools/test --sanitize)" OFF)
option(TUNNELSIM_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; tools/fuzz)" OFF)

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
find_package(NLopt REQUIRED)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

add_compile_options(-Wall -Wextra -Wpedantic)
if(TUNNELSIM_SANITIZE)
  # Any undefined behaviour is an error, not a warning that scrolls by.
  set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_compile_options(${sanitizers})
  add_link_options(${sanitizers})
endif()
if(TUNNELSIM_FUZZ)
  # Every library instrumented for coverage and memory errors; the targets add libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(estimator)
add_subdirectory(render)
add_subdirectory(sim)
add_subdirectory(tools)
add_subdirectory(examples)

# cmake --install: the CLI in bin/, what it reads in share/tunnelsim/ (scenes, configs, the plot
# helpers it finds beside itself, the examples, the GLSL sources it carries compiled in), the
# docs; estimator/CMakeLists.txt adds the CMake package. CPack makes it a Debian package.
install(TARGETS tunnelsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(share_dir ${CMAKE_INSTALL_DATADIR}/tunnelsim)
install(DIRECTORY scenes configs examples DESTINATION ${share_dir})
install(PROGRAMS tools/plot_run tools/plot_batch tools/plot_tune DESTINATION ${share_dir}/tools)
install(FILES tools/plotting.py DESTINATION ${share_dir}/tools)
install(DIRECTORY render/shaders/ DESTINATION ${share_dir}/shaders FILES_MATCHING PATTERN "*.glsl" PATTERN "*.vert" PATTERN "*.frag")
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME tunnelsim)
set(CPACK_PACKAGE_VENDOR "TunnelSim")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Optical-flow odometry in dark tunnels, simulated: renderer, PX4Flow emulator, estimators")
set(CPACK_PACKAGE_CONTACT "TunnelSim developers <tunnelsim@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)              # its libraries' packages, from dpkg-shlibdeps
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3")          # the plot helpers' and the examples' interpreter
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3-matplotlib, libfmt-dev")  # plots; find_package(TunnelSim)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
include(CPack)

if(TUNNELSIM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(TUNNELSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
