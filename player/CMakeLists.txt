# fapkit::player — headless OSMesa rendering, frame sinks (PNG folders, video), playback.
# OpenCV here is image I/O and video only (imgcodecs, videoio): the video sink has to be
# OpenCV's FFmpeg backend; the vision algorithms stay in analysis/.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(glm REQUIRED)
fapkit_module(player SOURCES src/renderer.cpp src/sinks.cpp src/play.cpp
  DEPS fapkit::face opencv_core PRIVATE_DEPS PkgConfig::OSMESA glm::glm opencv_imgproc opencv_imgcodecs
  opencv_videoio Threads::Threads)
target_include_directories(fapkit_player PUBLIC ${OpenCV_INCLUDE_DIRS})
