#include "spec/spec_document.h"

#include <filesystem>

#include "spec/json_reader.h"
#include "spec/study_spec.h"

namespace halfcar {

namespace {

void MakeAbsolute(nlohmann::json& name, const std::string& base_dir) {
  // Wrong types are left for the readers, whose messages name them.
  if (!name.is_string() || name.get<std::string>().empty()) return;
  const std::string resolved = ResolveSpecPath(name.get<std::string>(), base_dir);
  name = std::filesystem::absolute(resolved).lexically_normal().string();
}

}  // namespace

nlohmann::json ResolveFileReferences(const nlohmann::json& document, const std::string& base_dir) {
  nlohmann::json out = document;
  if (!out.is_object()) return out;
  if (out.contains("base")) {
    ObjectReader root(document, "");
    const nlohmann::json design = MergeDesignBlocks(root, base_dir);
    out.erase("base");
    for (auto it = design.begin(); it != design.end(); ++it) out[it.key()] = it.value();
  }
  if (out.contains("vehicle") && out["vehicle"].is_object()) {
    nlohmann::json& vehicle = out["vehicle"];
    for (const char* axle : {"front", "rear"}) {
      if (!vehicle.contains(axle)) continue;
      nlohmann::json& a = vehicle[axle];
      if (a.is_object() && a.contains("from_fit")) MakeAbsolute(a["from_fit"], base_dir);
    }
  }
  if (out.contains("loops") && out["loops"].is_array()) {
    for (auto& loop : out["loops"]) {
      if (loop.is_object() && loop.contains("file")) MakeAbsolute(loop["file"], base_dir);
    }
  }
  return out;
}

nlohmann::json LoadSpecDocument(const std::string& file) {
  return ResolveFileReferences(ReadJsonFile(file),
                               std::filesystem::path(file).parent_path().string());
}

}  // namespace halfcar
