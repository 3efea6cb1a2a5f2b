# fapkit::player — headless OSMesa rendering, frame sinks (PNG folders, video), playback.
# Images through stb_image and ISA-L (image_io.h: PNG written by fapkit, deflated by igzip), not OpenCV's imgcodecs; the video sink
# (OpenCV's FFmpeg backend, videoio) is its own library, fapkit::video (video/), opened on demand.
# OpenCV's core and imgproc hold the frames and draw the contact sheets.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio photo)
find_package(glm REQUIRED)
find_library(ISAL_LIBRARY isal REQUIRED)  # Debian libisal-dev
fapkit_module(player SOURCES src/renderer.cpp src/renderer_gl.cpp src/sinks.cpp src/play.cpp src/image_io.cpp
  src/face_judge.cpp
  DEPS fapkit::face opencv_core PRIVATE_DEPS PkgConfig::OSMESA glm::glm opencv_imgproc opencv_photo ${ISAL_LIBRARY}
  Threads::Threads nlohmann_json::nlohmann_json)
# face_judge.cpp runs the source tree's scripts/judge/face-judge.cjs (FAPKIT_FACE_JUDGE overrides).
target_compile_definitions(fapkit_player PRIVATE FAPKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(fapkit_player PUBLIC ${OpenCV_INCLUDE_DIRS})
