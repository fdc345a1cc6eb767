# libFuzzer targets (clang only): configure with CC=clang-14 CXX=clang++-14 -DLTSG_FUZZ=ON and
# LTSG_SANITIZE="address;undefined;fuzzer-no-link" so the library is instrumented too.
foreach(name scenario record model part results)
  add_executable(${name}_fuzzer ${name}_fuzzer.cpp)
  target_link_libraries(${name}_fuzzer PRIVATE ltsg::ltsg)
  target_compile_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
target_link_libraries(results_fuzzer PRIVATE HDF5::HDF5)  # it edits a results.h5 of its own
