#pragma once
// Where an installed copy keeps its data, found from the binary's own location, so an installed
// `lcnp`, `lcnp-studio` or Python module works with no source tree and no environment variable.
#include <string>

namespace lcnp {

/// <prefix>/share/lcnp when this binary (the executable, or the shared object holding this code, e.g.
/// the Python module) sits in an installed layout: the nearest share/lcnp/assets at most three folders
/// above it (bin/ is one up, lib/python3/dist-packages/ three). "" in a build tree.
std::string installedDataDir();

/// The browser client's files of an installed copy (<prefix>/share/lcnp/web), "" in a build tree.
std::string installedWebDir();

} // namespace lcnp
