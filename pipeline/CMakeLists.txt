# fapkit::pipeline — one call per verb: run_<verb>(const <Verb>Options&, const Progress&)
# → <Verb>Summary, the options and summaries documented in include/fapkit/pipeline/. The CLI
# maps flags onto the options and prints the summary; tests call the functions directly.
# This library holds the verbs that load no image or video library: FAP files, models,
# encode/apply/clone, import, glTF export. The others are two libraries of their own, in
# their own folders, opened by the fapkit binary only for their verbs: pipeline_play/ (play)
# and pipeline_media/ (fit, track, synth, analyze, demo, landmarks, resynth). Their options,
# summaries and entry points (media.h) are declared here, the interface the binary is
# built against.
fapkit_module(pipeline SOURCES
  src/options.cpp src/inputs.cpp src/fap_files.cpp src/model.cpp src/encode.cpp src/export.cpp
  src/import.cpp
  DEPS fapkit::analysis fapkit::converters)
