// The project's one hash: 64-bit FNV-1a (Fowler, Noll, Vo; offset basis and prime from the published FNV
// parameters). It keys things that must change when their content changes, not secrets:
//   - closure/: the run cache key over a model run's inputs (closure/src/content_hash.h);
//   - coupling/: the mesh fingerprint both sides of the handshake compare (coupling/shell_mesh.h);
//   - tests/fuzz/: the seed of a case's mutations, from its name or text.
// Header-only, no dependency: every room of the project can include it.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

namespace dspile {

constexpr std::uint64_t kFnvOffsetBasis = 1469598103934665603ULL;  // 64-bit FNV-1a offset basis
constexpr std::uint64_t kFnvPrime = 1099511628211ULL;               // 64-bit FNV prime

// `h` continued over n bytes; start a new hash from kFnvOffsetBasis.
inline std::uint64_t fnv1a_64(const void *bytes, std::size_t n, std::uint64_t h = kFnvOffsetBasis) {
  const unsigned char *p = static_cast<const unsigned char *>(bytes);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= kFnvPrime;
  }
  return h;
}

inline std::uint64_t fnv1a_64(const std::string &s, std::uint64_t h = kFnvOffsetBasis) {
  return fnv1a_64(s.data(), s.size(), h);
}

// A running hash fed value by value (their bytes as they lie in memory: the same build on both sides).
class Fnv1a {
 public:
  void bytes(const void *p, std::size_t n) { h_ = fnv1a_64(p, n, h_); }
  template <typename T>
  void value(const T &v) { bytes(&v, sizeof v); }
  std::uint64_t digest() const { return h_; }

 private:
  std::uint64_t h_ = kFnvOffsetBasis;
};

}  // namespace dspile
