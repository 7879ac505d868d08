// Cache keys: a 64-bit FNV-1a hash over everything a model run depends on (input files and the files they
// include, the lmp binary's bytes, every -var value). Collisions are not a security matter here; 64 bits make an
// accidental one between a few thousand runs negligible (~1e-13).
#pragma once
#include <cstddef>
#include <cstdint>
#include <map>
#include <set>
#include <string>

#include <dspile/fnv1a.h>  // the project's one hash

namespace closure {

class ContentHash {
 public:
  void add(const std::string& bytes);
  void add_file(const std::string& path);   // throws if unreadable
  std::string hex() const;

 private:
  std::uint64_t h_ = dspile::kFnvOffsetBasis;
};

// The input file and, recursively, every file it includes ("include PATH" lines, with ${var} and $var replaced
// from `vars` and from the files' own index and string variables). Paths that still hold an unknown variable are
// returned in `unresolved`. Includes of ${out}/..., directly or through a string variable, are files the run
// itself writes (from the hashed inputs) and are skipped; ${out} is the run folder and never takes a default. `defaults` (if given) gets
// every index variable's default in these files: its first "variable NAME index VALUE" (the value a run without
// -var NAME takes), with the variables substituted as above.
std::set<std::string> input_closure(const std::string& input, const std::map<std::string, std::string>& vars,
                                    std::set<std::string>& unresolved,
                                    std::map<std::string, std::string>* defaults = nullptr);

}  // namespace closure
