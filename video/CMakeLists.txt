# fapkit::video — the video sink (OpenCV's FFmpeg backend), opened by make_video_sink
# (fapkit/player/sinks.h) when a video is written, so that nothing else loads videoio.
find_package(OpenCV REQUIRED COMPONENTS videoio)
fapkit_module(video SOURCES src/video_sink.cpp DEPS fapkit::player PRIVATE_DEPS opencv_videoio)
