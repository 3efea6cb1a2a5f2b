# fapkit_module(<name> SOURCES … [DEPS …] [PRIVATE_DEPS …])
# One shared library per module, a folder each: target fapkit_<name>, alias
# fapkit::<name>, public headers in <folder>/include/fapkit/<folder>/, installed and exported.
# Shared, so that the fapkit binary loads only the modules a verb uses: the image and video
# verbs' libraries (OpenCV, OSMesa, dlib, through vision/player/pipeline_media) are opened on
# demand (cli/src/media.cpp), and every module exists once in a process.
function(fapkit_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(fapkit_${name} SHARED ${M_SOURCES})
  add_library(fapkit::${name} ALIAS fapkit_${name})
  set_target_properties(fapkit_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME fapkit_${name}
    POSITION_INDEPENDENT_CODE ON INSTALL_RPATH "$ORIGIN")
  # Calls inside a library are not interposed: they inline as in a static build.
  target_compile_options(fapkit_${name} PRIVATE -fno-semantic-interposition)
  target_compile_features(fapkit_${name} PUBLIC cxx_std_20)
  target_include_directories(fapkit_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(fapkit_${name} PUBLIC ${M_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  fapkit_warnings(fapkit_${name})
  install(TARGETS fapkit_${name} EXPORT fapkitTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include)  # (video/ has none: make_video_sink is player's)
    install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endfunction()

function(fapkit_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion)
  # GCC 12 misfires at -O2 and above inside libraries' headers: -Wrestrict in libstdc++'s
  # string concatenation (GCC bug 105329: "accessing 9223372036854775810 or more bytes" for
  # `"text" + s`), -Wstringop-overread in Eigen's SSE stores (umeyama of 2 × 51 points,
  # vision/src/landmarks.cpp: "reading 16 bytes from a region of size 8").
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict -Wno-stringop-overread)
  endif()
endfunction()
