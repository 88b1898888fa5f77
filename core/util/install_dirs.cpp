#include "core/util/install_dirs.h"

#include <dlfcn.h>

#include <cstring>
#include <filesystem>

namespace lcnp {

namespace fs = std::filesystem;

namespace {

// The folder of the binary that holds this code: the shared object when it is one (the Python
// module, loaded into python3: the executable's folder says nothing about us then), else the
// running executable. For the main program dladdr gives argv[0], which may lack a folder, so the
// executable's own link is used there.
fs::path binaryDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&installedDataDir), &info) && info.dli_fname &&
      std::strchr(info.dli_fname, '/') && std::strstr(info.dli_fname, ".so")) {
    std::error_code ec2;
    const fs::path so = fs::weakly_canonical(fs::absolute(info.dli_fname, ec2), ec2);
    if (!ec2 && so != exe && fs::is_regular_file(so, ec2)) return so.parent_path();
  }
  return ec ? fs::path() : exe.parent_path();
}

fs::path findDataDir() {
  std::error_code ec;
  fs::path up = binaryDir();
  for (int level = 1; level <= 3 && !up.empty() && up.has_parent_path() && up != up.root_path(); ++level) {
    up = up.parent_path();
    if (fs::is_directory(up / "share" / "lcnp" / "assets", ec)) return up / "share" / "lcnp";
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
