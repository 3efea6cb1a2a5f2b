# fapkit::base — what every library uses and none of it MPEG-4: errors that name the file
# and line, printable messages, file I/O (regular files, atomic writes), the resource
# limits, parallel_for, libraries opened on demand (plugin.h), progress callbacks, text
# helpers. Depends on the standard library only (and libdl).
fapkit_module(base SOURCES src/error.cpp src/file_io.cpp src/image_header.cpp src/limits.cpp src/output_plan.cpp src/plugin.cpp src/text.cpp)
target_link_libraries(fapkit_base PRIVATE ${CMAKE_DL_LIBS})
