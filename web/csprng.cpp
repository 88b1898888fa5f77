#include "web/csprng.h"

#include <sys/random.h>

#include <cerrno>
#include <cstdio>
#include <stdexcept>
#include <vector>

namespace lcnp::web {

namespace {

bool fromGetrandom(unsigned char* p, size_t n) {
  size_t got = 0;
  while (got < n) {
    const ssize_t r = ::getrandom(p + got, n - got, 0);
    if (r < 0) {
      if (errno == EINTR) continue;
      return false;  // ENOSYS (an old kernel): try the device
    }
    got += size_t(r);
  }
  return true;
}

bool fromUrandom(unsigned char* p, size_t n) {
  std::FILE* f = std::fopen("/dev/urandom", "rb");
  if (!f) return false;
  const size_t got = std::fread(p, 1, n, f);
  std::fclose(f);
  return got == n;
}

} // namespace

std::string randomHex(size_t bytes) {
  std::vector<unsigned char> b(bytes);
  if (!fromGetrandom(b.data(), bytes) && !fromUrandom(b.data(), bytes))
    throw std::runtime_error("no randomness from the kernel (getrandom and /dev/urandom failed)");
  static const char* hex = "0123456789abcdef";
  std::string s;
  s.reserve(2 * bytes);
  for (unsigned char c : b) {
    s += hex[c >> 4];
    s += hex[c & 15];
  }
  return s;
}

} // namespace lcnp::web
