#include "core/util/error.h"

namespace lcnp {

std::string formatInputError(const std::string& file, const std::string& path, const std::string& reason) {
  std::string s;
  if (!file.empty()) s += file + ": ";
  if (!path.empty()) s += "at " + path + ": ";
  s += reason;
  return s;
}

InputError::InputError(std::string file_, std::string path_, std::string reason_)
    : std::runtime_error(formatInputError(file_, path_, reason_)),
      file(std::move(file_)), json_path(std::move(path_)), reason(std::move(reason_)) {}

} // namespace lcnp
