#pragma once
// File helpers: whole-file reads and saves that never leave a half-written file behind.
#include <string>

namespace lcnp {

/// Reads a whole file; throws InputError(path, "", reason) when it cannot.
std::string readFile(const std::string& path);

/// Writes to PATH.tmp-XXXX in the same folder, flushes, then renames over PATH (atomic on POSIX).
/// Throws std::runtime_error with the reason on failure; PATH is untouched then.
void writeFileAtomic(const std::string& path, const std::string& contents);

/// The assets/ folder: $LCNP_ASSETS if set, else an installed copy's <prefix>/share/lcnp/assets
/// (installedDataDir), else the source tree's assets/ compiled in.
std::string assetDir();

} // namespace lcnp
