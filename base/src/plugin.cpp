#include "fapkit/base/plugin.h"

#include <dlfcn.h>

#include <filesystem>
#include <vector>

#include "fapkit/base/error.h"

namespace fs = std::filesystem;

namespace fapkit {

void* plugin_symbol(const std::string& file_name, const char* symbol, const void* beside) {
  std::vector<std::string> candidates;
  Dl_info info{};
  if (::dladdr(beside, &info) && info.dli_fname)
    candidates.push_back((fs::path(info.dli_fname).parent_path() / file_name).string());
  candidates.push_back(file_name);  // the loader's search path (RUNPATH, LD_LIBRARY_PATH, …)
  std::string tried;
  for (const std::string& path : candidates) {
    void* library = ::dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL);
    if (!library) {
      const char* why = ::dlerror();
      tried += "\n  " + path + ": " + (why ? why : "cannot open");
      continue;
    }
    if (void* entry = ::dlsym(library, symbol)) return entry;
    tried += "\n  " + path + ": has no " + symbol;
  }
  throw Failure("cannot open " + file_name + "; looked for:" + tried);
}

}  // namespace fapkit
