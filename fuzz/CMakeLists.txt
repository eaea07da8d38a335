# libFuzzer targets for the loaders of what a user hands socnav (make fuzz; docs/benchmarks.md).
# The build folder compiles everything with -fsanitize=fuzzer-no-link,address,undefined
# (Makefile), so the libraries are instrumented for coverage; each target links libFuzzer.
foreach(target yaml_fuzz sectioned_file_fuzz json_fuzz dataset_fuzz)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
target_link_libraries(yaml_fuzz PRIVATE socnav::sim)
target_link_libraries(sectioned_file_fuzz PRIVATE socnav::core)
target_link_libraries(json_fuzz PRIVATE socnav::core)
target_link_libraries(dataset_fuzz PRIVATE socnav::data)
