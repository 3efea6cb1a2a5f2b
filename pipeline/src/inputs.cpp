#include "fapkit/pipeline/inputs.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>

#include "fapkit/base/error.h"

namespace fs = std::filesystem;

namespace fapkit::pipeline {

std::vector<std::string> expand_inputs(const std::vector<std::string>& args,
                                       const std::vector<std::string>& extensions) {
  std::vector<std::string> out;
  for (const std::string& a : args) {
    std::error_code ec;
    if (!fs::is_directory(a, ec)) {
      out.push_back(a);
      continue;
    }
    std::vector<std::string> inside;
    for (const auto& e : fs::directory_iterator(a, ec)) {
      std::string ext = e.path().extension().string();  // SMILE.FAP is a .fap too
      std::transform(ext.begin(), ext.end(), ext.begin(),
                     [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (e.is_regular_file() &&
          std::find(extensions.begin(), extensions.end(), ext) != extensions.end())
        inside.push_back(e.path().string());
    }
    if (inside.empty()) {
      std::string names;
      for (std::size_t i = 0; i < extensions.size(); ++i)
        names += (i == 0 ? "" : i + 1 == extensions.size() ? " or " : ", ") + extensions[i];
      throw Error("the folder holds no " + names + " file", a);
    }
    std::sort(inside.begin(), inside.end());
    out.insert(out.end(), inside.begin(), inside.end());
  }
  return out;
}

std::vector<std::string> outputs_in(const std::string& dir, const std::vector<std::string>& inputs,
                                    const std::string& extension) {
  std::vector<std::string> outputs;
  std::map<std::string, std::string> taken;  // output → the input that writes it
  for (const std::string& in : inputs) {
    outputs.push_back((fs::path(dir) / (fs::path(in).stem().string() + "." + extension)).string());
    if (const auto [it, fresh] = taken.emplace(outputs.back(), in); !fresh)
      throw Error("'" + it->second + "' and '" + in + "' would both write " + outputs.back() +
                  ": give inputs with different names");
    refuse_overwriting(outputs.back(), inputs);
  }
  return outputs;
}

void refuse_overwriting(const std::string& output, const std::vector<std::string>& inputs,
                        const std::string& what) {
  std::error_code ec;
  const fs::path out = fs::weakly_canonical(output, ec);
  for (const std::string& in : inputs) {
    std::error_code e2;
    if (ec || out != fs::weakly_canonical(in, e2) || e2) continue;
    throw Error(what + " would overwrite " + in, output);
  }
}

std::string fitted_photo(const FittedFace& face, const std::string& face_file,
                         std::vector<std::string>& notes) {
  if (face.image.empty()) return "";
  std::error_code ec;
  if (fs::is_regular_file(face.image, ec)) return face.image;
  notes.push_back(face_file + ": its photo " + face.image +
                  " is not there: drawn without it (--texture PHOTO gives one)");
  return "";
}

}  // namespace fapkit::pipeline
