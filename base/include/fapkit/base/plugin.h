// fapkit's libraries that are opened only when needed (the image and video verbs, the
// video sink): found beside the fapkit library that asks for them, wherever it is — the
// build tree or an installed lib/ folder.
#pragma once

#include <string>

namespace fapkit {

// The entry point `symbol` of the shared library `file_name`, looked for in the folder of
// the loaded library (or program) that holds `beside` — the address of one of its own
// functions — then on the loader's search path; opened once (RTLD_NOW | RTLD_GLOBAL) and
// kept. Throws fapkit::Failure saying where it looked and why each failed.
void* plugin_symbol(const std::string& file_name, const char* symbol, const void* beside);

}  // namespace fapkit
