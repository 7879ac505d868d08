#include "model_runner.h"

#include <stdlib.h>   // mkdtemp

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "closure_error.h"
#include "content_hash.h"
#include <dspile/substitute.h>

namespace closure {
namespace {

namespace fs = std::filesystem;

bool exists(const std::string& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

void make_dirs(const std::string& p) {
  std::error_code ec;
  fs::create_directories(p, ec);
  if (!exists(p)) throw ClosureError(p + ": cannot create the folder" + (ec ? " (" + ec.message() + ")" : ""));
}

// A run folder that is thrown away; a failure to remove it leaves litter in the cache, not a wrong result.
void remove_folder(const std::string& p) {
  std::error_code ec;
  fs::remove_all(p, ec);
}

std::string tail_of(const std::string& path, size_t n) {
  std::ifstream in(path);
  std::ostringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  return s.size() > n ? "..." + s.substr(s.size() - n) : s;
}

// Two -var values are the same when they are the same text or the same number ("0", "0.0" and "-0" are).
bool same_value(const std::string& a, const std::string& b) {
  if (a == b) return true;
  char *ea = nullptr, *eb = nullptr;
  const double x = std::strtod(a.c_str(), &ea), y = std::strtod(b.c_str(), &eb);
  return ea != a.c_str() && !*ea && eb != b.c_str() && !*eb && x == y;
}

}  // namespace

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string format_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

ModelRunner::ModelRunner(const Setup& setup, std::string cache_root, int jobs)
    : setup_(setup), cache_root_(std::move(cache_root)), jobs_(jobs < 1 ? 1 : jobs) {
  if (!exists(setup_.lmp_binary))
    throw ClosureError(setup_.file + ": [model] lmp = '" + setup_.lmp_binary + "' does not exist");
  for (const auto& b : setup_.hashed_binaries)
    if (!exists(b)) throw ClosureError(setup_.file + ": [model] hashed_binaries: '" + b + "' does not exist");
  binary_hash_ = binaries_hash();
  make_dirs(cache_root_);
}

// The binaries' identity is their bytes (our styles are linked into lmp statically; the partner is a program).
std::string ModelRunner::binaries_hash() const {
  ContentHash h;
  h.add_file(setup_.lmp_binary);
  if (setup_.hashed_binaries.empty()) return h.hex();   // the same keys as before hashed_binaries existed
  for (const auto& b : setup_.hashed_binaries) h.add_file(b);
  return h.hex();
}

RunRequest ModelRunner::request(long seed, const std::map<std::string, double>& strengths) const {
  RunRequest r;
  r.vars = setup_.params;
  r.vars["seed"] = std::to_string(seed);
  for (const auto& ef : setup_.effects) r.vars[ef.var] = "0";
  for (const auto& kv : strengths) r.vars[kv.first] = format_number(kv.second);
  return r;
}

std::string ModelRunner::key(const RunRequest& r) const {
  {
    // the binary is hashed again for every key: a rebuild during an analysis would mix two models in it
    if (binaries_hash() != binary_hash_)
      throw ClosureError(setup_.lmp_binary + " or a hashed binary changed during the analysis (rebuilt?): its runs "
                         "would mix two models; run the analysis again");
  }
  ContentHash h;
  h.add("binary:" + binary_hash_);
  std::set<std::string> unresolved;
  std::map<std::string, std::string> defaults;   // the inputs' index defaults; "" where two inputs disagree
  for (const auto& in : setup_.hashed_inputs) {
    std::map<std::string, std::string> d;
    std::set<std::string> files = input_closure(in, r.vars, unresolved, &d);
    for (const auto& f : files) h.add_file(f);
    for (const auto& kv : d) {
      auto it = defaults.find(kv.first);
      if (it == defaults.end()) defaults.emplace(kv.first, kv.second);
      else if (!same_value(it->second, kv.second)) it->second.clear();
    }
  }
  if (!unresolved.empty()) {
    std::string list;
    for (const auto& u : unresolved) list += " " + u;
    throw ClosureError("cache key: include paths with unknown variables:" + list +
                       " (give those variables in [params] so every include can be hashed)");
  }
  // Only the variables that change the physics: a variable at its inputs' default is the run without it (the
  // catalog effects at strength 0 are), so a run keeps its key when the catalog is restricted (--set effects=...),
  // extended, or a strength is given as 0. A variable the inputs give no default keys by its value, as before.
  for (const auto& kv : r.vars) {
    auto d = defaults.find(kv.first);
    if (d != defaults.end() && !d->second.empty() && same_value(d->second, kv.second)) continue;
    h.add(kv.first + "=" + kv.second);
  }
  h.add("command:" + setup_.command);
  return h.hex();
}

std::string ModelRunner::command(const RunRequest& r, const std::string& out_dir) const {
  std::map<std::string, std::string> v = r.vars;
  v["lmp"] = setup_.lmp_binary;
  v["out"] = out_dir;
  std::string effect_vars;
  for (const auto& kv : r.vars) {
    bool is_param = setup_.params.count(kv.first) || kv.first == "seed";
    if (!is_param) effect_vars += " -var " + kv.first + " " + kv.second;
  }
  v["effect_vars"] = effect_vars;
  const std::string& t = setup_.command;
  const size_t open = t.rfind("${");
  if (open != std::string::npos && t.find('}', open) == std::string::npos)
    throw ClosureError(setup_.file + ": [model] command uses ${" + t.substr(open + 2) +
                       " without a closing }, which is neither a [params] key nor seed, lmp, out, effect_vars");
  return dspile::substitute(t, [&](const std::string& name) -> std::optional<std::string> {
    auto it = v.find(name);
    if (it == v.end())
      throw ClosureError(setup_.file + ": [model] command uses ${" + name +
                         "}, which is neither a [params] key nor seed, lmp, out, effect_vars");
    return it->second;
  });
}

RunResult ModelRunner::run_one(const RunRequest& r, const std::string& check_file, bool parse) {
  RunResult res;
  const std::string k = key(r);
  const std::string final_dir = cache_root_ + "/" + k;
  if (exists(final_dir + "/closure_done")) {
    res.folder = final_dir;
    if (parse) res.table = read_csv(final_dir + "/" + check_file);
    res.cached = true;
    return res;
  }
  char tmpl[4096];
  std::snprintf(tmpl, sizeof tmpl, "%s/%s.tmp.XXXXXX", cache_root_.c_str(), k.c_str());
  if (!mkdtemp(tmpl)) throw ClosureError(std::string(tmpl) + ": cannot create a run folder");
  const std::string tmp_dir = tmpl;
  // the command runs inside the run folder, so it is given that folder by its absolute path (the cache may be
  // named relative to the working directory)
  const std::string cmd = command(r, std::filesystem::absolute(tmp_dir).string());
  {
    std::ofstream f(tmp_dir + "/command.sh");
    f << "#!/bin/sh\n# dspile-closure run, key " << k << "\ncd " << shell_quote(tmp_dir) << " && " << cmd << "\n";
    std::ofstream vars(tmp_dir + "/vars.txt");
    for (const auto& kv : r.vars) vars << kv.first << " = " << kv.second << "\n";
  }
  const std::string full = "cd " + shell_quote(tmp_dir) + " && " + cmd + " > lmp.out 2>&1 < /dev/null";
  const int rc = std::system(full.c_str());
  const std::string out_file = tmp_dir + "/" + check_file;
  if (rc != 0 || !exists(out_file)) {
    const std::string failed = final_dir + ".failed";
    remove_folder(failed);
    std::rename(tmp_dir.c_str(), failed.c_str());
    throw ClosureError("model run failed (exit status " + std::to_string(rc) + ", output " +
                       (exists(failed + "/" + check_file) ? "written" : "missing") + "): " + cmd +
                       "\nlog tail (" + failed + "/lmp.out):\n" + tail_of(failed + "/lmp.out", 1500));
  }
  if (parse) res.table = read_csv(out_file);   // a malformed output is an error before the folder is published
  // an input file edited while the run went on: its result belongs to neither version
  if (key(r) != k) {
    remove_folder(tmp_dir);
    throw ClosureError("model inputs changed during the run (cache key " + k + "); run again: " + cmd);
  }
  { std::ofstream f(tmp_dir + "/closure_done"); f << k << "\n"; }
  if (std::rename(tmp_dir.c_str(), final_dir.c_str()) != 0) {
    // another process published the same key meanwhile: both results are the same computation
    remove_folder(tmp_dir);
  }
  res.folder = final_dir;
  res.table.file = final_dir + "/" + check_file;
  return res;
}

// The preparation run of a request: the model's parameters, the seed and the preparation overrides, the
// variables of the catalog effects with `stage = preparation` (the initial density: they act while the packing is
// made, so each strength gets its own packings), and every variable that is neither a parameter nor a catalog
// effect (a validation's hidden variable, e.g. the preparation friction): such a variable may act while the
// packing is made, so the packing must be made with it. The other catalog effects act after the preparation
// (inputs/effects/triaxial.in is included after it), so the packing of a seed is shared by all their strengths.
RunRequest ModelRunner::preparation_of(const RunRequest& r) const {
  std::set<std::string> effect_vars;   // the variables that do not reach the preparation
  for (const auto& ef : setup_.effects)
    if (ef.stage != "preparation") effect_vars.insert(ef.var);
  RunRequest p;
  for (const auto& kv : r.vars)
    if (setup_.params.count(kv.first) || kv.first == "seed" || !effect_vars.count(kv.first)) p.vars[kv.first] = kv.second;
  for (const auto& kv : setup_.prepare_overrides) p.vars[kv.first] = kv.second;
  return p;
}

std::vector<RunResult> ModelRunner::run(const std::vector<RunRequest>& requests) {
  if (setup_.prepare_output.empty()) return run_pool(requests, setup_.output_file, true);
  // the preparation of each packing once (per seed, parameters and hidden variables)
  std::vector<RunRequest> preps;
  std::map<std::string, size_t> prep_of_key;
  for (const auto& r : requests) {
    RunRequest p = preparation_of(r);
    std::string k = key(p);
    if (!prep_of_key.count(k)) { prep_of_key[k] = preps.size(); preps.push_back(p); }
  }
  auto prepared = run_pool(preps, setup_.prepare_output, false);
  std::vector<RunRequest> main_runs = requests;
  for (auto& r : main_runs) {
    const std::string path = prepared[prep_of_key.at(key(preparation_of(r)))].folder + "/" + setup_.prepare_output;
    for (const auto& kv : setup_.prepare_pass) {
      r.vars[kv.first] = dspile::substitute(kv.second, [&](const std::string& name) -> std::optional<std::string> {
        if (name == "prepared") return path;
        return std::nullopt;
      });
    }
  }
  return run_pool(main_runs, setup_.output_file, true);
}

std::vector<RunResult> ModelRunner::run_pool(const std::vector<RunRequest>& requests, const std::string& check_file,
                                             bool parse) {
  std::vector<RunResult> results(requests.size());
  std::vector<std::string> errors(requests.size());
  std::atomic<size_t> next{0};
  std::mutex mu;
  auto t0 = std::chrono::steady_clock::now();
  auto worker = [&]() {
    for (;;) {
      size_t i = next++;
      if (i >= requests.size()) return;
      try {
        results[i] = run_one(requests[i], check_file, parse);
        std::lock_guard<std::mutex> lock(mu);
        if (results[i].cached) ++runs_reused_; else ++runs_done_;
        std::fprintf(stderr, "  run %s %s\n", results[i].cached ? "reused" : "done  ", results[i].folder.c_str());
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
    }
  };
  std::vector<std::thread> pool;
  const int n = std::min<int>(jobs_, static_cast<int>(requests.size()));
  for (int t = 0; t < n; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  seconds_in_runs_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& e : errors)
    if (!e.empty()) throw ClosureError(e);
  return results;
}

}  // namespace closure
