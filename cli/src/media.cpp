#include "media.h"

#include <dlfcn.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "fapkit/fap/error.h"

namespace fs = std::filesystem;

namespace fapkit::cli {
namespace {

constexpr const char* kLibrary = "libfapkit_pipeline_media.so";

// Where the library is: $FAPKIT_MEDIA_LIBRARY; beside the binary's libraries once
// installed (<prefix>/bin/fapkit → <prefix>/lib*/); in the build tree.
std::vector<std::string> candidates() {
  std::vector<std::string> out;
  if (const char* env = std::getenv("FAPKIT_MEDIA_LIBRARY")) out.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    out.push_back((exe.parent_path().parent_path() / FAPKIT_INSTALL_LIBDIR / kLibrary).string());
    out.push_back((exe.parent_path() / kLibrary).string());
  }
  out.emplace_back(FAPKIT_BUILD_MEDIA_LIBRARY);
  return out;
}

const pipeline::MediaVerbs* open_media() {
  std::string tried;
  for (const std::string& path : candidates()) {
    if (!fs::exists(path)) {
      tried += "\n  " + path + ": not there";
      continue;
    }
    void* library = ::dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL);
    if (!library) {
      tried += "\n  " + path + ": " + ::dlerror();
      continue;
    }
    using Entry = const pipeline::MediaVerbs* (*)();
    const auto entry = reinterpret_cast<Entry>(::dlsym(library, "fapkit_media_verbs"));
    const pipeline::MediaVerbs* verbs = entry ? entry() : nullptr;
    if (verbs && verbs->version == pipeline::kMediaVerbsVersion) return verbs;
    tried += "\n  " + path + ": not this build's media library";
  }
  throw Failure("cannot open the image and video library (" + std::string(kLibrary) +
                "); looked for:" + tried);
}

}  // namespace

const pipeline::MediaVerbs& media_verbs() {
  static const pipeline::MediaVerbs* const verbs = open_media();
  return *verbs;
}

}  // namespace fapkit::cli
