#include "media.h"

#include "fapkit/base/error.h"
#include "fapkit/base/plugin.h"
#include "fapkit/pipeline/fap_files.h"

namespace fapkit::cli {
namespace {

// The pipeline's libraries sit together (build tree: pipeline/; installed: lib/), so each
// is looked for beside libfapkit_pipeline, which the binary links.
const void* beside_pipeline() { return reinterpret_cast<const void*>(&pipeline::run_info); }

}  // namespace

const pipeline::MediaVerbs& media_verbs() {
  using Entry = const pipeline::MediaVerbs* (*)();
  static const pipeline::MediaVerbs* const verbs = [] {
    const auto entry = reinterpret_cast<Entry>(
        plugin_symbol("libfapkit_pipeline_media.so", "fapkit_media_verbs", beside_pipeline()));
    const pipeline::MediaVerbs* v = entry();
    if (v->version != pipeline::kMediaVerbsVersion)
      throw Failure("libfapkit_pipeline_media.so is of another fapkit build");
    return v;
  }();
  return *verbs;
}

pipeline::PlayVerb play_verb() {
  using Entry = pipeline::PlayVerb (*)();
  static const pipeline::PlayVerb verb = reinterpret_cast<Entry>(
      plugin_symbol("libfapkit_pipeline_play.so", "fapkit_play_verb", beside_pipeline()))();
  return verb;
}

}  // namespace fapkit::cli
