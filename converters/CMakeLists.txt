# fapkit::converters — FAP streams as CSV/JSON, OBJ export (later: glTF, ARKit weights).
fapkit_module(converters SOURCES src/fap_table_io.cpp src/obj.cpp
  DEPS fapkit::fap fapkit::face PRIVATE_DEPS nlohmann_json::nlohmann_json)
