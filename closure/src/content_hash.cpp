#include "content_hash.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "closure_error.h"

namespace closure {

void ContentHash::add(const std::string& bytes) {
  for (unsigned char c : bytes) {
    h_ ^= c;
    h_ *= 1099511628211ULL;   // FNV prime
  }
  // a separator so that ("ab","c") and ("a","bc") differ
  h_ ^= 0xff;
  h_ *= 1099511628211ULL;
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

std::string substitute(const std::string& s, const std::map<std::string, std::string>& vars) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '$' && i + 1 < s.size()) {
      std::string name;
      size_t j;
      if (s[i + 1] == '{') {
        size_t b = s.find('}', i);
        if (b == std::string::npos) { out += s.substr(i); break; }
        name = s.substr(i + 2, b - i - 2);
        j = b;
      } else {
        name = s.substr(i + 1, 1);
        j = i + 1;
      }
      auto it = vars.find(name);
      if (it != vars.end()) { out += it->second; i = j; continue; }
    }
    out += s[i];
  }
  return out;
}

void walk(const std::string& file, std::map<std::string, std::string>& vars, std::set<std::string>& seen,
          std::set<std::string>& unresolved) {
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
      if (style == "index" && !value.empty() && !vars.count(name)) vars[name] = substitute(value, vars);
      continue;
    }
    if (word != "include") continue;
    ls >> arg;
    // a file the run writes into its own output folder and then includes (in.hload's couple.in) is made from
    // the inputs already hashed: not an input
    if (arg.rfind("${out}/", 0) == 0) continue;
    std::string path = substitute(arg, vars);
    if (path.find('$') != std::string::npos) unresolved.insert(path);
    else walk(path, vars, seen, unresolved);
  }
}

}  // namespace

std::set<std::string> input_closure(const std::string& input, const std::map<std::string, std::string>& vars,
                                    std::set<std::string>& unresolved) {
  std::set<std::string> seen;
  std::map<std::string, std::string> v = vars;
  walk(input, v, seen, unresolved);
  return seen;
}

}  // namespace closure
