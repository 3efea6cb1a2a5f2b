# fapkit::analysis — the paper's method on dynamic models: fitted faces and tracks as data,
# statistics (normalisation, distances, trimming, generalized median, MAD), FAP encoding,
# round trips, cloning and applying streams. No image library (those are fapkit::vision's).
fapkit_module(analysis SOURCES
  src/fitted_face.cpp src/dynamic_model.cpp src/statistics.cpp src/encode.cpp src/roundtrip.cpp
  src/synthesis.cpp src/dataset.cpp src/correspondences.cpp src/landmark_import.cpp src/head_pose.cpp
  DEPS fapkit::face PRIVATE_DEPS nlohmann_json::nlohmann_json Threads::Threads)
