# fapkit::fap — the MPEG-4 standard: FAP/FDP tables, FAPU, the human range of each FAP,
# streams, the .fap codec, validation and summaries. Depends on fapkit::base only.
fapkit_module(fap SOURCES
  src/tables.cpp src/human_range.cpp src/fapu.cpp src/stream.cpp
  src/fap_reader.cpp src/fap_writer.cpp src/ops.cpp src/validate.cpp src/summary.cpp
  DEPS fapkit::base)
