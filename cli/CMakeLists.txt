# The one fapkit binary: flags onto pipeline options, summaries printed; the work is in
# fapkit::pipeline. The image and video verbs' libraries (fapkit::pipeline_play,
# fapkit::pipeline_media) are not linked but opened when one of them runs (src/media.cpp),
# so that the other verbs start without loading OpenCV, OSMesa and dlib.
add_executable(fapkit src/main.cpp src/media.cpp src/verbs_fap.cpp src/verbs_model.cpp
  src/verbs_play.cpp src/verbs_analysis.cpp src/verbs_synthesis.cpp src/verbs_export.cpp
  src/verbs_demo.cpp src/verbs_import.cpp)
target_link_libraries(fapkit PRIVATE fapkit::pipeline CLI11::CLI11 nlohmann_json::nlohmann_json)
# Opened at run time (src/media.cpp, fapkit/base/plugin.h): built with the binary.
add_dependencies(fapkit fapkit_pipeline_media fapkit_pipeline_play fapkit_video)
set_target_properties(fapkit PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
fapkit_warnings(fapkit)
install(TARGETS fapkit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
