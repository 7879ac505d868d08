// A coupling::Message as a flat byte string, for the libFuzzer target of the message decoder and its seeds.
//   int64 type, int64 step, double value, uint32 n_ints, uint32 n_reals, n_ints int64, n_reals double, text (rest)
// Native byte order (the fuzz corpus is written and read on the same machine kind). A short input is padded with
// zeros and counts are cut to what the input holds, so that every byte string is some message: libFuzzer's
// mutations then reach the decoder instead of a framing check.
#pragma once
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>

#include "message.h"

namespace dspile_fuzz {

inline std::string message_to_bytes(const dspile::coupling::Message &m) {
  std::string b;
  const auto put = [&b](const void *p, std::size_t n) { b.append(static_cast<const char *>(p), n); };
  const std::int64_t type = static_cast<std::int64_t>(m.type);
  const std::uint32_t ni = (std::uint32_t)m.ints.size(), nr = (std::uint32_t)m.reals.size();
  put(&type, 8);
  put(&m.step, 8);
  put(&m.value, 8);
  put(&ni, 4);
  put(&nr, 4);
  put(m.ints.data(), 8 * m.ints.size());
  put(m.reals.data(), 8 * m.reals.size());
  b += m.text;
  return b;
}

inline dspile::coupling::Message message_from_bytes(const std::uint8_t *data, std::size_t size) {
  std::size_t at = 0;
  const auto get = [&](void *p, std::size_t n) {
    std::memset(p, 0, n);
    const std::size_t k = std::min(n, size - at);
    std::memcpy(p, data + at, k);
    at += k;
  };
  dspile::coupling::Message m;
  std::int64_t type;
  std::uint32_t ni, nr;
  get(&type, 8);
  m.type = static_cast<dspile::coupling::MessageType>(type);
  get(&m.step, 8);
  get(&m.value, 8);
  get(&ni, 4);
  get(&nr, 4);
  m.ints.resize(std::min<std::size_t>(ni, (size - at) / 8));
  for (auto &v : m.ints) get(&v, 8);
  m.reals.resize(std::min<std::size_t>(nr, (size - at) / 8));
  for (auto &v : m.reals) get(&v, 8);
  m.text.assign(reinterpret_cast<const char *>(data) + at, size - at);
  return m;
}

}  // namespace dspile_fuzz
