# libFuzzer targets (TUNNELSIM_FUZZ=ON, clang): tools/fuzz builds and runs them on the corpora
# in tests/fuzz/corpus/<target>/.
foreach(target fuzz_scenario fuzz_scene fuzz_batch fuzz_log fuzz_ulog fuzz_dataflash fuzz_mesh)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE tunnelsim::experiments)
  target_compile_definitions(${target} PRIVATE TUNNELSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
