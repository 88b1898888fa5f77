#pragma once
// Internal to the scene module: the shape-file reader used by loadShape and the scene loader.
#include "core/geom/polygon.h"

#include <string>
#include <vector>

namespace lcnp {

struct ShapeFile {
  std::string id, description;
  std::vector<std::string> tags;
  Polygon polygon;  // as in the file (normalized orientation, not re-centred)
};

std::string shapeFilePath(const std::string& id);
bool shapeExists(const std::string& id);
/// "unknown shape id ..." with a few library ids, for messages.
std::string unknownShapeReason(const std::string& id);
/// Reads and validates a shape file; errors name that file. `expectedId` (the file stem) must match its "id".
ShapeFile readShapeFile(const std::string& path, const std::string& expectedId);

} // namespace lcnp
