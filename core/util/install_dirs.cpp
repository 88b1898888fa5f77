#include "core/util/install_dirs.h"

#include <dlfcn.h>

#include <filesystem>
#include <vector>

namespace lcnp {

namespace fs = std::filesystem;

namespace {

// The folders of the running executable and of the image that holds this function (they differ when
// the code is in a shared object, as in the Python module).
std::vector<fs::path> binaryDirs() {
  std::vector<fs::path> dirs;
  std::error_code ec;
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&installedDataDir), &info) && info.dli_fname && *info.dli_fname) {
    fs::path p = fs::weakly_canonical(fs::absolute(info.dli_fname, ec), ec);
    if (!ec) dirs.push_back(p.parent_path());
  }
  fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back(self.parent_path());
  return dirs;
}

fs::path findDataDir() {
  std::error_code ec;
  for (const fs::path& d : binaryDirs()) {
    fs::path up = d;
    for (int level = 1; level <= 3 && up.has_parent_path() && up != up.root_path(); ++level) {
      up = up.parent_path();
      if (fs::is_directory(up / "share" / "lcnp" / "assets", ec)) return up / "share" / "lcnp";
    }
  }
  return {};
}

} // namespace

std::string installedDataDir() {
  static const std::string dir = findDataDir().string();  // the binary does not move while it runs
  return dir;
}

std::string installedWebDir() {
  const std::string d = installedDataDir();
  std::error_code ec;
  if (d.empty() || !fs::is_regular_file(fs::path(d) / "web" / "index.html", ec)) return "";
  return d + "/web";
}

} // namespace lcnp
