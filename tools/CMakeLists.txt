add_executable(tunnelsim
  main.cpp
  cli.cpp
  run_commands.cpp
  experiment_commands.cpp
  helper_process.cpp
  udp_sender.cpp
  bench.cpp
)
target_compile_definitions(tunnelsim PRIVATE TUNNELSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  # the worked examples the bench measures the user's own estimators with
  TUNNELSIM_STANDARD_PIPE="$<TARGET_FILE:standard_pipe>" TUNNELSIM_STANDARD_PLUGIN="$<TARGET_FILE:standard_plugin>")
target_link_libraries(tunnelsim PRIVATE tunnelsim::experiments opencv_imgcodecs CLI11::CLI11 fmt::fmt
                                        benchmark::benchmark)
