# One executable per layer; every test is registered with ctest through gtest_discover_tests.
function(tunnelsim_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE tunnelsim::experiments GTest::gtest GTest::gtest_main fmt::fmt)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    TUNNELSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TUNNELSIM_CLI="$<TARGET_FILE:tunnelsim>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

tunnelsim_test(estimator_tests
  estimator/test_estimators.cpp
  estimator/test_estimators_beyond.cpp
  estimator/test_sensor_log.cpp
  estimator/test_external.cpp
  estimator/test_ulog.cpp
  estimator/test_dataflash.cpp
  estimator/test_autopilot_log.cpp)
# The worked examples of the user's own estimator, run against the built-ins.
target_compile_definitions(estimator_tests PRIVATE
  TUNNELSIM_STANDARD_PIPE="$<TARGET_FILE:standard_pipe>"
  TUNNELSIM_STANDARD_PLUGIN="$<TARGET_FILE:standard_plugin>")
add_dependencies(estimator_tests standard_pipe standard_plugin)
tunnelsim_test(render_tests
  render/test_renderer.cpp
  render/test_far_from_origin.cpp
  render/test_surface_cache.cpp
  render/test_view_probe.cpp
  render/test_gl_workspace.cpp
  render/test_surface_cache_sewer.cpp)
tunnelsim_test(sim_tests
  sim/test_px4flow.cpp
  sim/test_px4flow_kernels.cpp
  sim/test_integral_frame.cpp
  sim/test_px4flow_gyro.cpp
  sim/test_lens.cpp
  sim/test_parts.cpp
  sim/test_pmw3901.cpp
  sim/test_config.cpp
  sim/test_trajectory.cpp
  sim/test_recorded_trajectory.cpp
  sim/test_quadrotor.cpp
  sim/test_sensors.cpp
  sim/test_faults.cpp
  sim/test_end_to_end.cpp
  sim/test_scenario_setup.cpp
  sim/test_realism.cpp
  sim/test_fuzz_regressions.cpp)
tunnelsim_test(experiments_tests
  experiments/test_batch.cpp
  experiments/test_run_queue.cpp
  experiments/test_run_cost.cpp
  experiments/test_tune.cpp
  experiments/test_report.cpp
  experiments/test_design.cpp)
tunnelsim_test(cli_tests
  tools/test_cli.cpp
  tools/test_one_writer.cpp)
add_dependencies(cli_tests tunnelsim standard_plugin)
target_compile_definitions(cli_tests PRIVATE TUNNELSIM_STANDARD_PLUGIN="$<TARGET_FILE:standard_plugin>")

# A real single-node Slurm (installs slurm-wlm and munge, starts the daemons): labelled, so
# `tools/test` leaves it out; run it with TUNNELSIM_LONG=1 tools/test -L slurm.
add_test(NAME SlurmBatch.QuickAsJobArrayMergesToTheUnshardedBatch
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/slurm_batch_test)
set_tests_properties(SlurmBatch.QuickAsJobArrayMergesToTheUnshardedBatch PROPERTIES LABELS "long;slurm" TIMEOUT 1200)

# kill -9 at 20 instants, a full disk and a read-only folder (needs root for its tmpfs mounts):
# labelled; run it with TUNNELSIM_LONG=1 tools/test -L crash.
add_test(NAME CrashResume.KilledFullAndReadOnlyBatchesResumeByteIdentical
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/crash_resume_test)
set_tests_properties(CrashResume.KilledFullAndReadOnlyBatchesResumeByteIdentical PROPERTIES LABELS "long;crash" TIMEOUT 1800)

# The estimators as flight code: Cortex-M4F and M7, float and double, under QEMU, against the
# host build on stored logs (about a minute: five small builds and a few QEMU runs).
add_test(NAME Flight.CortexMBuildsMatchTheHostOnStoredLogs
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/flight_test --build ${CMAKE_BINARY_DIR}/flight
          --cli $<TARGET_FILE:tunnelsim> --config ${CMAKE_CURRENT_SOURCE_DIR}/estimator/data/flight_options.yaml
          ${CMAKE_CURRENT_SOURCE_DIR}/estimator/data/floor_no_leds_50m.csv
          ${CMAKE_CURRENT_SOURCE_DIR}/estimator/data/ceiling_leds_50m.csv)
set_tests_properties(Flight.CortexMBuildsMatchTheHostOnStoredLogs PROPERTIES LABELS "flight" TIMEOUT 900)

# Folder names a shell would run as code, through batch, plots, tune, parallel_batch and slurm_batch.
add_test(NAME HostileNames.QuotesSpacesDollarsAndNewlinesAreOnlyNames
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/hostile_names_test
          --cli $<TARGET_FILE:tunnelsim> --source ${PROJECT_SOURCE_DIR})
set_tests_properties(HostileNames.QuotesSpacesDollarsAndNewlinesAreOnlyNames PROPERTIES TIMEOUT 600)

# A batch of 1,000 short runs through to its plots, every process of it under 1 GB.
add_test(NAME ManyRuns.AThousandRunBatchStaysUnderAGigabyteAndPlotsItsSummary
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/many_runs_test
          --cli $<TARGET_FILE:tunnelsim> --source ${PROJECT_SOURCE_DIR})
set_tests_properties(ManyRuns.AThousandRunBatchStaysUnderAGigabyteAndPlotsItsSummary PROPERTIES TIMEOUT 900)

# The configuration reference is the loader's own description of every key, written again.
add_test(NAME Docs.ConfigurationReferenceIsCurrent
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/docs_current_test
          --cli $<TARGET_FILE:tunnelsim> --source ${PROJECT_SOURCE_DIR})

# docs/your_tunnel.md step by step: its files written, its commands run in order.
add_test(NAME Docs.YourTunnelStepByStep
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/doc_steps_test
          --cli $<TARGET_FILE:tunnelsim> --source ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/docs/your_tunnel.md)
set_tests_properties(Docs.YourTunnelStepByStep PROPERTIES TIMEOUT 900)

# The GL headers reach only the render/ units that call GL.
add_test(NAME Layers.OnlyWhatDrawsIncludesGl
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/gl_reach_test --build ${CMAKE_BINARY_DIR})

# Every command the README shows, run on the shipped configs cut to 0.3 m runs.
add_test(NAME ReadmeCommands
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/readme_commands_test
          --cli $<TARGET_FILE:tunnelsim> --source ${PROJECT_SOURCE_DIR})
set_tests_properties(ReadmeCommands PROPERTIES TIMEOUT 900)

# The Debian package unpacked into a scratch root and run there, the CI recipe's check, and a
# find_package(TunnelSim) consumer. Not in a sanitizer build: its package's static library would
# need the sanitizers' runtime in every consumer.
if(NOT TUNNELSIM_SANITIZE)
  add_test(NAME Package.TheDebianPackageRunsFromAScratchRootAndFindPackageBuildsAConsumer
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/package_test ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(Package.TheDebianPackageRunsFromAScratchRootAndFindPackageBuildsAConsumer PROPERTIES TIMEOUT 600)
endif()
