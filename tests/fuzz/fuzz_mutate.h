// A small deterministic mutation fuzzer for dspile's text and message readers (tests/fuzz/, doc/testing.md).
//
// Mutator: a case is a valid seed input (from the repository) with 1..4 random mutations: a word deleted,
// duplicated, swapped with another, replaced by a special value (nan, inf, -0, 1e400, huge integers, an empty
// string, non-UTF-8 bytes, a NUL, a very long token) or by a word of another seed; a line deleted, duplicated or
// swapped; the text truncated at a random byte; random bytes inserted; a byte flipped. Every case is drawn from
// its own generator, seeded with (run seed, target name, case number), so a failure is reproduced by its case
// number alone.
//
// Oracle (independent of the reader's own judgement): the reader either accepts the input or rejects it with
// its own error type carrying a non-empty message. Any other exception, a crash (the signal handler prints the
// target and case), or a case that takes longer than the limit fails the test; the failing input is written to
// fuzz_failure_<target>_<case>.txt in the working folder.
//
// Environment: DSPILE_FUZZ_SEED (run seed, default 1), DSPILE_FUZZ_CASES (cases per target, default per target),
// DSPILE_FUZZ_CASE (run only this case number: to reproduce a failure).
#pragma once
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

#include <dspile/fnv1a.h>  // the project's one hash

namespace fuzz {

struct Rng {
  std::uint64_t s;
  explicit Rng(std::uint64_t seed) : s(seed) {}
  std::uint64_t next() {  // splitmix64
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return n ? static_cast<std::size_t>(next() % n) : 0; }
  bool chance(int percent) { return below(100) < static_cast<std::size_t>(percent); }
};

inline std::uint64_t hash(const std::string &s) { return dspile::fnv1a_64(s); }

inline long env_long(const char *name, long def) {
  const char *v = std::getenv(name);
  return v && *v ? std::strtol(v, nullptr, 10) : def;
}

// Values nobody thought of, for a number or a word.
inline const std::vector<std::string> &special_values() {
  static const std::vector<std::string> v = {
      "nan", "NaN", "-nan", "inf", "-inf", "infinity", "-0", "0", "-1", "1e400", "-1e400", "1e308", "1e-320",
      "4.9e-324", "2147483647", "2147483648", "-2147483649", "4294967297", "9223372036854775807",
      "9223372036854775808", "-9223372036854775809", "99999999999999999999999", "1e18", "1e10", "0x1p3", "0x10",
      "1.", ".", "-", "+", "e5", "1e", "1,5", "", "\"\"", "''", "\xff\xfe", "\xc3\x28", "\x80", "a\tb", "\r", "#",
      "=", "[", "]", ",", ";", "${X}", "${", "/", "..", std::string("a\0b", 3)};
  return v;
}

inline std::string long_token(Rng &r) {
  static const char *unit[] = {"a", "9", "1.", "-", " ", "[", "e"};
  const std::size_t n = std::size_t(1) << (10 + r.below(8));  // 1 k .. 128 k characters
  std::string s;
  const std::string u = unit[r.below(7)];
  while (s.size() < n) s += u;
  return s;
}

inline bool is_sep(char c) { return std::strchr(" \t\r\n,=[]:;", c) != nullptr && c != '\0'; }

// Pieces: alternating runs of separators and of word characters; the words are the odd or even ones.
struct Pieces {
  std::vector<std::string> p;
  std::vector<std::size_t> words;  // indices of word pieces
  explicit Pieces(const std::string &t) {
    std::size_t i = 0;
    while (i < t.size()) {
      const bool sep = is_sep(t[i]);
      std::size_t j = i;
      while (j < t.size() && is_sep(t[j]) == sep) ++j;
      if (!sep) words.push_back(p.size());
      p.push_back(t.substr(i, j - i));
      i = j;
    }
  }
  std::string join() const {
    std::string s;
    for (const auto &x : p) s += x;
    return s;
  }
};

inline std::vector<std::string> split_lines(const std::string &t) {
  std::vector<std::string> l;
  std::size_t a = 0;
  while (a <= t.size()) {
    std::size_t b = t.find('\n', a);
    if (b == std::string::npos) {
      if (a < t.size()) l.push_back(t.substr(a));
      break;
    }
    l.push_back(t.substr(a, b - a + 1));
    a = b + 1;
  }
  return l;
}

inline bool looks_numeric(const std::string &w) {
  return !w.empty() && (std::isdigit(static_cast<unsigned char>(w[0])) ||
                        ((w[0] == '-' || w[0] == '+' || w[0] == '.') && w.size() > 1));
}

// One mutation of text t; dict: words of all seeds (keywords, set names, numbers).
inline std::string mutate_once(const std::string &t, Rng &r, const std::vector<std::string> &dict) {
  const int kind = static_cast<int>(r.below(14));
  if (kind <= 6) {  // word level
    Pieces ps(t);
    if (ps.words.empty()) return t + special_values()[r.below(special_values().size())];
    // numbers more often: that is where the ranges are
    std::size_t w = ps.words[r.below(ps.words.size())];
    if (r.chance(50))
      for (int k = 0; k < 4 && !looks_numeric(ps.p[w]); ++k) w = ps.words[r.below(ps.words.size())];
    std::string &word = ps.p[w];
    switch (kind) {
      case 0: word.clear(); break;                                     // delete
      case 1: word += " " + word; break;                               // duplicate
      case 2: std::swap(word, ps.p[ps.words[r.below(ps.words.size())]]); break;  // swap
      case 3:
      case 4: word = special_values()[r.below(special_values().size())]; break;
      case 5: word = dict.empty() ? word : dict[r.below(dict.size())]; break;
      case 6:
        if (r.chance(70))
          word = long_token(r);
        else if (looks_numeric(word))
          word = r.chance(50) ? "-" + word : word + "e300";
        else
          word = word + word;
        break;
    }
    return ps.join();
  }
  if (kind <= 9) {  // line level
    auto lines = split_lines(t);
    if (lines.empty()) return t;
    const std::size_t a = r.below(lines.size()), b = r.below(lines.size());
    if (kind == 7) lines.erase(lines.begin() + a);
    else if (kind == 8) lines.insert(lines.begin() + b, lines[a]);
    else std::swap(lines[a], lines[b]);
    std::string s;
    for (const auto &l : lines) s += l;
    return s;
  }
  std::string s = t;
  if (kind == 10) return s.substr(0, r.below(s.size() + 1));  // truncation
  if (kind == 11) {                                             // random bytes
    std::string junk;
    for (std::size_t k = 0, n = 1 + r.below(8); k < n; ++k) junk += static_cast<char>(r.below(256));
    return s.insert(r.below(s.size() + 1), junk);
  }
  if (kind == 12 && !s.empty()) {  // flip a byte
    s[r.below(s.size())] ^= static_cast<char>(1u << r.below(8));
    return s;
  }
  // a word of another seed inserted as a new word
  return s.insert(r.below(s.size() + 1), " " + (dict.empty() ? std::string("x") : dict[r.below(dict.size())]) + " ");
}

inline std::string mutate(const std::string &seed, Rng &r, const std::vector<std::string> &dict) {
  std::string t = seed;
  for (std::size_t k = 0, n = 1 + r.below(4); k < n; ++k) t = mutate_once(t, r, dict);
  return t;
}

inline std::vector<std::string> dictionary(const std::vector<std::string> &seeds) {
  std::set<std::string> d;
  for (const auto &s : seeds) {
    Pieces ps(s);
    for (auto w : ps.words)
      if (ps.p[w].size() < 40) d.insert(ps.p[w]);
  }
  return {d.begin(), d.end()};
}

inline std::string read_file(const std::string &path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// What a reader did with a case: accepted it, or rejected it with its own error type (message kept).
struct Outcome {
  bool accepted;
  std::string message;
  std::string inconsistent;  // non-empty: accepted input that breaks an invariant (says which)
};
inline Outcome accepted() { return {true, "", ""}; }
inline Outcome rejected(const std::string &m) { return {false, m, ""}; }
inline Outcome inconsistent(const std::string &why) { return {true, "", why}; }

// For the crash report: the target and case being run.
inline char g_current[256] = "";
inline const char *g_input = nullptr;
inline std::size_t g_input_size = 0;
inline void on_fatal_signal(int sig) {
  if (g_input) {  // the input, for the report (open/write are async-signal-safe)
    const int fd = ::open("fuzz_crash_input.txt", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      (void)!write(fd, g_input, g_input_size);
      close(fd);
    }
  }
  const char *m = "\nFUZZ CRASH (signal; the input is in fuzz_crash_input.txt) in ";
  (void)!write(2, m, std::strlen(m));
  (void)!write(2, g_current, std::strlen(g_current));
  (void)!write(2, "\n", 1);
  std::raise(sig);  // SA_RESETHAND: the default action now
}

struct Summary {
  long cases = 0, accepted = 0, rejected = 0;
  std::vector<std::string> failures;  // one line each
};

// Runs `cases` mutated inputs through `target`. The last argument: per-case time limit [s].
inline Summary run(const std::string &name, const std::vector<std::string> &seeds, long default_cases,
                   const std::function<Outcome(const std::string &)> &target, double limit_s = 5.0) {
  Summary sum;
  const std::uint64_t run_seed = static_cast<std::uint64_t>(env_long("DSPILE_FUZZ_SEED", 1));
  const long n = env_long("DSPILE_FUZZ_CASES", default_cases);
  const long only = env_long("DSPILE_FUZZ_CASE", -1);
  const auto dict = dictionary(seeds);
  // on an alternate stack: a stack overflow (deep recursion) is one of the crashes to report
  static std::vector<char> alt(1 << 16);
  stack_t ss{};
  ss.ss_sp = alt.data();
  ss.ss_size = alt.size();
  sigaltstack(&ss, nullptr);
  struct sigaction sa {};
  sa.sa_handler = on_fatal_signal;
  sa.sa_flags = SA_ONSTACK | SA_RESETHAND;
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGABRT}) sigaction(sig, &sa, nullptr);
  for (long i = 0; i < n; ++i) {
    if (only >= 0 && i != only) continue;
    Rng r(run_seed * dspile::kFnvPrime ^ hash(name) ^ (static_cast<std::uint64_t>(i) * 0x9e3779b97f4a7c15ULL));
    r.next();
    const std::string input = mutate(seeds[r.below(seeds.size())], r, dict);
    std::snprintf(g_current, sizeof g_current, "target %s case %ld (DSPILE_FUZZ_SEED=%lu DSPILE_FUZZ_CASE=%ld)",
                  name.c_str(), i, static_cast<unsigned long>(run_seed), i);
    g_input = input.data();
    g_input_size = input.size();
    std::string problem;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      Outcome o = target(input);
      if (!o.inconsistent.empty()) problem = "accepted, but " + o.inconsistent;
      else if (o.accepted) ++sum.accepted;
      else if (o.message.empty()) problem = "rejected with an empty message";
      else ++sum.rejected;
    } catch (const std::exception &e) {
      problem = std::string("uncaught exception (not the reader's error type): ") + e.what();
    } catch (...) {
      problem = "uncaught exception of unknown type";
    }
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (problem.empty() && dt > limit_s) problem = "took " + std::to_string(dt) + " s (limit " + std::to_string(limit_s) + " s)";
    ++sum.cases;
    if (!problem.empty()) {
      const std::string file = "fuzz_failure_" + name + "_" + std::to_string(i) + ".txt";
      std::ofstream(file, std::ios::binary) << input;
      sum.failures.push_back(std::string(g_current) + ": " + problem + " (input in " + file + ")");
    }
  }
  g_current[0] = '\0';
  g_input = nullptr;
  std::printf("fuzz %-22s seed %lu: %ld cases, %ld accepted, %ld rejected with a message, %zu failures\n",
              name.c_str(), static_cast<unsigned long>(run_seed), sum.cases, sum.accepted, sum.rejected,
              sum.failures.size());
  for (const auto &f : sum.failures) std::printf("  FAIL %s\n", f.c_str());
  std::fflush(stdout);
  return sum;
}

}  // namespace fuzz
