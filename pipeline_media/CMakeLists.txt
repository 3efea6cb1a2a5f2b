# fapkit::pipeline_media — the verbs that look at pixels (fapkit/pipeline/fit.h, track.h,
# synth.h, analyze.h, demo.h, landmarks.h, resynth.h; entry points in media.h): OpenCV,
# OSMesa and dlib through vision and player. The demo's report template is embedded at
# build time.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/src/demo_report.html FAPKIT_DEMO_REPORT_HTML)
configure_file(src/demo_report_html.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/demo_report_html.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS src/demo_report.html)
fapkit_module(pipeline_media SOURCES
  src/fit.cpp src/track.cpp src/synth.cpp src/analyze.cpp src/demo.cpp src/landmarks.cpp
  src/resynth.cpp
  src/demo_report.cpp ${CMAKE_CURRENT_BINARY_DIR}/demo_report_html.cpp src/media_plugin.cpp
  DEPS fapkit::pipeline fapkit::vision fapkit::player
  PRIVATE_DEPS nlohmann_json::nlohmann_json opencv_imgproc)
target_include_directories(fapkit_pipeline_media PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
