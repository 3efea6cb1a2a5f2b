cmake_minimum_required(VERSION 3.25)
project(fapkit VERSION 0.1.0 DESCRIPTION "MPEG-4 facial animation toolchain" LANGUAGES CXX)

option(FAPKIT_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(FAPKIT_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(FAPKIT_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(FAPKIT_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(cmake/fapkit_module.cmake)

if(FAPKIT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Dependencies, all from Debian packages, as imported targets.
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(Threads REQUIRED)

# Every library in one folder of the build tree, as installed: the libraries opened on
# demand (pipeline_play, pipeline_media, video) are found beside the one that opens them.
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

add_subdirectory(base)
add_subdirectory(fap)
add_subdirectory(face)
add_subdirectory(analysis)
add_subdirectory(player)
add_subdirectory(video)
add_subdirectory(vision)
add_subdirectory(converters)
add_subdirectory(pipeline)
add_subdirectory(pipeline_play)
add_subdirectory(pipeline_media)
add_subdirectory(cli)

if(FAPKIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FAPKIT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FAPKIT_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# Installed package: find_package(fapkit) gives fapkit::fap and friends.
include(CMakePackageConfigHelpers)
install(EXPORT fapkitTargets NAMESPACE fapkit:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fapkit)
configure_package_config_file(cmake/fapkitConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/fapkitConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fapkit)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fapkitConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fapkitConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/fapkitConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fapkit)
