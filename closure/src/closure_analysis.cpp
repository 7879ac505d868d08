#include "closure_analysis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "closure_error.h"

namespace {

// Two-sided Student-t quantile with nu degrees of freedom at the confidence of the normal quantile z:
// exact for nu = 1 and 2, the Cornish-Fisher expansion in 1/nu (to third order; within 1 % for nu >= 3 at
// z <= 3) beyond. Abramowitz & Stegun 26.7.5 and 26.7.3-4.
double student_t_like_normal(double z, int nu) {
  const double p = std::erfc(z / std::sqrt(2.0)) / 2.0;  // one-sided tail of the normal at z
  if (nu <= 0) return INFINITY;
  if (nu == 1) return std::tan(M_PI * (0.5 - p));
  if (nu == 2) {
    const double a = 1.0 - 2.0 * p;
    return a * std::sqrt(2.0 / (1.0 - a * a));
  }
  const double n = nu, z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z;
  return z + (z3 + z) / (4 * n) + (5 * z5 + 16 * z3 + 3 * z) / (96 * n * n) +
         (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * n * n * n);
}

// The one guard of a fitted strength against packing scatter, for a single effect and for a pair's second one:
// |strength| above the Student-t factor zs (student_t_like_normal) times the larger of its packing-equivalent
// strength and its standard error.
bool stands_out(double s, double s_pack, double s_std, double zs) { return std::abs(s) > zs * std::max(s_pack, s_std); }

}  // namespace


namespace closure {
namespace {

std::vector<double> fine_grid(double x_end, int n = 200) {
  std::vector<double> g(n + 1);
  for (int i = 0; i <= n; ++i) g[i] = x_end * i / n;
  return g;
}

}  // namespace

ClosureAnalysis::ClosureAnalysis(const Setup& setup, const MeasuredData& data, ModelRunner& runner)
    : setup_(setup), data_(data), runner_(runner) {}

Prediction ClosureAnalysis::predict(const std::map<std::string, double>& strengths) {
  std::vector<RunRequest> reqs;
  for (long seed : setup_.search.seeds) reqs.push_back(runner_.request(seed, strengths));
  auto runs = runner_.run(reqs);
  if (!cmp_) {
    // the compared range: up to the end of the shortest baseline run, at most the data's last abscissa
    double x_cut = 1e300;
    for (const auto& r : runs)
      for (const auto& ch : setup_.channels)
        x_cut = std::min(x_cut, sim_curve(r.table, setup_.abscissa_sim, ch.sim_column).x_max());
    double data_end = 0;
    for (const auto& ch : data_.channels) data_end = std::max(data_end, ch.x.back());
    cmp_ = std::make_unique<Comparison>(setup_, data_, std::min(x_cut, data_end));
  }
  Prediction p;
  p.strengths = strengths;
  const size_t K = runs.size();
  p.mean = Eigen::VectorXd::Zero(cmp_->size());
  auto grid = fine_grid(cmp_->x_cut());
  p.mean_curves.assign(setup_.channels.size(), Curve{grid, std::vector<double>(grid.size(), 0.0)});
  for (const auto& r : runs) {
    p.per_seed.push_back(cmp_->model_vector(r.table));
    p.mean += p.per_seed.back() / static_cast<double>(K);
    auto curves = cmp_->model_curves(r.table);
    for (size_t c = 0; c < curves.size(); ++c)
      for (size_t i = 0; i < grid.size(); ++i) p.mean_curves[c].y[i] += curves[c].at(grid[i]) / K;
  }
  return p;
}

// Noise covariance of (data - mean of K model runs):
//   Sigma = diag(data sigma^2, with the abscissa error through the model slope)
//         + (1 + 1/K) * [ lambda * diag(smoothed DEM variance) + (1 - lambda) * S ],
// S = sample covariance of the K packings (it carries the correlation along a curve: a stronger packing is
// stronger everywhere), shrunk toward its smoothed diagonal (lambda = 0.5) because K is small.
void ClosureAnalysis::build_noise(const Prediction& base) {
  const size_t n = cmp_->size(), K = base.per_seed.size();
  Eigen::MatrixXd D(n, K);
  for (size_t k = 0; k < K; ++k) D.col(k) = base.per_seed[k] - base.mean;
  Eigen::MatrixXd S = D * D.transpose() / static_cast<double>(K - 1);
  Eigen::VectorXd var = S.diagonal(), smooth = var;
  const auto& e = cmp_->entries();
  const int w = setup_.search.scatter_window;
  for (size_t i = 0; i < n; ++i) {
    if (cmp_->is_feature_group(e[i].group)) continue;
    double sum = 0;
    int cnt = 0;
    for (int j = static_cast<int>(i) - w; j <= static_cast<int>(i) + w; ++j)
      if (j >= 0 && j < static_cast<int>(n) && e[j].group == e[i].group) { sum += var[j]; ++cnt; }
    smooth[i] = sum / cnt;
  }
  const double lambda = setup_.search.shrinkage;
  Eigen::VectorXd sd = cmp_->data_sigma(base.mean_curves);
  Eigen::MatrixXd C = (1.0 + 1.0 / K) * ((1.0 - lambda) * S);
  C.diagonal() += (1.0 + 1.0 / K) * lambda * smooth;
  C.diagonal() += sd.cwiseProduct(sd);
  llt_.compute(C);
  if (llt_.info() != Eigen::Success) throw ClosureError("noise covariance is not positive definite");
  sigma_total_ = C.diagonal().cwiseSqrt();
}

Eigen::VectorXd ClosureAnalysis::whiten(const Eigen::VectorXd& v) const { return llt_.matrixL().solve(v); }

double ClosureAnalysis::chi2(const Prediction& p) const {
  return whiten(cmp_->data_vector() - p.mean).squaredNorm();
}

// A fitted strength is compared with the size the effect physically should have for the data's specimen
// (expected_min / expected_max of its [effect] section): outside it the fit compensates something else, or the
// expectation is wrong; either way the report says so, with both numbers and the expectation's source.
void ClosureAnalysis::expected_warnings(ClosureResult& res) const {
  res.warnings.clear();
  for (const auto& a : res.added)
    for (const auto& ef : setup_.effects) {
      if (ef.name != a.name || (std::isnan(ef.expected_min) && std::isnan(ef.expected_max))) continue;
      const bool below = !std::isnan(ef.expected_min) && a.strength < ef.expected_min;
      const bool above = !std::isnan(ef.expected_max) && a.strength > ef.expected_max;
      if (!below && !above) continue;
      ExpectedWarning w;
      w.effect = a.name;
      w.strength = a.strength;
      w.expected_min = ef.expected_min;
      w.expected_max = ef.expected_max;
      w.source = ef.expected_source;
      w.text = a.name + ": fitted strength " + format_number(a.strength) + " " + ef.unit + " lies " +
               (below ? "below" : "above") + " the expected range [" +
               (std::isnan(ef.expected_min) ? std::string("-inf") : format_number(ef.expected_min)) + ", " +
               (std::isnan(ef.expected_max) ? std::string("inf") : format_number(ef.expected_max)) +
               "] for the data's specimen (" + ef.expected_source + ")";
      res.warnings.push_back(w);
    }
}

void ClosureAnalysis::shape_test(ClosureResult& res, double zs) const {
  ShapeTest& t = res.shape;
  t = ShapeTest();
  t.tested = true;
  t.alpha = std::erfc(setup_.search.noise_z / std::sqrt(2.0));
  const Candidate* best = nullptr;
  for (const auto& c : res.candidates) {
    if (c.signature_snr < setup_.search.signature_snr_min) continue;
    ++t.directions;
    const double drop = res.chi2_before - c.chi2_lin;
    if (!best || drop > t.chi2_drop) best = &c, t.effect = c.name, t.chi2_drop = drop;
  }
  if (!best) return;
  // chi2 with one degree of freedom: P(X > x) = erfc(sqrt(x / 2))
  t.p = std::min(1.0, t.directions * std::erfc(std::sqrt(std::max(t.chi2_drop, 0.0) / 2.0)));
  // and, as for a candidate above the noise, a strength that one unseen packing would not give (the data come
  // from one specimen, the noise model holds the scatter of the packings' mean)
  t.significant = t.p < t.alpha && stands_out(best->s_lin, best->s_pack, best->s_std, zs);
  if (t.significant)
    t.text = "the residual is within noise in total (chi2 " + format_number(res.chi2_before) + " <= " +
             format_number(res.noise_limit) + "), but not in shape: along " + t.effect + " it drops by " +
             format_number(t.chi2_drop) + ", which noise gives with p = " + format_number(t.p) + " (best of " +
             std::to_string(t.directions) + " directions; threshold " + format_number(t.alpha) +
             "). No effect is added (the verdict rule), but the model misses the data's shape along that direction";
}

// Two effects at once, when the best single one leaves the residual above the noise. Every pair of the best
// effect with another candidate whose signature stands out of its packing noise is fitted jointly in the
// linearisation (both whitened signatures against the baseline residual, strengths clamped to their ranges); the
// pair with the lowest linearised chi2 is run at that start and refined with real runs by the chord method (the
// step from the linearised signatures applied to the real residual of the best point so far), up to
// max_fit_runs runs or a step below fit_tol. It is accepted only if its real chi2 beats the single effect's by more
// than the criterion's penalty for one more strength (the same one the single effect paid against no effect).
void ClosureAnalysis::fit_pair(ClosureResult& res, const Eigen::MatrixXd& A, const Eigen::VectorXd& w0, double pen,
                               double zs, const EffectSpec& first) {
  auto column = [&](const std::string& name) {
    for (size_t j = 0; j < setup_.effects.size(); ++j) if (setup_.effects[j].name == name) return static_cast<int>(j);
    return -1;
  };
  const int i1 = column(first.name);
  auto clamp = [](double s, const EffectSpec& e) { return std::min(e.max, std::max(e.min, s)); };
  auto solve = [&](int j, const Eigen::VectorXd& w, Eigen::Vector2d start) {
    Eigen::MatrixXd M(A.rows(), 2);
    M.col(0) = A.col(i1);
    M.col(1) = A.col(j);
    Eigen::Vector2d s = start + M.colPivHouseholderQr().solve(w);
    return Eigen::Vector2d(clamp(s[0], first), clamp(s[1], setup_.effects[j]));
  };
  int best_j = -1;
  double best_lin = 1e300;
  Eigen::Vector2d s_lin;
  std::string refused;
  for (const auto& c : res.candidates) {
    const int j = column(c.name);
    if (j == i1 || c.signature_snr < setup_.search.signature_snr_min) continue;
    Eigen::Vector2d s = solve(j, w0, Eigen::Vector2d::Zero());
    Eigen::MatrixXd M(A.rows(), 2);
    M.col(0) = A.col(i1);
    M.col(1) = A.col(j);
    // the second strength must stand out of packing scatter as a single effect's must: the same guard and factor
    if (!stands_out(s[1], c.s_pack, c.s_std, zs)) {
      refused += std::string(refused.empty() ? "" : "; ") + c.name + " " + format_number(s[1]) + " against " +
                 format_number(zs) + " x " + format_number(std::max(c.s_pack, c.s_std));
      continue;
    }
    const double chi2_lin = (w0 - M * s).squaredNorm();
    if (chi2_lin < best_lin) { best_lin = chi2_lin; best_j = j; s_lin = s; }
  }
  const std::string refused_note =
      refused.empty() ? std::string() : "; refused by the strength guard (linearised joint strength): " + refused;
  if (best_j < 0) {
    res.pair_message = "no second candidate stands out of its packing scatter jointly with " + first.name + refused_note;
    return;
  }
  const EffectSpec& second = setup_.effects[best_j];
  res.pair_tried = second.name;
  const Eigen::VectorXd d = cmp_->data_vector();
  Eigen::Vector2d s = s_lin, s_best = s_lin;
  double chi2_best = 1e300;
  Prediction p_best;
  for (int it = 0; it <= setup_.search.max_fit_runs; ++it) {
    std::fprintf(stderr, "closure: pair %s = %g, %s = %g\n", first.var.c_str(), s[0], second.var.c_str(), s[1]);
    Prediction p = predict({{first.var, s[0]}, {second.var, s[1]}});
    const double c2 = chi2(p);
    res.pair_points.push_back({s[0], s[1], c2});
    if (c2 < chi2_best) { chi2_best = c2; s_best = s; p_best = p; }
    // chord step from the best point: the linearised signatures applied to its real residual
    Eigen::Vector2d next = solve(best_j, whiten(d - p_best.mean), s_best);
    bool seen = false;
    for (const auto& q : res.pair_points)
      seen |= std::abs(q.s1 - next[0]) <= setup_.search.fit_tol * std::max(std::abs(s_best[0]), 1e-12) &&
              std::abs(q.s2 - next[1]) <= setup_.search.fit_tol * std::max(std::abs(s_best[1]), 1e-12);
    if (seen) break;
    s = next;
  }
  if (res.chi2_after - chi2_best <= pen) {
    res.pair_message = first.name + " with " + second.name + " (chi2 " + format_number(chi2_best) +
                       ") does not beat " + first.name + " alone (chi2 " + format_number(res.chi2_after) +
                       ") by more than the penalty " + format_number(pen) + " of one more strength: not added" +
                       refused_note;
    return;
  }
  res.pair_message = first.name + " with " + second.name + ": chi2 " + format_number(res.chi2_after) + " -> " +
                     format_number(chi2_best) + ", more than the penalty " + format_number(pen) +
                     " of one more strength: both added" + refused_note;
  res.best = first.name + "+" + second.name;
  res.s_fit = s_best[0];
  res.added = {{first.name, first.var, first.unit, s_best[0]}, {second.name, second.var, second.unit, s_best[1]}};
  res.after = p_best;
  res.chi2_after = chi2_best;
  res.residual_after = d - p_best.mean;
}

double ClosureAnalysis::penalty() const {
  // one extra parameter: AIC adds 2, BIC adds ln(n); and choosing one of M candidates (a prior 1/M on each,
  // against 1 for "no effect") adds 2 ln M, so that trying more candidates does not make a false find likelier
  const double ic = setup_.search.criterion == "AIC" ? 2.0 : std::log(static_cast<double>(cmp_->size()));
  return ic + 2.0 * std::log(std::max<double>(1.0, static_cast<double>(setup_.effects.size())));
}

ClosureResult ClosureAnalysis::run() {
  ClosureResult res;
  std::fprintf(stderr, "closure: model before (%zu packings)\n", setup_.search.seeds.size());
  res.before = predict({});
  build_noise(res.before);
  const Eigen::VectorXd d = cmp_->data_vector();
  const Eigen::VectorXd r0 = d - res.before.mean;
  const Eigen::VectorXd w0 = whiten(r0);
  res.n = static_cast<int>(cmp_->size());
  res.chi2_before = w0.squaredNorm();
  res.noise_limit = res.n + setup_.search.noise_z * std::sqrt(2.0 * res.n);
  res.sigma_total = sigma_total_;
  res.residual_before = r0;
  const double pen = penalty();

  // signatures from real runs on the same packings (common random numbers: the packing noise cancels)
  Eigen::MatrixXd A(cmp_->size(), setup_.effects.size());
  std::map<std::string, Prediction> probe_predictions;
  for (size_t j = 0; j < setup_.effects.size(); ++j) {
    const auto& ef = setup_.effects[j];
    std::fprintf(stderr, "closure: signature of %s (%s = %g)\n", ef.name.c_str(), ef.var.c_str(), ef.probe);
    Prediction pj = predict({{ef.var, ef.probe}});
    Candidate c;
    c.name = ef.name;
    c.var = ef.var;
    c.unit = ef.unit;
    c.probe = ef.probe;
    c.signature = (pj.mean - res.before.mean) / ef.probe;
    double noise2 = 0;
    for (size_t k = 0; k < pj.per_seed.size(); ++k) {
      Eigen::VectorXd dk = (pj.per_seed[k] - res.before.per_seed[k]) / ef.probe - c.signature;
      noise2 += whiten(dk).squaredNorm();
    }
    const double K = static_cast<double>(pj.per_seed.size());
    noise2 /= (K - 1.0) * K;   // variance of the mean signature
    Eigen::VectorXd a = whiten(c.signature);
    A.col(j) = a;
    c.signature_snr = a.norm() / std::sqrt(std::max(noise2, 1e-300));
    double s = a.squaredNorm() > 0 ? a.dot(w0) / a.squaredNorm() : 0.0;
    c.s_lin = std::min(ef.max, std::max(ef.min, s));
    c.s_std = a.norm() > 0 ? 1.0 / a.norm() : INFINITY;
    {
      // Leave-one-out: baseline packing k taken as "data", the others' mean as the model, strength fitted with
      // diagonal weights. (Whitening with the sample covariance would hide exactly these deviations: they span
      // it. A packing the tool has not seen deviates outside that span too, so the diagonal metric is used.)
      Eigen::VectorXd ad = c.signature.cwiseQuotient(sigma_total_);
      double sum2 = 0;
      for (size_t k = 0; k < K; ++k) {
        Eigen::VectorXd others = (res.before.mean * K - res.before.per_seed[k]) / (K - 1.0);
        Eigen::VectorXd dk = (res.before.per_seed[k] - others).cwiseQuotient(sigma_total_);
        double sk = ad.squaredNorm() > 0 ? ad.dot(dk) / ad.squaredNorm() : 0.0;
        sum2 += sk * sk;
      }
      // one packing about the mean of K-1 others scatters sqrt(K/(K-1)) times more than about the true mean
      c.s_pack = std::sqrt(sum2 / K * (K - 1.0) / K);
    }
    c.chi2_lin = (w0 - a * c.s_lin).squaredNorm();
    c.chi2_probe = chi2(pj);
    probe_predictions[ef.name] = pj;
    c.delta_ic = c.chi2_lin + pen - res.chi2_before;
    res.candidates.push_back(c);
  }
  if (!setup_.effects.empty())
    res.joint_strengths = A.colPivHouseholderQr().solve(w0);
  std::sort(res.candidates.begin(), res.candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.delta_ic < b.delta_ic; });

  res.after = res.before;
  res.chi2_after = res.chi2_before;
  res.residual_after = r0;
  // The linearisation ranks the candidates; the top two with a better criterion than "no effect" are checked with
  // real runs at their linearised strength (a signature from one probe can mislead when the effect is nonlinear),
  // and the better one by real runs is fitted further.
  auto no_effect = [&](const std::string& why) {
    if (res.chi2_before <= res.noise_limit) {
      res.verdict = "no_effect_needed";
      res.message = why + "; the residual is within data uncertainty and DEM scatter (chi2 " +
                    format_number(res.chi2_before) + " <= " + format_number(res.noise_limit) + "): no effect added";
    } else {
      res.verdict = "unexplained";
      res.message = why + "; the residual (chi2 " + format_number(res.chi2_before) + " > noise level " +
                    format_number(res.noise_limit) + ") stays unexplained: see its shape in the figure";
    }
    return res;
  };
  // A residual already within noise needs nothing: any candidate would fit noise (data scatter and the unseen
  // packing), however much it lowers the criterion. The signatures above stay in the report for the record.
  // The packing-equivalent strength is a scale estimated from K packings (K - 1 degrees of freedom), so the
  // guard "|strength| > z x s_pack" takes the Student-t quantile with the normal z's two-sided confidence
  // (z = 2: 95.4 %; K = 3 gives 4.53, K = 5 gives 2.87): with K = 3 a single unseen packing otherwise passes
  // for an effect (measured: 300 particles, a no-effect control "explained" by rolling friction at 3.9 s_pack).
  const double zs = student_t_like_normal(setup_.search.strength_z, static_cast<int>(setup_.search.seeds.size()) - 1);
  if (res.chi2_before <= res.noise_limit) {
    shape_test(res, zs);
    return no_effect("no effect is added to a residual within noise");
  }
  std::vector<size_t> top;
  res.strength_factor = zs;
  for (size_t i = 0; i < res.candidates.size() && top.size() < 2; ++i)
    if (res.candidates[i].delta_ic < 0.0 && res.candidates[i].signature_snr >= setup_.search.signature_snr_min &&
        stands_out(res.candidates[i].s_lin, res.candidates[i].s_pack, res.candidates[i].s_std, zs))
      top.push_back(i);
  if (top.empty())
    return no_effect("no candidate explains more of the residual than DEM scatter would (criterion, and strength "
                     "above " + format_number(zs) + " x its packing-equivalent strength, signature/noise >= " +
                     format_number(setup_.search.signature_snr_min) + ")");
  std::map<std::string, std::vector<FitPoint>> cand_pts;
  std::map<std::string, std::map<double, Prediction>> cand_preds;
  size_t best_i = top[0];
  double best_chi2 = 1e300;
  for (size_t i : top) {
    Candidate& c = res.candidates[i];
    auto& pts = cand_pts[c.name];
    pts = {{0.0, res.chi2_before}, {c.probe, c.chi2_probe}};
    cand_preds[c.name][c.probe] = probe_predictions.at(c.name);
    if (c.s_lin != 0.0 && std::abs(c.s_lin - c.probe) > 1e-9 * std::abs(c.probe)) {
      std::fprintf(stderr, "closure: check %s = %g\n", c.var.c_str(), c.s_lin);
      Prediction p = predict({{c.var, c.s_lin}});
      pts.push_back({c.s_lin, chi2(p)});
      cand_preds[c.name][c.s_lin] = p;
    }
    for (const auto& p : pts)
      if (p.s != 0.0 && p.chi2 < best_chi2) { best_chi2 = p.chi2; best_i = i; }
  }
  if (res.chi2_before - best_chi2 <= pen)
    return no_effect("real runs with the favoured candidates (" + res.candidates[top[0]].name +
                     (top.size() > 1 ? ", " + res.candidates[top[1]].name : std::string()) +
                     ") do not lower chi2 by more than the criterion's penalty");
  // the chosen candidate goes first in the ranking
  if (best_i != 0) std::swap(res.candidates[0], res.candidates[best_i]);
  const Candidate& best = res.candidates.front();
  const EffectSpec* ef = nullptr;
  for (const auto& e : setup_.effects) if (e.name == best.name) ef = &e;
  std::vector<FitPoint> pts = cand_pts.at(best.name);
  std::map<double, Prediction> preds = cand_preds.at(best.name);
  // parabolas through the three best real chi2 values, within the effect's range; the vertex of the last one is run
  // even when it is within fit_tol of a point already run if the residual is still above noise: a second effect
  // is only tried against the single one at its real best (with max_effects 2)
  bool polish = false;
  for (int it = 0; it < setup_.search.max_fit_runs + 1 && pts.size() >= 3; ++it) {
    std::vector<FitPoint> q = pts;
    std::sort(q.begin(), q.end(), [](const FitPoint& a, const FitPoint& b) { return a.chi2 < b.chi2; });
    const double x1 = q[0].s, x2 = q[1].s, x3 = q[2].s, y1 = q[0].chi2, y2 = q[1].chi2, y3 = q[2].chi2;
    const double den = (x1 - x2) * (x1 - x3) * (x2 - x3);
    const double a = (x3 * (y2 - y1) + x2 * (y1 - y3) + x1 * (y3 - y2)) / den;
    const double b = (x3 * x3 * (y1 - y2) + x2 * x2 * (y3 - y1) + x1 * x1 * (y2 - y3)) / den;
    double cand = a > 0 ? -b / (2 * a) : q[0].s + (q[0].s - q[1].s);   // not convex: step past the best
    double lo = std::min({x1, x2, x3}), hi = std::max({x1, x2, x3}), span = hi - lo;
    cand = std::min(std::max(cand, lo - span), hi + span);   // trust region: one bracket width outside
    cand = std::min(ef->max, std::max(ef->min, cand));
    bool seen = false;
    for (const auto& p : pts)
      seen |= std::abs(p.s - cand) <= setup_.search.fit_tol * std::max(std::abs(q[0].s), 1e-12);
    if (cand == 0.0 || polish) break;
    if (seen || it == setup_.search.max_fit_runs) {   // converged (the next point is nearly one already run)
      const double best_chi2 = q[0].chi2;
      bool exact = false;
      for (const auto& p : pts) exact |= std::abs(p.s - cand) <= 1e-9 * std::max(std::abs(cand), 1e-12);
      if (best_chi2 <= res.noise_limit || exact || setup_.effects.size() < 2 || setup_.search.max_effects < 2) break;
      polish = true;
    }
    std::fprintf(stderr, "closure: fit %s = %g\n", best.var.c_str(), cand);
    Prediction p = predict({{best.var, cand}});
    pts.push_back({cand, chi2(p)});
    preds[cand] = p;
  }
  auto bp = std::min_element(pts.begin(), pts.end(),
                             [](const FitPoint& a, const FitPoint& b) { return a.chi2 < b.chi2; });
  res.fit_points = pts;
  res.best = best.name;
  res.s_fit = bp->s;
  res.after = preds.at(bp->s);
  res.chi2_after = bp->chi2;
  res.residual_after = d - res.after.mean;
  res.added = {{best.name, best.var, best.unit, res.s_fit}};
  res.chi2_single = res.chi2_after;
  if (res.chi2_after > res.noise_limit && setup_.search.max_effects >= 2) fit_pair(res, A, w0, pen, zs, *ef);
  expected_warnings(res);
  std::string what = best.name + " at " + format_number(res.s_fit) + " " + best.unit;
  if (res.added.size() == 2)
    what += " with " + res.added[1].name + " at " + format_number(res.added[1].strength) + " " + res.added[1].unit;
  if (res.chi2_after <= res.noise_limit) {
    res.verdict = "explained";
    res.message = what + " bring" + (res.added.size() == 2 ? "" : "s") +
                  " the residual within data uncertainty and DEM scatter";
  } else {
    res.verdict = "partly_explained";
    res.message = what + " lower" + (res.added.size() == 2 ? "" : "s") + " chi2 from " +
                  format_number(res.chi2_before) + " to " + format_number(res.chi2_after) +
                  ", still above the noise level " + format_number(res.noise_limit) + ": the rest is unexplained";
  }
  return res;
}

}  // namespace closure
