find_package(GTest REQUIRED)
include(GoogleTest)

get_filename_component(FAPKIT_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)

# fapkit_test(<name> <sources…> LIBS <targets…>)
function(fapkit_test name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${name} PRIVATE
    FAPKIT_SHARED_DIR="${FAPKIT_SHARED_DIR}"
    FAPKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FAPKIT_BINARY="$<TARGET_FILE:fapkit>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

fapkit_test(base_tests
  base/parallel_test.cpp base/error_test.cpp base/file_io_test.cpp
  LIBS fapkit::base)
fapkit_test(fap_tests
  fap/tables_test.cpp fap/fapu_test.cpp fap/fap_reader_test.cpp fap/fap_writer_test.cpp
  fap/samples_test.cpp fap/ops_test.cpp fap/validate_test.cpp fap/limits_test.cpp
  LIBS fapkit::fap)
fapkit_test(converters_tests converters/fap_table_io_test.cpp converters/gltf_test.cpp
  converters/arkit_test.cpp converters/landmark_formats_test.cpp LIBS fapkit::converters)
fapkit_test(cli_tests cli/cli_test.cpp cli/hostile_test.cpp
  LIBS fapkit::fap fapkit::converters fapkit::player nlohmann_json::nlohmann_json)
add_dependencies(cli_tests fapkit)

# The installed package, consumed the way a user would: install into the build tree,
# then configure and build a tiny program with find_package(fapkit). (Not in sanitizer
# builds: the consumer would need the sanitizer runtime too.)
if(NOT FAPKIT_SANITIZE)
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
    -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
endif()
fapkit_test(face_tests face/head_test.cpp face/model_io_test.cpp face/deform_test.cpp face/animate_test.cpp
  face/action_units_test.cpp face/expression_profiles_test.cpp face/landmark_track_test.cpp
  LIBS fapkit::face)
fapkit_test(player_tests player/renderer_test.cpp player/image_io_test.cpp player/video_sink_test.cpp
  player/expression_judge_test.cpp
  LIBS fapkit::player fapkit::converters nlohmann_json::nlohmann_json)
target_link_libraries(player_tests PRIVATE opencv_imgcodecs opencv_imgproc opencv_videoio)
fapkit_test(analysis_tests analysis/encode_test.cpp analysis/statistics_test.cpp
  analysis/head_pose_test.cpp
  LIBS fapkit::vision fapkit::pipeline_media)
fapkit_test(vision_tests vision/fit_test.cpp vision/track_test.cpp vision/synth_test.cpp
  vision/landmarks_test.cpp
  LIBS fapkit::vision fapkit::pipeline_media)
target_link_libraries(analysis_tests PRIVATE opencv_imgcodecs opencv_imgproc)
target_link_libraries(vision_tests PRIVATE opencv_imgcodecs opencv_imgproc)
fapkit_test(pipeline_tests pipeline/demo_test.cpp pipeline/analyze_test.cpp pipeline/verbs_test.cpp
  pipeline/import_test.cpp
  LIBS fapkit::pipeline_media fapkit::pipeline_play nlohmann_json::nlohmann_json)
target_link_libraries(pipeline_tests PRIVATE opencv_imgcodecs)
add_dependencies(pipeline_tests fapkit)
