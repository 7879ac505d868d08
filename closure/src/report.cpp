#include "report.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "closure_error.h"
#include "model_runner.h"
#include "shown_path.h"

namespace closure {

namespace {

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// The JSON report carries the same 6 significant digits as the Markdown one (the reports are committed and
// compared by eye); a value that is not finite is null.
Json jnum(double v) {
  if (!std::isfinite(v)) return nullptr;
  return std::strtod(num(v).c_str(), nullptr);
}

struct GroupError {
  std::string name;
  int n = 0;
  double wrms_before = 0, wrms_after = 0;   // sqrt(mean((r/sigma)^2)), sigma = diagonal of the noise model
  double data = NAN, before = NAN, after = NAN, sigma = NAN;   // features only
  bool feature = false;
};

std::vector<GroupError> group_errors(const Comparison& cmp, const ClosureResult& r) {
  std::vector<GroupError> g(cmp.n_groups());
  const auto& e = cmp.entries();
  for (size_t i = 0; i < e.size(); ++i) {
    auto& ge = g[e[i].group];
    ge.name = cmp.group_name(e[i].group);
    ge.feature = cmp.is_feature_group(e[i].group);
    ++ge.n;
    const double s = r.sigma_total[i];
    ge.wrms_before += std::pow(r.residual_before[i] / s, 2);
    ge.wrms_after += std::pow(r.residual_after[i] / s, 2);
    if (ge.feature) {
      ge.data = cmp.data_vector()[i];
      ge.before = r.before.mean[i];
      ge.after = r.after.mean[i];
      ge.sigma = s;
    }
  }
  for (auto& ge : g) {
    ge.wrms_before = std::sqrt(ge.wrms_before / std::max(1, ge.n));
    ge.wrms_after = std::sqrt(ge.wrms_after / std::max(1, ge.n));
  }
  return g;
}

Json strengths_json(const std::map<std::string, double>& s) {
  Json o = Json::object();
  for (const auto& kv : s) o[kv.first] = jnum(kv.second);
  return o;
}

}  // namespace

void make_folder(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!std::filesystem::is_directory(dir))
    throw ClosureError(dir + ": cannot create the folder" + (ec ? " (" + ec.message() + ")" : ""));
}

void write_json(const std::string& path, const Json& j) {
  std::ofstream f(path);
  if (!f) throw ClosureError(path + ": cannot write");
  // error_handler replace: a message with a stray non-UTF-8 byte (from a model's log) must not lose the report
  f << j.dump(2, ' ', false, Json::error_handler_t::replace) << "\n";
  if (!f) throw ClosureError(path + ": cannot write");
}

void write_report(const std::string& out_dir, const Setup& setup, const MeasuredData& data,
                  const ClosureAnalysis& analysis, const ClosureResult& r, const ReportContext& ctx) {
  const Comparison& cmp = analysis.comparison();
  make_folder(out_dir);
  const auto groups = group_errors(cmp, r);

  // ---- JSON ----
  Json j;
  j["setup"] = setup.name;
  j["setup_file"] = shown_path(setup.file);
  j["data"] = shown_path(ctx.data_file);
  j["command"] = ctx.tool_command;
  j["params"] = Json::object();
  for (const auto& kv : setup.params) j["params"][kv.first] = shown_value(kv.second);
  j["seeds"] = setup.search.seeds;
  j["abscissa"] = setup.abscissa_data + " [" + setup.abscissa_unit + "]";
  j["compared_range_end"] = jnum(cmp.x_cut());
  j["n_compared"] = r.n;
  j["criterion"] = setup.search.criterion;
  j["chi2_before"] = jnum(r.chi2_before);
  j["chi2_after"] = jnum(r.chi2_after);
  j["noise_limit_chi2"] = jnum(r.noise_limit);
  j["strength_guard_factor"] = r.strength_factor > 0 ? jnum(r.strength_factor) : Json(nullptr);
  j["verdict"] = r.verdict;
  j["message"] = r.message;
  j["effect_added"] = r.best;
  j["strength_fitted"] = r.best.empty() ? Json(nullptr) : jnum(r.s_fit);
  j["effects_added"] = Json::array();
  for (const auto& a : r.added)
    j["effects_added"].push_back({{"name", a.name}, {"var", a.var}, {"unit", a.unit}, {"strength", jnum(a.strength)}});
  j["max_effects"] = setup.search.max_effects;
  j["chi2_single_effect"] = r.best.empty() ? Json(nullptr) : jnum(r.chi2_single);
  j["pair_tried"] = r.pair_tried;
  j["pair_message"] = r.pair_message;
  j["pair_points"] = Json::array();
  for (const auto& p : r.pair_points)
    j["pair_points"].push_back({{"strength_1", jnum(p.s1)}, {"strength_2", jnum(p.s2)}, {"chi2", jnum(p.chi2)}});
  j["warnings"] = Json::array();
  for (const auto& w : r.warnings)
    j["warnings"].push_back({{"effect", w.effect}, {"strength", jnum(w.strength)},
                             {"expected_min", jnum(w.expected_min)}, {"expected_max", jnum(w.expected_max)},
                             {"expected_source", w.source}, {"text", w.text}});
  if (r.shape.tested)
    j["shape_test"] = {{"effect", r.shape.effect}, {"chi2_drop", jnum(r.shape.chi2_drop)},
                       {"directions", r.shape.directions}, {"p", jnum(r.shape.p)}, {"alpha", jnum(r.shape.alpha)},
                       {"significant", r.shape.significant}, {"text", r.shape.text}};
  else
    j["shape_test"] = nullptr;
  j["fit_points"] = Json::array();
  for (const auto& p : r.fit_points) j["fit_points"].push_back({{"strength", jnum(p.s)}, {"chi2", jnum(p.chi2)}});
  j["candidates"] = Json::array();
  for (size_t i = 0; i < r.candidates.size(); ++i) {
    const auto& c = r.candidates[i];
    j["candidates"].push_back({{"rank", i + 1}, {"name", c.name}, {"var", c.var}, {"unit", c.unit},
                               {"probe", jnum(c.probe)}, {"signature_snr", jnum(c.signature_snr)},
                               {"strength_linearised", jnum(c.s_lin)}, {"strength_std_error", jnum(c.s_std)},
                               {"strength_packing_equivalent", jnum(c.s_pack)}, {"chi2_linearised", jnum(c.chi2_lin)},
                               {"chi2_probe_runs", jnum(c.chi2_probe)},
                               {"delta_" + setup.search.criterion, jnum(c.delta_ic)}});
  }
  j["joint_linearised_strengths"] = Json::object();
  for (size_t i = 0; i < setup.effects.size() && i < static_cast<size_t>(r.joint_strengths.size()); ++i)
    j["joint_linearised_strengths"][setup.effects[i].name] = jnum(r.joint_strengths[i]);
  j["errors"] = Json::array();
  for (const auto& g : groups) {
    Json e = {{"name", g.name}, {"n", g.n}, {"wrms_before", jnum(g.wrms_before)}, {"wrms_after", jnum(g.wrms_after)}};
    if (g.feature) {
      e["data"] = jnum(g.data);
      e["model_before"] = jnum(g.before);
      e["model_after"] = jnum(g.after);
      e["sigma"] = jnum(g.sigma);
    }
    j["errors"].push_back(e);
  }
  j["strengths_after"] = strengths_json(r.after.strengths);
  j["wall_seconds"] = jnum(ctx.wall_seconds);
  j["runs_done"] = ctx.runs_done;
  j["runs_reused"] = ctx.runs_reused;
  for (const auto& kv : ctx.extra.items()) j[kv.key()] = kv.value();
  write_json(out_dir + "/closure_report.json", j);

  // ---- Markdown ----
  std::ofstream m(out_dir + "/closure_report.md");
  m << "# Closure report: " << setup.name << "\n\n"
    << "- data: `" << shown_path(ctx.data_file) << "`\n- command: `" << ctx.tool_command << "`\n- model parameters:";
  for (const auto& kv : setup.params) m << " " << kv.first << "=" << shown_value(kv.second);
  m << "\n- packings (seeds):";
  for (long s : setup.search.seeds) m << " " << s;
  m << "\n- compared: " << r.n << " entries up to " << num(cmp.x_cut()) << " " << setup.abscissa_unit
    << " (" << setup.abscissa_data << ")\n- wall time " << num(ctx.wall_seconds) << " s, " << ctx.runs_done
    << " model runs, " << ctx.runs_reused << " reused from the cache\n\n"
    << "**Verdict: " << r.verdict << "** — " << r.message << "\n\n";
  for (const auto& w : r.warnings) m << "**Warning:** " << w.text << "\n\n";
  if (r.shape.significant) m << "**Warning (shape):** " << r.shape.text << "\n\n";
  m     << "chi2 (generalised, DEM scatter + data uncertainty as noise): before " << num(r.chi2_before) << ", after "
    << num(r.chi2_after) << "; noise level " << num(r.noise_limit) << " (n + " << num(setup.search.noise_z)
    << " sqrt(2n))\n\n## Candidates (ranked by " << setup.search.criterion << ")\n\n"
    << "| rank | effect | probe | signature/noise | linearised strength (+- std. error) | packing-equivalent strength | chi2 linearised | chi2 probe runs | d"
    << setup.search.criterion << " |\n|---|---|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < r.candidates.size(); ++i) {
    const auto& c = r.candidates[i];
    m << "| " << i + 1 << " | " << c.name << " | " << num(c.probe) << " " << c.unit << " | " << num(c.signature_snr)
      << " | " << num(c.s_lin) << " +- " << num(c.s_std) << " | " << num(c.s_pack) << " | " << num(c.chi2_lin) << " | " << num(c.chi2_probe) << " | " << num(c.delta_ic)
      << " |\n";
  }
  if (!r.fit_points.empty()) {
    m << "\n## Real-run fit of " << r.candidates.front().name << "\n\n| strength | chi2 |\n|---|---|\n";
    for (const auto& p : r.fit_points) m << "| " << num(p.s) << " | " << num(p.chi2) << " |\n";
  }
  if (!r.pair_points.empty()) {
    m << "\n## Joint fit of " << r.candidates.front().name << " with " << r.pair_tried << "\n\n" << r.pair_message
      << "\n\n| strength " << r.candidates.front().name << " | strength " << r.pair_tried << " | chi2 |\n|---|---|---|\n";
    for (const auto& p : r.pair_points) m << "| " << num(p.s1) << " | " << num(p.s2) << " | " << num(p.chi2) << " |\n";
  }
  m << "\n## Error before and after\n\n| quantity | n | weighted RMS before | weighted RMS after | data | model before |"
       " model after | sigma |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& g : groups) {
    m << "| " << g.name << " | " << g.n << " | " << num(g.wrms_before) << " | " << num(g.wrms_after) << " | ";
    if (g.feature) m << num(g.data) << " | " << num(g.before) << " | " << num(g.after) << " | " << num(g.sigma) << " |\n";
    else m << " |  |  |  |\n";
  }
  m << "\nWeighted RMS = sqrt(mean((data - model)^2 / sigma^2)), sigma^2 = data uncertainty (value and abscissa)"
       " + DEM scatter of the mean of the packings; 1 = at the noise level.\n";
  if (!ctx.extra_markdown.empty()) m << "\n" << ctx.extra_markdown << "\n";
  m.close();

  // ---- curves and residuals for the figure ----
  std::ofstream c(out_dir + "/closure_curves.csv");
  c << "# closure curves: kind = data | before | after; channel; abscissa; value\nkind,channel,x,y\n";
  for (const auto& ch : data.channels)
    for (size_t i = 0; i < ch.x.size(); ++i) c << "data," << ch.name << "," << num(ch.x[i]) << "," << num(ch.y[i]) << "\n";
  for (size_t k = 0; k < setup.channels.size(); ++k) {
    for (size_t i = 0; i < r.before.mean_curves[k].x.size(); ++i)
      c << "before," << setup.channels[k].name << "," << num(r.before.mean_curves[k].x[i]) << ","
        << num(r.before.mean_curves[k].y[i]) << "\n";
    for (size_t i = 0; i < r.after.mean_curves[k].x.size(); ++i)
      c << "after," << setup.channels[k].name << "," << num(r.after.mean_curves[k].x[i]) << ","
        << num(r.after.mean_curves[k].y[i]) << "\n";
  }
  c.close();
  std::ofstream rs(out_dir + "/closure_residuals.csv");
  rs << "label,group,x,residual_before,residual_after,sigma\n";
  const auto& e = cmp.entries();
  for (size_t i = 0; i < e.size(); ++i)
    rs << e[i].label << "," << cmp.group_name(e[i].group) << "," << num(e[i].x) << "," << num(r.residual_before[i])
       << "," << num(r.residual_after[i]) << "," << num(r.sigma_total[i]) << "\n";
  rs.close();

  if (!setup.plot_script.empty()) {
    const std::string cmd = setup.python + " " + shell_quote(setup.plot_script) + " " + shell_quote(out_dir) +
                            " > " + shell_quote(out_dir + "/plot.log") + " 2>&1";
    if (std::system(cmd.c_str()) != 0)
      std::fprintf(stderr, "warning: the figure script failed, see %s/plot.log\n", out_dir.c_str());
  }
}

}  // namespace closure
