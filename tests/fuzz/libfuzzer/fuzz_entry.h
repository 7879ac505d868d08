// One fuzz target = one reader entry point and its oracle (tests/fuzz/libfuzzer/, doc/testing.md).
//
// The same target file builds two ways:
//  - with DSPILE_LIBFUZZER defined (clang, -fsanitize=fuzzer): DSPILE_FUZZ_TARGET(name) is libFuzzer's
//    LLVMFuzzerTestOneInput, one executable per target (fuzz_<name>);
//  - without it (any compiler, the normal build): the target registers itself by name, and fuzz_replay runs
//    every committed corpus and regression file through it, so a crash libFuzzer found stays a CTest case.
// The oracle is the one of test_fuzz_readers.cpp: the reader accepts (and the result is consistent) or throws its
// own error type with a message. Anything else aborts: an inconsistency through fail(), another exception by
// leaving the function (std::terminate), a memory error through the sanitizers.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include <unistd.h>

namespace dspile_fuzz {

using Entry = int (*)(const std::uint8_t *, std::size_t);

inline std::map<std::string, Entry> &targets() {
  static std::map<std::string, Entry> t;
  return t;
}
inline bool register_target(const char *name, Entry e) {
  targets()[name] = e;
  return true;
}

// An accepted input whose result is not usable: a finding, as a crash is.
[[noreturn]] inline void fail(const char *target, const std::string &why) {
  std::fprintf(stderr, "fuzz %s: inconsistent result: %s\n", target, why.c_str());
  std::abort();
}
// A rejection must say why.
inline void expect_message(const char *target, const char *what) {
  if (!what || !*what) fail(target, "rejected without a message");
}

// A per-process scratch file for the readers that take a path (quad mesh, closure set-up and data).
inline std::string scratch_path(const char *target, const char *ext) {
  const char *tmp = std::getenv("TMPDIR");
  return std::string(tmp && *tmp ? tmp : "/tmp") + "/dspile_fuzz_" + target + "_" + std::to_string(::getpid()) + ext;
}

}  // namespace dspile_fuzz

#ifdef DSPILE_LIBFUZZER
#define DSPILE_FUZZ_TARGET(name) extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
#else
#define DSPILE_FUZZ_TARGET(name)                                                                            \
  static int fuzz_one_##name(const std::uint8_t *, std::size_t);                                            \
  [[maybe_unused]] static const bool registered_##name = dspile_fuzz::register_target(#name, fuzz_one_##name); \
  static int fuzz_one_##name(const std::uint8_t *data, std::size_t size)
#endif
