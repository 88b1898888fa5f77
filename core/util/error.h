#pragma once
// Errors that reach the user: bad input names the file, the JSON path and the reason.
#include <stdexcept>
#include <string>

namespace lcnp {

/// Bad user input (file, JSON, flags). The CLI prints what() and exits with code 2.
struct InputError : std::runtime_error {
  std::string file;      // may be empty
  std::string json_path; // JSON pointer such as /objects/2/polygon/outer; may be empty
  std::string reason;
  InputError(std::string file_, std::string path_, std::string reason_);
};

/// Formats "file: at /json/path: reason" leaving out the empty parts.
std::string formatInputError(const std::string& file, const std::string& path, const std::string& reason);

} // namespace lcnp
