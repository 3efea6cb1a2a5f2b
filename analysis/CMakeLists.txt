# fapkit::analysis — the paper's method: fitting, KLT tracking with deformation, dynamic
# models, statistics (normalisation, distances, trimming, generalized median, MAD),
# FAP extraction, cloning, the synthetic dataset's ground truth, and dlib's 68 landmarks.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio video objdetect)
find_package(dlib REQUIRED)
fapkit_module(analysis SOURCES
  src/image_io.cpp src/fitted_face.cpp src/dynamic_model.cpp src/fit.cpp src/track.cpp src/track_model.cpp src/synth.cpp
  src/statistics.cpp src/encode.cpp src/roundtrip.cpp src/landmarks.cpp src/synthesis.cpp
  DEPS fapkit::face opencv_core PRIVATE_DEPS nlohmann_json::nlohmann_json opencv_imgproc
  opencv_imgcodecs opencv_videoio opencv_video opencv_objdetect dlib::dlib)
target_include_directories(fapkit_analysis PUBLIC ${OpenCV_INCLUDE_DIRS})
