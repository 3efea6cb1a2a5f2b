# fapkit::converters — FAP streams as CSV/JSON (later: glTF export, OBJ, ARKit weights).
fapkit_module(converters SOURCES src/fap_table_io.cpp
  DEPS fapkit::fap PRIVATE_DEPS nlohmann_json::nlohmann_json)
