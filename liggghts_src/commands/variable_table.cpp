// Variable tables of dspile's inputs: parsing and checking (variable_table.h, doc/check_variables.md).
#include "variable_table.h"

#include <unistd.h>

#include <dspile/substitute.h>  // the project's one ${name} substitution

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace dspile {
namespace vartable {

namespace {

const std::set<std::string> kTypes = {"real", "int", "prime", "enum", "string", "dir", "file", "outfile", "exe"};

std::vector<std::string> split(const std::string &s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

// "a", "a or b", "a, b or c"
std::string join_or(const std::vector<std::string> &v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) {
    if (i > 0) s += (i + 1 == v.size()) ? " or " : ", ";
    s += v[i];
  }
  return s;
}

// An interval as written in a table: (lo,hi) [lo,hi] (lo,hi] [lo,hi) with -inf / inf, or "-" for any number.
struct Range {
  bool any = true;
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  bool lo_closed = false, hi_closed = false;
  std::string lo_text, hi_text;
};

bool parse_bound(const std::string &t, double &v) {
  if (t == "inf" || t == "+inf") {
    v = std::numeric_limits<double>::infinity();
    return true;
  }
  if (t == "-inf") {
    v = -std::numeric_limits<double>::infinity();
    return true;
  }
  return parse_real(t, v);
}

// An int range may end in %K: the value must also be a multiple of K, e.g. [10000,inf)%10000.
bool split_multiple(const std::string &s, std::string &range, long long &k, std::string &why) {
  k = 0;
  size_t p = s.find('%');
  range = s.substr(0, p);
  if (p == std::string::npos) return true;
  if (!parse_int(s.substr(p + 1), k) || k < 1) {
    why = "%K needs a positive integer K";
    return false;
  }
  return true;
}

bool parse_range(const std::string &s, Range &r, std::string &why) {
  r = Range();
  if (s == "-") return true;
  r.any = false;
  if (s.size() < 5 || (s.front() != '(' && s.front() != '[') || (s.back() != ')' && s.back() != ']')) {
    why = "a range is (lo,hi), [lo,hi], (lo,hi] or [lo,hi) with -inf / inf, or - for any value";
    return false;
  }
  std::vector<std::string> b = split(s.substr(1, s.size() - 2), ',');
  if (b.size() != 2 || !parse_bound(b[0], r.lo) || !parse_bound(b[1], r.hi)) {
    why = "a range needs two numbers (or -inf / inf) separated by a comma";
    return false;
  }
  if (!(r.lo < r.hi)) {
    why = "a range needs lo < hi";
    return false;
  }
  r.lo_closed = s.front() == '[';
  r.hi_closed = s.back() == ']';
  if ((r.lo_closed && std::isinf(r.lo)) || (r.hi_closed && std::isinf(r.hi))) {
    why = "an infinite bound is open: (-inf or inf)";
    return false;
  }
  r.lo_text = b[0];
  r.hi_text = b[1];
  return true;
}

bool in_range(const Range &r, double v) {
  if (r.any) return true;
  if (r.lo_closed ? v < r.lo : v <= r.lo) return false;
  if (r.hi_closed ? v > r.hi : v >= r.hi) return false;
  return true;
}

// "d_end > 0", "0 <= damp < 1", "p_conf <= 1e6", "" (any)
std::string range_text(const Range &r, const std::string &name) {
  if (r.any) return "";
  bool has_lo = !std::isinf(r.lo), has_hi = !std::isinf(r.hi);
  if (has_lo && has_hi)
    return r.lo_text + (r.lo_closed ? " <= " : " < ") + name + (r.hi_closed ? " <= " : " < ") + r.hi_text;
  if (has_lo) return name + (r.lo_closed ? " >= " : " > ") + r.lo_text;
  if (has_hi) return name + (r.hi_closed ? " <= " : " < ") + r.hi_text;
  return "";
}

bool is_prime(long long n) {
  if (n < 2) return false;
  if (n % 2 == 0) return n == 2;
  for (long long d = 3; d * d <= n; d += 2)
    if (n % d == 0) return false;
  return true;
}

std::string replace_all(std::string s, const std::string &from, const std::string &to) {
  for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
  return s;
}

bool is_executable_file(const fs::path &p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

bool find_executable(const std::string &v) {
  if (v.empty()) return false;
  if (v.find('/') != std::string::npos) return is_executable_file(v);
  const char *path = std::getenv("PATH");
  if (!path) return false;
  for (const std::string &d : split(path, ':'))
    if (!d.empty() && is_executable_file(fs::path(d) / v)) return true;
  return false;
}

// For a file template DIR/PREFIX%SUFFIX (the % only in the last part): the values that name an existing file,
// sorted; nothing if the template has another shape or the folder does not exist.
std::vector<std::string> existing_values(const std::string &tmpl) {
  std::vector<std::string> out;
  fs::path p(tmpl);
  std::string leaf = p.filename().string();
  std::string dir = p.parent_path().string();
  size_t pc = leaf.find('%');
  if (pc == std::string::npos || dir.find('%') != std::string::npos || leaf.find('%', pc + 1) != std::string::npos)
    return out;
  std::string prefix = leaf.substr(0, pc), suffix = leaf.substr(pc + 1);
  std::error_code ec;
  fs::path d = dir.empty() ? fs::path(".") : fs::path(dir);
  if (!fs::is_directory(d, ec)) return out;
  for (const auto &e : fs::directory_iterator(d, ec)) {
    std::string n = e.path().filename().string();
    if (n.size() > prefix.size() + suffix.size() && n.compare(0, prefix.size(), prefix) == 0 &&
        n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0 && e.is_regular_file(ec))
      out.push_back(n.substr(prefix.size(), n.size() - prefix.size() - suffix.size()));
  }
  std::sort(out.begin(), out.end());
  return out;
}

size_t edit_distance(const std::string &a, const std::string &b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

void validate_row(const Row &r, const std::string &path) {
  auto fail = [&](const std::string &why) {
    throw std::runtime_error(path + " line " + std::to_string(r.line) + ": " + why);
  };
  if (!kTypes.count(r.type))
    fail("type '" + r.type + "' of " + r.name +
         " unknown; allowed: real, int, prime, enum, string, dir, file, outfile, exe");
  std::string why;
  if (r.type == "real" || r.type == "int" || r.type == "prime") {
    Range rg;
    std::string range = r.allowed;
    long long k = 0;
    if (r.type != "real" && !split_multiple(r.allowed, range, k, why)) fail(r.name + ": '" + r.allowed + "': " + why);
    if (!parse_range(range, rg, why)) fail(r.name + ": '" + r.allowed + "': " + why);
  } else if (r.type == "enum") {
    for (const std::string &v : split(r.allowed, ','))
      if (v.empty()) fail(r.name + ": enum values are separated by single commas: '" + r.allowed + "'");
  } else if (r.type == "string") {
    try {
      std::regex re(r.allowed);
    } catch (const std::regex_error &e) {
      fail(r.name + ": '" + r.allowed + "' is not a regular expression (" + e.what() + ")");
    }
  } else if (r.type == "file") {
    for (const std::string &v : split(r.allowed, ','))
      if (v.empty()) fail(r.name + ": file alternatives are separated by single commas: '" + r.allowed + "'");
  } else if (r.type == "dir") {
    if (r.allowed != "-")
      for (const std::string &v : split(r.allowed, ','))
        if (v.empty()) fail(r.name + ": the folder's entries are separated by single commas: '" + r.allowed + "'");
  } else if (r.allowed != "-") {
    fail(r.name + ": type " + r.type + " takes - as its allowed column, not '" + r.allowed + "'");
  }
}

}  // namespace

bool parse_real(const std::string &s, double &v) {
  const char *b = s.data(), *e = s.data() + s.size();
  if (b != e && *b == '+') ++b;
  if (b == e) return false;
  auto res = std::from_chars(b, e, v, std::chars_format::general);
  return res.ec == std::errc() && res.ptr == e && std::isfinite(v);
}

bool parse_int(const std::string &s, long long &v) {
  const char *b = s.data(), *e = s.data() + s.size();
  if (b != e && *b == '+') ++b;
  if (b == e) return false;
  auto res = std::from_chars(b, e, v, 10);
  return res.ec == std::errc() && res.ptr == e;
}

const Row *Table::find(const std::string &name) const {
  for (const Row &r : rows)
    if (r.name == name) return &r;
  return nullptr;
}

Table parse_table(const std::string &text, const std::string &path) {
  Table t;
  t.path = path;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    size_t hash = line.find('#');
    std::string body = hash == std::string::npos ? line : line.substr(0, hash);
    std::istringstream ls(body);
    Row r;
    r.line = n;
    if (!(ls >> r.name)) continue;  // blank or comment
    if (!(ls >> r.type >> r.allowed >> r.where))
      throw std::runtime_error(path + " line " + std::to_string(n) + ": a row is: name type allowed where meaning");
    std::getline(ls, r.meaning);
    size_t first = r.meaning.find_first_not_of(" \t");
    r.meaning = first == std::string::npos ? "" : r.meaning.substr(first);
    while (!r.meaning.empty() && (r.meaning.back() == ' ' || r.meaning.back() == '\t' || r.meaning.back() == '\r'))
      r.meaning.pop_back();
    if (t.find(r.name))
      throw std::runtime_error(path + " line " + std::to_string(n) + ": " + r.name + " has a row already (line " +
                               std::to_string(t.find(r.name)->line) + ")");
    validate_row(r, path);
    t.rows.push_back(r);
  }
  return t;
}

bool check_value(const Row &row, const std::string &value, const Lookup &lookup, std::string &allowed) {
  bool ok = false;
  const std::string &t = row.type;
  if (t == "real" || t == "int" || t == "prime") {
    Range rg;
    std::string why, range = row.allowed;
    long long k = 0;
    if (t != "real") split_multiple(row.allowed, range, k, why);
    parse_range(range, rg, why);
    std::string rt = range_text(rg, row.name);
    allowed = (t == "real" ? "a number" : t == "int" ? "an integer" : "a prime number") + (rt.empty() ? "" : ", " + rt);
    if (k > 1) allowed += ", a multiple of " + std::to_string(k);
    if (t == "real") {
      double v;
      ok = parse_real(value, v) && in_range(rg, v);
    } else {
      long long v;
      ok = parse_int(value, v) && in_range(rg, static_cast<double>(v)) && (t == "int" || is_prime(v)) &&
           (k <= 1 || v % k == 0);
    }
  } else if (t == "enum") {
    std::vector<std::string> vals = split(row.allowed, ',');
    allowed = join_or(vals);
    ok = std::find(vals.begin(), vals.end(), value) != vals.end();
  } else if (t == "string") {
    // std::regex matches recursively, a stack frame or more per character: a value of some ten thousand characters
    // overflows the stack (a segfault instead of the error message). No variable of the inputs needs that much.
    constexpr size_t kMaxStringValue = 2000;
    allowed = "a string matching " + row.allowed;
    if (value.size() > kMaxStringValue) allowed += " of at most " + std::to_string(kMaxStringValue) + " characters";
    try {
      ok = value.size() <= kMaxStringValue && std::regex_match(value, std::regex(row.allowed));
    } catch (const std::regex_error &) {
      ok = false;  // too complex to decide: refused, with what is allowed
    }
  } else if (t == "dir") {
    std::vector<std::string> need;
    if (row.allowed != "-") need = split(row.allowed, ',');
    allowed = "an existing folder" + (need.empty() ? "" : " holding " + join_or(need));
    std::error_code ec;
    ok = !value.empty() && fs::is_directory(value, ec);
    for (const std::string &e : need) ok = ok && fs::exists(fs::path(value) / e, ec);
    if (need.size() > 1) allowed = replace_all(allowed, " or ", " and ");
  } else if (t == "file") {
    std::vector<std::string> parts;
    for (const std::string &alt : split(row.allowed, ',')) {
      if (alt.find('%') == std::string::npos) {
        parts.push_back(alt);
        ok = ok || value == alt;
        continue;
      }
      // ${name} replaced by the variable's value; an unknown one stays as written
      std::string tmpl = dspile::substitute(alt, [&](const std::string &name) -> std::optional<std::string> {
        if (!lookup) return std::nullopt;
        return lookup(name);
      });
      std::error_code ec;
      ok = ok || (!value.empty() && fs::is_regular_file(replace_all(tmpl, "%", value), ec));
      std::vector<std::string> have = existing_values(tmpl);
      if (alt == "%")
        parts.push_back("an existing file");
      else if (!have.empty())
        parts.push_back(join_or(have) + " (files " + replace_all(tmpl, "%", "NAME") + ")");
      else
        parts.push_back("NAME with an existing file " + replace_all(tmpl, "%", "NAME"));
    }
    allowed = join_or(parts);
  } else if (t == "outfile") {
    allowed = "a file in an existing folder";
    std::error_code ec;
    fs::path p(value);
    ok = !value.empty() && !fs::is_directory(p, ec) &&
         (p.parent_path().empty() || fs::is_directory(p.parent_path(), ec));
  } else if (t == "exe") {
    allowed = "an executable file, or the name of one on PATH";
    ok = find_executable(value);
  }
  if (!row.meaning.empty()) allowed += " (" + row.meaning + ")";
  return ok;
}

std::vector<std::string> similar_names(const Table &table, const std::string &name) {
  std::vector<std::string> out;
  for (size_t d = 1; d <= 2 && out.empty(); ++d)
    for (const Row &r : table.rows)
      if (edit_distance(r.name, name) == d) out.push_back(r.name);
  return out;
}

}  // namespace vartable
}  // namespace dspile
