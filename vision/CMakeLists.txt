# fapkit::vision — everything that looks at pixels: plots, fitting a photo, KLT and
# model-based tracking, the synthetic persons' rendering, dlib's 68 landmarks.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio video objdetect)
find_package(dlib REQUIRED)
fapkit_module(vision SOURCES
  src/fit.cpp src/track.cpp src/frame_source.cpp src/plot.cpp src/track_model.cpp src/track_model_lips.cpp src/synth.cpp src/landmarks.cpp
  DEPS fapkit::analysis fapkit::player opencv_core PRIVATE_DEPS nlohmann_json::nlohmann_json opencv_imgproc
  opencv_imgcodecs opencv_videoio opencv_video opencv_objdetect dlib::dlib)
target_include_directories(fapkit_vision PUBLIC ${OpenCV_INCLUDE_DIRS})
