#include "content_hash.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "closure_error.h"
#include <dspile/substitute.h>

namespace closure {

void ContentHash::add(const std::string& bytes) {
  h_ = dspile::fnv1a_64(bytes.data(), bytes.size(), h_);
  // a separator so that ("ab","c") and ("a","bc") differ
  const unsigned char separator = 0xff;
  h_ = dspile::fnv1a_64(&separator, 1, h_);
}

void ContentHash::add_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ClosureError(path + ": cannot read (needed for the run cache key)");
  std::ostringstream ss;
  ss << in.rdbuf();
  add(path);
  add(ss.str());
}

std::string ContentHash::hex() const {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h_));
  return buf;
}

namespace {

// ${var} and $x from the input's own index variables (and the -var values given), as LIGGGHTS expands them
std::string substitute_names(const std::string& s, const std::map<std::string, std::string>& vars) {
  return dspile::substitute(
      s,
      [&](const std::string& name) -> std::optional<std::string> {
        auto it = vars.find(name);
        if (it == vars.end()) return std::nullopt;
        return it->second;
      },
      true);
}

void walk(const std::string& file, std::map<std::string, std::string>& vars, std::set<std::string>& seen,
          std::set<std::string>& unresolved, std::map<std::string, std::string>& defaults) {
  if (!seen.insert(file).second) return;
  std::ifstream in(file);
  if (!in) throw ClosureError(file + ": cannot read (an input of the model, needed for the cache key)");
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string word, arg;
    ls >> word;
    if (word == "variable") {
      // an index variable's first definition is its default (a -var on the command line comes first)
      std::string name, style, value;
      ls >> name >> style >> value;
      // ${out} is the run's own folder, which the runner always gives: what is read from it is an output
      if (name == "out") continue;
      if (style == "string" && !value.empty() && value[0] != '"' && value[0] != '\'') {
        // a string variable may name a path in the run's own folder (in.hload: ck_dir = ${out}/checkpoint,
        // cpl_file = ${out}/couple.in) that an include then uses; the last definition wins, as in LIGGGHTS
        vars[name] = substitute_names(value, vars);
        continue;
      }
      if (style != "index" || value.empty()) continue;
      const std::string v = substitute_names(value, vars);
      defaults.emplace(name, v);
      if (!vars.count(name)) vars[name] = v;
      continue;
    }
    if (word != "include") continue;
    ls >> arg;
    // a file the run writes into its own output folder and then includes (in.hload's couple.in, named directly or
    // through a string variable) is made from the inputs already hashed: not an input. ${out} is never substituted.
    const std::string path = substitute_names(arg, vars);
    if (path.rfind("${out}/", 0) == 0) continue;
    if (path.find('$') != std::string::npos) unresolved.insert(path);
    else walk(path, vars, seen, unresolved, defaults);
  }
}

}  // namespace

std::set<std::string> input_closure(const std::string& input, const std::map<std::string, std::string>& vars,
                                    std::set<std::string>& unresolved, std::map<std::string, std::string>* defaults) {
  std::set<std::string> seen;
  std::map<std::string, std::string> v = vars, d;
  walk(input, v, seen, unresolved, d);
  if (defaults) *defaults = d;
  return seen;
}

}  // namespace closure
