# libFuzzer targets, one per parser. Build with the `fuzz` preset (clang), then e.g.
#   build/fuzz/fuzz/fap_reader_fuzz -max_total_time=600 corpus/ ../shared/samples/fap/*/
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FAPKIT_BUILD_FUZZ needs clang (use the fuzz preset)")
endif()
function(fapkit_fuzzer name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE fapkit::fap fapkit::converters)
endfunction()
fapkit_fuzzer(fap_reader_fuzz fap_reader_fuzz.cpp)
