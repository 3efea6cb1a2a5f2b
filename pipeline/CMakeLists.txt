# fapkit::pipeline — one call per verb: run_<verb>(const <Verb>Options&, const Progress&)
# → <Verb>Summary, the options and summaries documented in include/fapkit/pipeline/. The CLI
# maps flags onto the options and prints the summary; tests call the functions directly.
# Two libraries, by what they load:
#   fapkit::pipeline        FAP files, models, encode/apply/clone, import, glTF export: no image or
#                           video library;
#   fapkit::pipeline_play   play: OSMesa and ISA-L (PNG) through player (videoio only for a
#                           video output, opened by the player);
#   fapkit::pipeline_media  fit, track, synth, analyze, demo, landmarks, resynth: OpenCV, OSMesa, dlib
#                           (through vision and player).
# The fapkit binary opens the last two only for their verbs (media.h).
fapkit_module(pipeline SOURCES
  src/options.cpp src/inputs.cpp src/fap_files.cpp src/model.cpp src/encode.cpp src/export.cpp
  src/import.cpp
  DEPS fapkit::analysis fapkit::converters)

file(READ ${CMAKE_CURRENT_SOURCE_DIR}/src/demo_report.html FAPKIT_DEMO_REPORT_HTML)
configure_file(src/demo_report_html.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/demo_report_html.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS src/demo_report.html)
fapkit_module(pipeline_play SOURCES src/play.cpp src/play_plugin.cpp
  DEPS fapkit::pipeline fapkit::player)
fapkit_module(pipeline_media SOURCES
  src/fit.cpp src/track.cpp src/synth.cpp src/analyze.cpp src/demo.cpp src/landmarks.cpp
  src/resynth.cpp
  src/demo_report.cpp ${CMAKE_CURRENT_BINARY_DIR}/demo_report_html.cpp src/media_plugin.cpp
  DEPS fapkit::pipeline fapkit::vision fapkit::player
  PRIVATE_DEPS nlohmann_json::nlohmann_json opencv_imgproc)
target_include_directories(fapkit_pipeline_media PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
