#pragma once
// Unguessable values from the kernel's CSPRNG (getrandom, else /dev/urandom): session ids and the
// server's token are capabilities, so they must not come from a seeded PRNG.
#include <cstddef>
#include <string>

namespace lcnp::web {

/// `bytes` random bytes as 2·bytes lower-case hex digits. Throws std::runtime_error when the kernel
/// gives no randomness (never falls back to a weaker source).
std::string randomHex(size_t bytes);

} // namespace lcnp::web
