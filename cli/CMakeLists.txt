# The one fapkit binary: parsing and printing only; the work is in the libraries.
add_executable(fapkit src/main.cpp src/verbs_fap.cpp src/verbs_model.cpp src/verbs_play.cpp)
target_link_libraries(fapkit PRIVATE fapkit::fap fapkit::face fapkit::player fapkit::converters CLI11::CLI11
  nlohmann_json::nlohmann_json)
fapkit_warnings(fapkit)
install(TARGETS fapkit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
