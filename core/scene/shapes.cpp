// The shape library (assets/shapes/<id>.json) and the environment library (assets/environments/).
#include "core/scene/json_read.h"
#include "core/scene/scene_io.h"
#include "core/scene/shape_files.h"
#include "core/util/files.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace lcnp {

namespace fs = std::filesystem;
using nlohmann::json;
using jsonread::child;

static std::vector<std::string> jsonStems(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && e.path().extension() == ".json") out.push_back(e.path().stem().string());
  std::sort(out.begin(), out.end());
  return out;
}

static bool validLibraryId(const std::string& id) {
  if (id.empty() || id[0] == '.') return false;
  for (char c : id)
    if (!(std::isalnum((unsigned char)c) || c == '-' || c == '_' || c == '.')) return false;
  return true;
}

std::string shapeFilePath(const std::string& id) { return assetDir() + "/shapes/" + id + ".json"; }

bool shapeExists(const std::string& id) {
  std::error_code ec;
  return validLibraryId(id) && fs::is_regular_file(shapeFilePath(id), ec);
}

static size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string unknownShapeReason(const std::string& id) {
  std::vector<std::string> ids = listShapes();
  // The nearest names first, so a typo shows its fix.
  std::stable_sort(ids.begin(), ids.end(),
                   [&](const std::string& a, const std::string& b) { return editDistance(id, a) < editDistance(id, b); });
  std::string some;
  for (size_t i = 0; i < ids.size() && i < 6; ++i) some += (i ? ", " : "") + ids[i];
  return "unknown shape id \"" + id + "\" (no " + shapeFilePath(id) + "; nearest library shapes: " +
         (some.empty() ? "none" : some) + "; " + std::to_string(ids.size()) + " in all)";
}

ShapeFile readShapeFile(const std::string& path, const std::string& expectedId) {
  jsonread::Reader r{path};
  json j = jsonread::parseFile(path);
  r.object(j, "", {"id", "polygon", "description", "tags"}, true);
  ShapeFile s;
  s.id = r.id(r.require(j, "", "id"), "/id");
  if (!expectedId.empty() && s.id != expectedId)
    r.fail("/id", "the id \"" + s.id + "\" does not match the file name (\"" + expectedId + "\")");
  if (const json* d = r.optional(j, "description")) s.description = r.string(*d, "/description");
  if (const json* t = r.optional(j, "tags")) {
    r.array(*t, "/tags");
    for (size_t i = 0; i < t->size(); ++i) s.tags.push_back(r.string((*t)[i], child("/tags", i)));
  }
  s.polygon = polygonFromJson(r.require(j, "", "polygon"), path, "/polygon");
  return s;
}

Polygon loadShape(const std::string& id) {
  if (!shapeExists(id)) throw InputError("", "", unknownShapeReason(id));
  return centredOnCentroid(readShapeFile(shapeFilePath(id), id).polygon);
}

std::vector<std::string> shapeTags(const std::string& id) {
  if (!shapeExists(id)) throw InputError("", "", unknownShapeReason(id));
  return readShapeFile(shapeFilePath(id), id).tags;
}

std::vector<std::string> listShapes() { return jsonStems(assetDir() + "/shapes"); }
std::vector<std::string> listEnvironments() { return jsonStems(assetDir() + "/environments"); }

std::string resolveScenePath(const std::string& arg) {
  std::error_code ec;
  if (fs::is_regular_file(arg, ec)) return arg;
  if (arg.find('/') == std::string::npos && validLibraryId(arg)) {
    std::string name = arg;
    if (name.size() > 5 && name.compare(name.size() - 5, 5, ".json") == 0) name.resize(name.size() - 5);
    std::string lib = assetDir() + "/environments/" + name + ".json";
    if (fs::is_regular_file(lib, ec)) return lib;
  }
  throw InputError(arg, "", unknownSceneReason(arg));
}

std::string unknownSceneReason(const std::string& arg) {
  // compared without case, "_" as "-" and a ".json" ending, so `peg_in_hole` finds `peg-in-hole`
  auto norm = [](std::string s) {
    if (s.size() > 5 && s.compare(s.size() - 5, 5, ".json") == 0) s.resize(s.size() - 5);
    for (char& c : s) c = c == '_' || c == ' ' ? '-' : char(std::tolower((unsigned char)c));
    return s;
  };
  const std::vector<std::string> envs = listEnvironments(), cars = jsonStems(assetDir() + "/car");
  const std::string want = norm(fs::path(arg).filename().string());
  std::string best;
  size_t best_d = std::max<size_t>(2, want.size() / 3) + 1;
  for (const auto* list : {&envs, &cars})
    for (const std::string& n : *list)
      if (size_t d = editDistance(want, norm(n)); d < best_d) best_d = d, best = n;
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& e : v) s += (s.empty() ? "" : ", ") + e;
    return s.empty() ? std::string("none") : s;
  };
  return "no such scene file, and not a library scene" + (best.empty() ? std::string() : "; did you mean '" + best + "'?") +
         " (pushing scenes: " + join(envs) + "; car scenes: " + join(cars) + ")";
}

} // namespace lcnp
