#include "core/util/files.h"
#include "core/util/error.h"
#include "core/util/install_dirs.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace lcnp {

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", std::string("cannot open file: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void writeFileAtomic(const std::string& path, const std::string& contents) {
  std::random_device rd;
  std::string tmp = path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(rd() % 100000);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": write failed: " + std::strerror(errno));
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    int e = errno;
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot replace: " + std::strerror(e));
  }
}

std::string assetDir() {
  if (const char* env = std::getenv("LCNP_ASSETS"); env && *env) return env;
  // An installed copy (<prefix>/share/lcnp/assets beside the binary's bin/) wins over the source tree,
  // so it works wherever the source tree went.
  if (const std::string installed = installedDataDir(); !installed.empty()) return installed + "/assets";
#ifdef LCNP_ASSET_DIR
  return LCNP_ASSET_DIR;
#else
  return "assets";
#endif
}

} // namespace lcnp
