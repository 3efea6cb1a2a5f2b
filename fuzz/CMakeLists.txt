# libFuzzer targets, one per parser. Build with the `fuzz` preset (clang), then e.g.
#   build/fuzz/fuzz/fap_reader_fuzz -max_total_time=600 fuzz/corpus/fap ../shared/samples/fap/*/
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FAPKIT_BUILD_FUZZ needs clang (use the fuzz preset)")
endif()
function(fapkit_fuzzer name source)
  add_executable(${name} ${source})
  # Undefined behaviour (a float cast past an int, an overflow) stops the run: a finding,
  # not a line in the log the fuzzer goes past.
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined
                                         -fno-sanitize-recover=undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE fapkit::vision fapkit::converters)
  target_compile_definitions(${name} PRIVATE ${ARGN})
endfunction()
fapkit_fuzzer(fap_reader_fuzz fap_reader_fuzz.cpp)
foreach(t WFM FACE_JSON HEAD FITTED TRACK ANIM MANIFEST CLICKS FAP_CSV IMAGE_HEADER OPENFACE LANDMARKS ARKIT BOUNDARY)
  string(TOLOWER ${t} lower)
  fapkit_fuzzer(${lower}_fuzz parsers_fuzz.cpp FAPKIT_FUZZ_${t})
endforeach()
