#include "setup_config.h"

#include <climits>
#include <cmath>
#include <cstdlib>
#include <stdlib.h>
#include <fstream>
#include <set>
#include <sstream>

#include "closure_error.h"
#include <dspile/substitute.h>
#include "trim.h"

namespace closure {
namespace {

std::string where(const ConfigFile& c, int line) { return c.file + ":" + std::to_string(line); }

// Environment variables in ${NAME} form (for paths such as ${DSPILE_LMP}); other ${...} stay for the runner.
std::string expand_env(const std::string& s) {
  return dspile::substitute(s, [](const std::string& name) -> std::optional<std::string> {
    const char* v = std::getenv(name.c_str());
    if (!v) return std::nullopt;
    return std::string(v);
  });
}

std::string dir_of(const std::string& path) {
  size_t p = path.find_last_of('/');
  return p == std::string::npos ? "." : path.substr(0, p);
}

// Absolute, canonical where the file exists: run commands start in their own cache folder.
std::string canonical(const std::string& p) {
  char buf[PATH_MAX];
  return realpath(p.c_str(), buf) ? std::string(buf) : p;
}

std::string resolve(const std::string& base, const std::string& p) {
  std::string e = expand_env(p);
  if (e.empty() || e.find("${") != std::string::npos) return e;
  return canonical(e[0] == '/' ? e : base + "/" + e);
}

double to_double(const ConfigFile& c, const ConfigSection& s, const std::string& key) {
  const std::string& v = s.values.at(key);
  char* end = nullptr;
  double d = std::strtod(v.c_str(), &end);
  if (end == v.c_str() || *end != '\0')
    throw ClosureError(where(c, s.value_line.at(key)) + ": [" + s.type + " " + s.name + "] " + key +
                       " = '" + v + "' is not a number");
  return d;
}

std::string number(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

// A number that must be finite and >= lo (an uncertainty, a tolerance, a z value).
double to_finite(const ConfigFile& c, const ConfigSection& s, const std::string& key, double lo) {
  const double d = to_double(c, s, key);
  if (!std::isfinite(d) || d < lo)
    throw ClosureError(where(c, s.value_line.at(key)) + ": [" + s.type + (s.name.empty() ? "" : " " + s.name) + "] " +
                       key + " = '" + s.values.at(key) + "' is not allowed: a finite number >= " + number(lo));
  return d;
}

// A whole number in [lo, hi] (checked before the conversion: a cast of nan or 1e300 to int is undefined).
int to_int(const ConfigFile& c, const ConfigSection& s, const std::string& key, int lo, int hi) {
  const double d = to_double(c, s, key);
  if (!(d >= lo && d <= hi) || d != std::floor(d))
    throw ClosureError(where(c, s.value_line.at(key)) + ": [" + s.type + (s.name.empty() ? "" : " " + s.name) + "] " +
                       key + " = '" + s.values.at(key) + "' is not allowed: a whole number in " + std::to_string(lo) +
                       ".." + std::to_string(hi));
  return static_cast<int>(d);
}

void check_keys(const ConfigFile& c, const ConfigSection& s, const std::set<std::string>& allowed,
                const std::set<std::string>& required) {
  for (const auto& kv : s.values)
    if (!allowed.count(kv.first)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw ClosureError(where(c, s.value_line.at(kv.first)) + ": unknown key '" + kv.first + "' in [" + s.type +
                         (s.name.empty() ? "" : " " + s.name) + "]; allowed: " + list);
    }
  for (const auto& r : required)
    if (!s.values.count(r))
      throw ClosureError(where(c, s.line) + ": [" + s.type + (s.name.empty() ? "" : " " + s.name) +
                         "] needs the key '" + r + "'");
}

std::string get(const ConfigSection& s, const std::string& k, const std::string& def = "") {
  auto it = s.values.find(k);
  return it == s.values.end() ? def : it->second;
}

}  // namespace

ConfigFile read_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ClosureError(path + ": cannot open the set-up file");
  ConfigFile c;
  c.file = path;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    std::string s = trim(line);
    if (s.empty() || s[0] == '#') continue;
    if (s[0] == '[') {
      if (s.back() != ']') throw ClosureError(where(c, lineno) + ": section header without ']': " + s);
      std::istringstream h(s.substr(1, s.size() - 2));
      ConfigSection sec;
      h >> sec.type >> sec.name;
      sec.line = lineno;
      c.sections.push_back(sec);
      continue;
    }
    size_t eq = s.find('=');
    if (eq == std::string::npos) throw ClosureError(where(c, lineno) + ": expected 'key = value', got: " + s);
    if (c.sections.empty()) throw ClosureError(where(c, lineno) + ": 'key = value' before any [section]");
    std::string k = trim(s.substr(0, eq)), v = trim(s.substr(eq + 1));
    auto& sec = c.sections.back();
    if (sec.values.count(k)) throw ClosureError(where(c, lineno) + ": key '" + k + "' given twice");
    sec.values[k] = v;
    sec.value_line[k] = lineno;
  }
  return c;
}

Setup load_setup(const std::string& path, const std::map<std::string, std::string>& overrides) {
  ConfigFile c = read_config(path);
  Setup st;
  st.file = path;
  const std::string base = dir_of(canonical(path));
  bool have_model = false;
  std::set<std::string> names;
  for (auto& s : c.sections) {
    if (s.type == "model") {
      check_keys(c, s, {"name", "command", "lmp", "hashed_binaries", "hashed_inputs", "include_root_var", "output", "abscissa_sim",
                        "abscissa_data", "abscissa_unit", "abscissa_sigma", "abscissa_sigma_label", "data",
                        "python", "plot_script", "prepare_overrides", "prepare_output", "prepare_pass"},
                 {"name", "command", "lmp", "output", "abscissa_sim", "abscissa_data", "abscissa_unit"});
      have_model = true;
      st.name = get(s, "name");
      st.command = get(s, "command");
      st.lmp_binary = resolve(base, get(s, "lmp"));
      std::istringstream hs(get(s, "hashed_inputs"));
      std::string f;
      while (hs >> f) st.hashed_inputs.push_back(resolve(base, f));
      std::istringstream hb(get(s, "hashed_binaries"));
      while (hb >> f) st.hashed_binaries.push_back(resolve(base, f));
      st.include_root_var = get(s, "include_root_var");
      st.output_file = get(s, "output");
      st.abscissa_sim = get(s, "abscissa_sim");
      st.abscissa_data = get(s, "abscissa_data");
      st.abscissa_unit = get(s, "abscissa_unit");
      if (s.values.count("abscissa_sigma")) st.abscissa_sigma = to_finite(c, s, "abscissa_sigma", 0.0);
      st.abscissa_sigma_label = get(s, "abscissa_sigma_label");
      st.data_file = s.values.count("data") ? resolve(base, get(s, "data")) : "";
      st.python = get(s, "python", "/usr/bin/python3");
      st.plot_script = s.values.count("plot_script") ? resolve(base, get(s, "plot_script")) : "";
      auto pairs = [&](const std::string& key) {
        std::map<std::string, std::string> m;
        std::istringstream ps(get(s, key));
        std::string kv;
        while (ps >> kv) {
          size_t eq = kv.find('=');
          if (eq == std::string::npos || eq == 0)
            throw ClosureError(where(c, s.value_line.at(key)) + ": " + key + ": '" + kv + "' is not NAME=VALUE");
          m[kv.substr(0, eq)] = kv.substr(eq + 1);
        }
        return m;
      };
      st.prepare_overrides = pairs("prepare_overrides");
      st.prepare_pass = pairs("prepare_pass");
      st.prepare_output = get(s, "prepare_output");
      if (st.prepare_output.empty() != st.prepare_pass.empty())
        throw ClosureError(where(c, s.line) + ": [model] prepare_output and prepare_pass go together");
    } else if (s.type == "params") {
      // values starting with ./ or ../ are paths relative to the set-up file (runs start in their cache folder)
      for (const auto& kv : s.values)
        st.params[kv.first] = (kv.second.rfind("./", 0) == 0 || kv.second.rfind("../", 0) == 0)
                                  ? resolve(base, kv.second) : kv.second;
    } else if (s.type == "channel") {
      check_keys(c, s, {"sim", "data", "unit", "sigma", "sigma_label"}, {"sim", "data", "unit"});
      if (s.values.count("sigma") == s.values.count("sigma_label"))
        throw ClosureError(where(c, s.line) + ": [channel " + s.name + "] needs exactly one of 'sigma' (a value)"
                           " or 'sigma_label' (read '<label> +-VALUE' from the data's comments)");
      ChannelSpec ch;
      ch.name = s.name;
      ch.sim_column = get(s, "sim");
      ch.data_column = get(s, "data");
      ch.unit = get(s, "unit");
      if (s.values.count("sigma")) ch.sigma = to_finite(c, s, "sigma", 0.0);
      ch.sigma_label = get(s, "sigma_label");
      st.channels.push_back(ch);
    } else if (s.type == "feature") {
      check_keys(c, s, {"kind", "channel", "x", "unit"}, {"kind", "channel"});
      FeatureSpec fe;
      fe.name = s.name;
      fe.kind = get(s, "kind");
      static const std::set<std::string> kinds = {"max_angle", "argmax", "angle_at", "max_dilatancy",
                                                   "initial_slope", "value_at"};
      if (!kinds.count(fe.kind))
        throw ClosureError(where(c, s.value_line.at("kind")) + ": [feature " + s.name + "] kind '" + fe.kind +
                           "' unknown; allowed: max_angle argmax angle_at max_dilatancy initial_slope value_at");
      fe.channel = get(s, "channel");
      fe.x = -1.0;
      if (s.values.count("x")) {
        fe.x = to_double(c, s, "x");
        if (!std::isfinite(fe.x))
          throw ClosureError(where(c, s.value_line.at("x")) + ": [feature " + s.name + "] x = '" + s.values.at("x") +
                             "' is not allowed: a finite number (< 0: the end of the compared range)");
      }
      fe.unit = get(s, "unit");
      st.features.push_back(fe);
    } else if (s.type == "effect") {
      check_keys(c, s, {"var", "probe", "min", "max", "unit", "physics", "stage", "expected_min", "expected_max",
                        "expected_source"}, {"var", "probe"});
      EffectSpec ef;
      ef.name = s.name;
      ef.var = get(s, "var");
      ef.probe = to_double(c, s, "probe");
      if (s.values.count("min")) ef.min = to_double(c, s, "min");
      if (s.values.count("max")) ef.max = to_double(c, s, "max");
      if (!std::isfinite(ef.probe) || ef.probe == 0.0 || ef.probe < ef.min || ef.probe > ef.max)
        throw ClosureError(where(c, s.value_line.at("probe")) + ": [effect " + s.name +
                           "] probe must be non-zero and inside [min, max]");
      ef.unit = get(s, "unit");
      ef.physics = get(s, "physics");
      if (s.values.count("expected_min")) ef.expected_min = to_finite(c, s, "expected_min", -INFINITY);
      if (s.values.count("expected_max")) ef.expected_max = to_finite(c, s, "expected_max", -INFINITY);
      ef.expected_source = get(s, "expected_source");
      if ((s.values.count("expected_min") || s.values.count("expected_max")) && ef.expected_source.empty())
        throw ClosureError(where(c, s.line) + ": [effect " + s.name + "] expected_min / expected_max need "
                           "expected_source (why that strength is expected: it is the warning's reason)");
      if (ef.expected_min > ef.expected_max)
        throw ClosureError(where(c, s.value_line.at("expected_min")) + ": [effect " + s.name + "] expected_min = " +
                           s.values.at("expected_min") + " is above expected_max = " + s.values.at("expected_max") +
                           "; allowed: expected_min <= expected_max");
      ef.stage = get(s, "stage", "shear");
      if (ef.stage != "shear" && ef.stage != "preparation")
        throw ClosureError(where(c, s.value_line.at("stage")) + ": [effect " + s.name + "] stage = '" + ef.stage +
                           "' is not allowed: shear (acts after the preparation, the default) or preparation (acts "
                           "while the packing is made)");
      st.effects.push_back(ef);
    } else if (s.type == "search") {
      check_keys(c, s, {"seeds", "max_fit_runs", "fit_tol", "noise_z", "criterion", "scatter_window", "shrinkage", "strength_z",
                        "signature_snr_min", "max_effects"}, {"seeds"});
      if (s.values.count("max_effects")) st.search.max_effects = to_int(c, s, "max_effects", 1, 2);
      std::istringstream ss(get(s, "seeds"));
      long sd;
      while (ss >> sd) st.search.seeds.push_back(sd);
      if (st.search.seeds.size() < 2)
        throw ClosureError(where(c, s.value_line.at("seeds")) + ": [search] seeds needs at least two packings"
                           " (their scatter is the DEM noise level)");
      if (s.values.count("max_fit_runs")) st.search.max_fit_runs = to_int(c, s, "max_fit_runs", 0, 1000);
      if (s.values.count("fit_tol")) st.search.fit_tol = to_finite(c, s, "fit_tol", 0.0);
      if (s.values.count("noise_z")) st.search.noise_z = to_finite(c, s, "noise_z", 0.0);
      if (s.values.count("scatter_window")) st.search.scatter_window = to_int(c, s, "scatter_window", 0, 1000000);
      if (s.values.count("signature_snr_min")) st.search.signature_snr_min = to_finite(c, s, "signature_snr_min", 0.0);
      if (s.values.count("strength_z")) st.search.strength_z = to_finite(c, s, "strength_z", 0.0);
      if (s.values.count("shrinkage")) st.search.shrinkage = to_double(c, s, "shrinkage");
      if (!(st.search.shrinkage >= 0.0 && st.search.shrinkage <= 1.0))
        throw ClosureError(where(c, s.value_line.at("shrinkage")) + ": [search] shrinkage must be in [0, 1]");
      st.search.criterion = get(s, "criterion", "BIC");
      if (st.search.criterion != "AIC" && st.search.criterion != "BIC")
        throw ClosureError(where(c, s.value_line.at("criterion")) + ": criterion must be AIC or BIC");
    } else {
      throw ClosureError(where(c, s.line) + ": unknown section type '" + s.type +
                         "'; allowed: model params channel feature effect search");
    }
    if (s.type == "channel" || s.type == "feature" || s.type == "effect") {
      if (s.name.empty()) throw ClosureError(where(c, s.line) + ": [" + s.type + "] needs a name");
      if (!names.insert(s.name).second)
        throw ClosureError(where(c, s.line) + ": name '" + s.name + "' used twice");
    }
  }
  if (!have_model) throw ClosureError(path + ": no [model] section");
  if (st.channels.empty()) throw ClosureError(path + ": no [channel ...] section");
  if (st.search.seeds.empty()) throw ClosureError(path + ": no [search] section with seeds");
  for (const auto& fe : st.features) {
    bool ok = false;
    for (const auto& ch : st.channels) ok |= ch.name == fe.channel;
    if (!ok) throw ClosureError(path + ": [feature " + fe.name + "] channel '" + fe.channel + "' is not a channel");
  }
  for (const auto& kv : overrides) {
    if (kv.first.rfind("search.seeds", 0) == 0) {
      st.search.seeds.clear();
      std::istringstream ss(kv.second);
      long sd;
      while (ss >> sd) st.search.seeds.push_back(sd);
      if (st.search.seeds.size() < 2) throw ClosureError("--set search.seeds: needs at least two seeds");
    } else if (kv.first == "search.shrinkage") {
      st.search.shrinkage = std::atof(kv.second.c_str());
    } else if (kv.first == "search.max_effects") {
      if (kv.second != "1" && kv.second != "2")
        throw ClosureError("--set search.max_effects=" + kv.second + ": allowed: 1 (one effect) or 2 (a pair)");
      st.search.max_effects = std::atoi(kv.second.c_str());
    } else if (kv.first == "search.max_fit_runs") {
      st.search.max_fit_runs = std::atoi(kv.second.c_str());
    } else if (kv.first == "effects") {
      // keep only the listed effects (comma separated), e.g. for a reduced CI run
      std::set<std::string> keep;
      std::istringstream es(kv.second);
      std::string e;
      while (std::getline(es, e, ',')) keep.insert(trim(e));
      std::vector<EffectSpec> kept;
      for (const auto& ef : st.effects) if (keep.count(ef.name)) kept.push_back(ef);
      if (kept.size() != keep.size()) throw ClosureError("--set effects=" + kv.second + ": unknown effect name");
      st.effects = kept;
    } else if (kv.first.rfind("lmp", 0) == 0 && kv.first == "lmp") {
      st.lmp_binary = kv.second;
    } else {
      // a model parameter (run size N, eps_end, erate, p_conf, ...): only a [params] key reaches the command, so
      // any other name would be ignored silently
      if (!st.params.count(kv.first)) {
        std::string list;
        for (const auto& p : st.params) list += " " + p.first;
        throw ClosureError("--set " + kv.first + "=" + kv.second + ": '" + kv.first + "' is not a [params] key of " +
                           path + "; allowed: [params] keys (" + list.substr(list.empty() ? 0 : 1) +
                           "), search.seeds, search.max_fit_runs, search.max_effects, search.shrinkage, effects, lmp");
      }
      st.params[kv.first] = kv.second;
    }
  }
  return st;
}

}  // namespace closure
