# fapkit::app — the pipelines behind the verbs that span modules (synth, demo), as a
# library so that tests call them directly. Not installed.
add_library(fapkit_app STATIC src/app/synth_run.cpp src/app/analyze_run.cpp src/app/demo_run.cpp)
add_library(fapkit::app ALIAS fapkit_app)
target_include_directories(fapkit_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fapkit_app PUBLIC fapkit::analysis fapkit::player fapkit::converters
  PRIVATE nlohmann_json::nlohmann_json)
fapkit_warnings(fapkit_app)

# The one fapkit binary: parsing and printing only; the work is in the libraries.
add_executable(fapkit src/main.cpp src/verbs_fap.cpp src/verbs_model.cpp src/verbs_play.cpp
  src/verbs_analysis.cpp src/verbs_synthesis.cpp src/verbs_export.cpp src/verbs_demo.cpp)
target_link_libraries(fapkit PRIVATE fapkit::app fapkit::fap fapkit::face fapkit::player fapkit::analysis
  fapkit::converters CLI11::CLI11 nlohmann_json::nlohmann_json)
fapkit_warnings(fapkit)
install(TARGETS fapkit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
