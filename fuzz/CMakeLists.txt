# libFuzzer targets (clang only): configure with -DCMAKE_CXX_COMPILER=clang++
# -DCHUTEFLOW_FUZZ=ON; scripts/fuzz.sh builds and runs them briefly.
foreach(target fuzz_config fuzz_init_file fuzz_sweep_file fuzz_checkpoint fuzz_csv)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE chuteflow_app)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
