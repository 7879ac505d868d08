// dspile-closure: closes the loop between a DEM model set-up and measured data (doc/closure.md).
//
//   dspile-closure run      --setup FILE [--data CSV] [--out DIR] [--cache DIR] [--jobs N] [--set KEY=VALUE ...]
//   dspile-closure validate --setup FILE --effect NAME[,NAME2]|none|hidden:VAR [--strength S[,S2]] --seed PRIME
//                           [--noise-seed N] [--grid DX] [--out DIR] [--cache DIR] [--jobs N] [--set KEY=VALUE ...]
//   dspile-closure check-data --setup FILE [--data CSV]
//   dspile-closure predict  --setup FILE --report DIR | --baseline [--out DIR] [--cache DIR] [--jobs N] [--set K=V ...]
//
// --set KEY=VALUE overrides a model parameter (N, eps_end, erate, ...), search.seeds="a b c",
// search.max_fit_runs, effects=a,b (keep only these candidates) or lmp=PATH.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "closure_analysis.h"
#include "closure_error.h"
#include "measured_data.h"
#include "model_runner.h"
#include "report.h"
#include "setup_config.h"
#include "shown_path.h"
#include "synthetic_data.h"

using namespace closure;

namespace {

// The first value of a column of a model's output (its state at the start), NaN if there is no such column.
double first_value(const closure::CsvTable& t, const std::string& column) {
  for (size_t c = 0; c < t.columns.size(); ++c)
    if (t.columns[c] == column) return t.rows.empty() ? NAN : t.rows.front()[c];
  return NAN;
}

struct Options {
  std::string mode, setup, data, out = "closure_out", cache, effect, report;
  bool out_given = false, baseline = false;
  double strength = NAN, grid = 0.0;   // strength: the first of strengths
  std::vector<double> strengths;       // --strength S or S1,S2 (one per effect of --effect NAME1,NAME2)
  long seed = 0;
  unsigned long noise_seed = 1;
  int jobs = 0;
  std::map<std::string, std::string> sets;
  std::string command_line;
};

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr,
               "ERROR: %s\nusage:\n"
               "  dspile-closure run --setup FILE [--data CSV] [--out DIR] [--cache DIR] [--jobs N] [--set K=V ...]\n"
               "  dspile-closure validate --setup FILE --effect NAME[,NAME2]|none|hidden:VAR [--strength S[,S2]]\n"
               "                 --seed PRIME\n"
               "                 [--noise-seed N] [--grid DX] [--out DIR] [--cache DIR] [--jobs N] [--set K=V ...]\n"
               "  dspile-closure check-data --setup FILE [--data CSV]\n"
               "  dspile-closure predict --setup FILE --report DIR | --baseline [--out DIR] [--cache DIR] [--jobs N]\n"
               "                 [--set K=V ...]\n",
               why.c_str());
  std::exit(1);
}

double parse_double(const std::string& opt, const std::string& v) {
  char* end = nullptr;
  double d = std::strtod(v.c_str(), &end);
  if (end == v.c_str() || *end) usage(opt + " '" + v + "' is not a number");
  return d;
}

Options parse(int argc, char** argv) {
  Options o;
  o.command_line = shown_command_line(argc, argv);
  if (argc < 2) usage("no mode given");
  o.mode = argv[1];
  if (o.mode != "run" && o.mode != "validate" && o.mode != "check-data" && o.mode != "predict")
    usage("unknown mode '" + o.mode + "'; allowed: run, validate, check-data, predict");
  for (int i = 2; i < argc; ++i) {
    std::string a = argv[i];
    auto val = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + " needs a value");
      return argv[++i];
    };
    if (a == "--setup") o.setup = val();
    else if (a == "--data") o.data = val();
    else if (a == "--out") { o.out = val(); o.out_given = true; }
    else if (a == "--report") o.report = val();
    else if (a == "--baseline") o.baseline = true;
    else if (a == "--cache") o.cache = val();
    else if (a == "--jobs") o.jobs = static_cast<int>(parse_double(a, val()));
    else if (a == "--effect") o.effect = val();
    else if (a == "--strength") {
      std::string list = val(), item;
      std::istringstream ls(list);
      while (std::getline(ls, item, ',')) o.strengths.push_back(parse_double(a, item));
      if (o.strengths.empty()) usage("--strength needs a number (or S1,S2 for --effect NAME1,NAME2)");
      o.strength = o.strengths.front();
    }
    else if (a == "--seed") o.seed = static_cast<long>(parse_double(a, val()));
    else if (a == "--noise-seed") o.noise_seed = static_cast<unsigned long>(parse_double(a, val()));
    else if (a == "--grid") o.grid = parse_double(a, val());
    else if (a == "--set") {
      std::string kv = val();
      size_t eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) usage("--set '" + kv + "': expected KEY=VALUE");
      o.sets[kv.substr(0, eq)] = kv.substr(eq + 1);
    } else usage("unknown option '" + a + "'");
  }
  if (o.setup.empty()) usage("--setup FILE is required");
  if (o.mode == "predict") {
    if (o.baseline == !o.report.empty())
      usage("predict needs exactly one of --report DIR (the fitted model of a report folder written by run) and "
            "--baseline (the set-up's model without effects)");
    if (!o.data.empty()) usage("predict does not read data; --data is not allowed");
    if (!o.out_given) o.out = "closure_prediction";
  } else if (o.baseline || !o.report.empty()) {
    usage("--report and --baseline belong to the predict mode");
  }
  if (o.jobs <= 0) o.jobs = std::max(1u, std::thread::hardware_concurrency());
  if (o.cache.empty()) o.cache = o.out + "/cache";
  return o;
}

// A number as the tool prints it (format_number: 10 significant digits), or null when it is not given (NaN).
Json number_or_null(double v) {
  if (std::isnan(v)) return nullptr;
  return std::strtod(format_number(v).c_str(), nullptr);
}

bool is_prime(long n) {
  if (n < 2) return false;
  for (long d = 2; d * d <= n; ++d) if (n % d == 0) return false;
  return true;
}

// The model's prediction over the set-up's packings, with the strengths of a fit (a report folder's
// strengths_after: every effect variable the fit set) or without effects (--baseline), and the --set overrides
// (e.g. another confining stress). Writes OUT/prediction.csv (abscissa, per channel the mean over the packings and
// its sample standard deviation) and OUT/prediction.json (which model, which overrides, each packing's porosity).
// The measured data are not read.
int predict_mode(const Options& o) {
  Setup setup = load_setup(o.setup, o.sets);
  std::map<std::string, double> strengths;
  std::vector<std::string> effects;
  if (!o.baseline) {
    const std::string rep_file = o.report + "/closure_report.json";
    std::ifstream in(rep_file);
    if (!in) usage("predict --report " + o.report + ": no " + rep_file + " (a report folder written by run or validate)");
    Json rep;
    try {
      rep = Json::parse(in);
    } catch (const std::exception& e) {
      throw ClosureError(rep_file + ": not a JSON report (" + e.what() + ")");
    }
    if (!rep.contains("strengths_after") || !rep["strengths_after"].is_object())
      throw ClosureError(rep_file + ": no object 'strengths_after' (the fitted strengths); is it a closure report?");
    std::string allowed;
    for (const auto& ef : setup.effects) allowed += (allowed.empty() ? "" : ", ") + ef.var;
    for (const auto& kv : rep["strengths_after"].items()) {
      const EffectSpec* ef = nullptr;
      for (const auto& e : setup.effects) if (e.var == kv.key()) ef = &e;
      if (!ef)
        throw ClosureError(rep_file + ": strengths_after." + kv.key() + " is not an effect variable of " + o.setup +
                           "; allowed: " + (allowed.empty() ? std::string("(none)") : allowed));
      if (!kv.value().is_number())
        throw ClosureError(rep_file + ": strengths_after." + kv.key() + " = " + kv.value().dump() + " is not a number");
      strengths[kv.key()] = kv.value().get<double>();
      effects.push_back(ef->name);
    }
  }
  make_folder(o.out);
  ModelRunner runner(setup, o.cache, o.jobs);
  std::vector<RunRequest> reqs;
  for (long seed : setup.search.seeds) reqs.push_back(runner.request(seed, strengths));
  std::fprintf(stderr, "predict: %zu packings, %s\n", reqs.size(),
               strengths.empty() ? "no effects" : ("strengths of " + o.report).c_str());
  auto runs = runner.run(reqs);
  // the common abscissa: up to the end of the shortest run, 200 intervals (as the report's curves)
  double x_end = 1e300;
  std::vector<std::vector<Curve>> curves(runs.size());
  for (size_t k = 0; k < runs.size(); ++k)
    for (const auto& ch : setup.channels) {
      curves[k].push_back(sim_curve(runs[k].table, setup.abscissa_sim, ch.sim_column));
      x_end = std::min(x_end, curves[k].back().x_max());
    }
  const int n_grid = 200;
  const double K = static_cast<double>(runs.size());
  Json porosity = Json::object();
  std::string porosity_line;
  for (size_t k = 0; k < runs.size(); ++k) {
    const double p = first_value(runs[k].table, "porosity");
    porosity[std::to_string(setup.search.seeds[k])] = number_or_null(p);
    if (!std::isnan(p)) porosity_line += " " + std::to_string(setup.search.seeds[k]) + ":" + format_number(p);
  }
  std::string strengths_line, sets_line;
  for (const auto& kv : strengths) strengths_line += " " + kv.first + "=" + format_number(kv.second);
  for (const auto& kv : o.sets) sets_line += " " + kv.first + "=" + shown_value(kv.second);
  std::ofstream f(o.out + "/prediction.csv");
  if (!f) throw ClosureError(o.out + "/prediction.csv: cannot write");
  f << "# dspile-closure predict: " << setup.name << " (" << shown_path(o.setup) << ")\n"
    << "# model: " << (o.baseline ? "baseline (no effects)" : "fitted, from " + shown_path(o.report)) << ";"
    << (strengths_line.empty() ? " no effect strengths" : " strengths" + strengths_line) << "\n"
    << "# overrides (--set):" << (sets_line.empty() ? " none" : sets_line) << "\n# packings (seeds):";
  for (long s : setup.search.seeds) f << " " << s;
  f << "\n# porosity at the start per packing:" << (porosity_line.empty() ? " (no porosity column)" : porosity_line)
    << "\n# per channel: the mean over the packings and its sample standard deviation (_std, K - 1) across them\n";
  f << setup.abscissa_sim;
  for (const auto& ch : setup.channels) f << "," << ch.sim_column << "," << ch.sim_column << "_std";
  f << "\n";
  for (int i = 0; i <= n_grid; ++i) {
    const double x = x_end * i / n_grid;
    f << format_number(x);
    for (size_t c = 0; c < setup.channels.size(); ++c) {
      double sum = 0, sum2 = 0;
      for (size_t k = 0; k < runs.size(); ++k) sum += curves[k][c].at(x);
      const double mean = sum / K;
      for (size_t k = 0; k < runs.size(); ++k) sum2 += std::pow(curves[k][c].at(x) - mean, 2);
      f << "," << format_number(mean) << "," << format_number(K > 1 ? std::sqrt(sum2 / (K - 1.0)) : NAN);
    }
    f << "\n";
  }
  f.close();
  if (!f) throw ClosureError(o.out + "/prediction.csv: cannot write");
  Json strengths_json = Json::object();
  for (const auto& kv : strengths) strengths_json[kv.first] = number_or_null(kv.second);
  Json sets_json = Json::object();
  for (const auto& kv : o.sets) sets_json[kv.first] = shown_value(kv.second);
  Json params = Json::object();
  for (const auto& kv : setup.params) params[kv.first] = shown_value(kv.second);
  write_json(o.out + "/prediction.json",
             Json{{"setup", setup.name}, {"setup_file", shown_path(o.setup)}, {"command", o.command_line},
                  {"model", o.baseline ? "baseline" : "fitted"}, {"report", shown_path(o.report)}, {"effects", effects},
                  {"strengths", strengths_json}, {"overrides", sets_json}, {"params", params},
                  {"seeds", setup.search.seeds}, {"porosity", porosity}, {"abscissa_end", number_or_null(x_end)},
                  {"runs_done", runner.runs_done()}, {"runs_reused", runner.runs_reused()}});
  std::printf("prediction: %s/prediction.csv (%zu packings, %s)\n", o.out.c_str(), runs.size(),
              strengths_line.empty() ? "no effects" : strengths_line.c_str() + 1);
  return 0;
}

int run_mode(const Options& o) {
  if (o.mode == "predict") return predict_mode(o);
  auto t0 = std::chrono::steady_clock::now();
  Setup setup = load_setup(o.setup, o.sets);
  const std::string data_file = o.data.empty() ? setup.data_file : o.data;
  if (data_file.empty()) usage("no --data and no [model] data in the set-up");
  MeasuredData data = load_measured(setup, data_file);
  if (o.mode == "check-data") {
    std::printf("%s: %zu rows; abscissa %s sigma %g\n", data_file.c_str(), data.table.rows.size(),
                setup.abscissa_data.c_str(), data.sigma_x);
    for (const auto& ch : data.channels)
      std::printf("  channel %s: %zu points, sigma %g\n", ch.name.c_str(), ch.x.size(), ch.sigma);
    return 0;
  }
  ModelRunner runner(setup, o.cache, o.jobs);
  ReportContext ctx;
  ctx.tool_command = o.command_line;
  std::string analysed_file = data_file;
  bool validation = o.mode == "validate";
  std::string truth_effect, truth_var;
  std::vector<std::string> truth_names;   // the catalog effects of the truth
  double truth_porosity = NAN, baseline_porosity = NAN;
  CsvTable truth_table, baseline_table;   // validate: the truth run and the baseline on the same packing seed
  if (validation) {
    if (o.effect.empty()) usage("validate needs --effect NAME|none|hidden:VAR");
    if (!is_prime(o.seed) || o.seed <= 10000) usage("--seed must be a prime > 10000 (an unseen packing)");
    for (long s : setup.search.seeds)
      if (s == o.seed) usage("--seed " + std::to_string(o.seed) + " is one of the search packings; the data must"
                             " come from a packing the tool never sees");
    std::map<std::string, double> strengths;
    if (o.effect == "none") {
      truth_effect = "none";
    } else if (o.effect.rfind("hidden:", 0) == 0) {
      truth_var = o.effect.substr(7);
      for (const auto& ef : setup.effects)
        if (ef.var == truth_var) usage("--effect " + o.effect + ": that variable is in the catalog (" + ef.name + ")");
      truth_effect = o.effect;
      if (std::isnan(o.strength)) usage("--effect hidden:VAR needs --strength");
      strengths[truth_var] = o.strength;
    } else {
      // one catalog effect, or several at once (NAME1,NAME2 with --strength S1,S2)
      std::istringstream es(o.effect);
      std::string name;
      while (std::getline(es, name, ',')) truth_names.push_back(name);
      if (o.strengths.size() != truth_names.size())
        usage("--effect " + o.effect + " needs " + std::to_string(truth_names.size()) + " non-zero strength(s) in "
              "--strength (comma separated, in the same order)");
      for (size_t i = 0; i < truth_names.size(); ++i) {
        std::string var;
        for (const auto& ef : setup.effects) if (ef.name == truth_names[i]) var = ef.var;
        if (var.empty()) usage("--effect '" + truth_names[i] + "' is not in the catalog, 'none' or 'hidden:VAR'");
        if (o.strengths[i] == 0.0) usage("--effect " + truth_names[i] + " needs a non-zero --strength");
        if (strengths.count(var)) usage("--effect " + o.effect + ": '" + truth_names[i] + "' given twice");
        strengths[var] = o.strengths[i];
        truth_var += (i ? "," : "") + var;
      }
      truth_effect = o.effect;
    }
    std::fprintf(stderr, "validate: synthetic data from packing %ld with %s\n", o.seed, truth_effect.c_str());
    auto truth_run = runner.run({runner.request(o.seed, strengths)});
    truth_table = truth_run[0].table;
    make_folder(o.out);
    analysed_file = o.out + "/synthetic_data.csv";
    SyntheticSpec spec;
    spec.grid = o.grid;
    spec.noise_seed = o.noise_seed;
    spec.note = "made by dspile-closure validate from the model on an unseen packing, with noise at the "
                "uncertainties above (the effect and strength are in truth.json, which the analysis does not read)";
    write_synthetic(setup, data, truth_run[0].table, spec, analysed_file);
    // The case posed, stated: the truth run's porosity at the start against the baseline's on the same packing
    // seed (no effect). An effect that acts while the packing is made shows here (model_runner.cpp:
    // preparation_of); NaN if the model's output has no porosity column.
    auto baseline_run = runner.run({runner.request(o.seed, {})});
    baseline_table = baseline_run[0].table;
    truth_porosity = first_value(truth_run[0].table, "porosity");
    baseline_porosity = first_value(baseline_run[0].table, "porosity");
    write_json(o.out + "/truth.json", Json{{"effect", truth_effect}, {"var", truth_var},
                                           {"strength", number_or_null(o.strength)}, {"strengths", o.strengths}, {"seed", o.seed},
                                           {"noise_seed", o.noise_seed},
                                           {"truth_porosity", number_or_null(truth_porosity)},
                                           {"baseline_porosity", number_or_null(baseline_porosity)}});
  }
  MeasuredData analysed = load_measured(setup, analysed_file);
  ClosureAnalysis analysis(setup, analysed, runner);
  ClosureResult res = analysis.run();
  ctx.data_file = analysed_file;
  ctx.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ctx.runs_done = runner.runs_done();
  ctx.runs_reused = runner.runs_reused();
  bool passed = true;
  if (validation) {
    Json checks = Json::array();
    std::string strengths_text;
    for (double v : o.strengths) strengths_text += (strengths_text.empty() ? "" : ",") + format_number(v);
    std::string md = "## Validation\n\ntruth: " + truth_effect +
                     (truth_var.empty() ? "" : " (" + truth_var + " = " + strengths_text + ")") +
                     ", packing " + std::to_string(o.seed) + " (unseen); porosity at the start: truth run " +
                     format_number(truth_porosity) + ", baseline on the same packing seed " +
                     format_number(baseline_porosity) + "\n\n";
    auto check = [&](const std::string& name, bool ok, const std::string& detail) {
      checks.push_back({{"check", name}, {"passed", ok}, {"detail", detail}});
      md += "- " + name + ": " + (ok ? "PASS" : "FAIL") + " (" + detail + ")\n";
      passed = passed && ok;
    };
    double rel_err = NAN, chi2_change = NAN, detectable_limit = NAN;
    if (truth_effect == "none") {
      check("no effect added", res.best.empty(), "verdict " + res.verdict + ", added '" + res.best + "'");
    } else if (truth_effect.rfind("hidden:", 0) == 0) {
      // Detectable at this size? The hidden effect's change of the model on the data's packing (truth run minus
      // the baseline on the same packing seed: no packing scatter in it), whitened with the analysis' noise
      // covariance (data uncertainty and the DEM scatter of an unseen packing), adds |change|^2 to the expected
      // chi2 of the data against the baseline (n). The analysis counts chi2 up to n + z sqrt(2n) as noise, so a
      // change with |change|^2 <= z sqrt(2n) leaves data that are expected within noise: not detectable with
      // these packings and uncertainties, and not counted as a pass or a failure.
      const auto& cmp = analysis.comparison();
      chi2_change = analysis.whitened_norm2(cmp.model_vector(truth_table) - cmp.model_vector(baseline_table));
      detectable_limit = setup.search.noise_z * std::sqrt(2.0 * res.n);
      const std::string size = "the hidden change adds chi2 " + format_number(chi2_change) + " against the "
                               "detectable size " + format_number(detectable_limit) + " (z sqrt(2n))";
      if (chi2_change <= detectable_limit) {
        checks.push_back({{"check", "ends unexplained"}, {"passed", nullptr}, {"status", "not_detectable"},
                          {"detail", size + "; verdict " + res.verdict}});
        md += "- ends unexplained: NOT DETECTABLE at this size, not counted (" + size + "; verdict " + res.verdict +
              ")\n";
      } else {
        check("ends unexplained", res.verdict == "unexplained" || res.verdict == "partly_explained",
              "verdict " + res.verdict + (res.best.empty() ? "" : ", best candidate " + res.best) + "; " + size);
      }
    } else {
      std::vector<std::string> named, want = truth_names;
      for (const auto& a : res.added) named.push_back(a.name);
      std::sort(named.begin(), named.end());
      std::sort(want.begin(), want.end());
      const bool right = named == want;
      check(truth_names.size() == 1 ? "right effect named" : "right effects named", right, "named '" + res.best + "'");
      std::string detail;
      rel_err = right ? 0.0 : NAN;   // the largest relative error of the strengths
      for (size_t i = 0; i < truth_names.size(); ++i)
        for (const auto& a : res.added)
          if (a.name == truth_names[i]) {
            rel_err = std::max(rel_err, std::abs(a.strength - o.strengths[i]) / std::abs(o.strengths[i]));
            detail += (detail.empty() ? "" : "; ") + a.name + " fitted " + format_number(a.strength) + " vs " +
                      format_number(o.strengths[i]);
          }
      check("strength within 25 %", right && rel_err <= 0.25, detail.empty() ? "fitted nothing" : detail);
      check("weighted error at least halved", res.chi2_after <= 0.5 * res.chi2_before,
            "chi2 " + format_number(res.chi2_before) + " -> " + format_number(res.chi2_after));
    }
    ctx.extra["validation"] = {{"truth_effect", truth_effect}, {"truth_var", truth_var},
                               {"truth_porosity", number_or_null(truth_porosity)},
                               {"baseline_porosity", number_or_null(baseline_porosity)},
                               {"truth_strength", number_or_null(o.strength)}, {"seed", o.seed},
                               {"strength_rel_error", number_or_null(rel_err)},
                               {"chi2_hidden_change", number_or_null(chi2_change)},
                               {"detectable_limit_chi2", number_or_null(detectable_limit)},
                               {"detectable", std::isnan(chi2_change) ? Json(nullptr) : Json(chi2_change > detectable_limit)},
                               {"checks", checks},
                               {"passed", passed}};
    ctx.extra_markdown = md + "\n**validation " + (passed ? "PASSED" : "FAILED") + "**\n";
  }
  write_report(o.out, setup, analysed, analysis, res, ctx);
  std::printf("verdict: %s\n%s\nchi2 before %.4g after %.4g (noise level %.4g, n %d)\nreport: %s/closure_report.md\n",
              res.verdict.c_str(), res.message.c_str(), res.chi2_before, res.chi2_after, res.noise_limit, res.n,
              o.out.c_str());
  for (const auto& w : res.warnings) std::printf("warning: %s\n", w.text.c_str());
  if (validation) std::printf("validation %s\n", passed ? "PASSED" : "FAILED");
  return validation && !passed ? 2 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run_mode(parse(argc, argv));
  } catch (const ClosureError& e) {
    std::fprintf(stderr, "ERROR: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ERROR: unexpected: %s\n", e.what());
    return 1;
  }
}
