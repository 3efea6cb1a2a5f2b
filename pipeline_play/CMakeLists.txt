# fapkit::pipeline_play — the play verb (fapkit/pipeline/play.h): OSMesa and ISA-L (PNG)
# through player; videoio only for a video output, opened by the player.
fapkit_module(pipeline_play SOURCES src/play.cpp src/play_plugin.cpp
  DEPS fapkit::pipeline fapkit::player)
