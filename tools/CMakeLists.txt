add_executable(tunnelsim
  main.cpp
  bench.cpp
)
target_link_libraries(tunnelsim PRIVATE tunnelsim::sim opencv_imgcodecs CLI11::CLI11 fmt::fmt
                                        benchmark::benchmark)
