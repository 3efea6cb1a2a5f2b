# fapkit::converters — FAP streams as CSV/JSON, OBJ, glTF/GLB export (tinygltf).
find_package(TinyGLTF REQUIRED)
fapkit_module(converters SOURCES src/fap_table_io.cpp src/obj.cpp src/gltf.cpp src/gltf_morphs.cpp src/arkit.cpp src/arkit_capture.cpp
  src/csv.cpp src/landmark_formats.cpp
  DEPS fapkit::fap fapkit::face PRIVATE_DEPS nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF)
