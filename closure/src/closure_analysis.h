// The closure loop: model before (baseline over common packings), DEM scatter as a noise model, residual,
// signatures of the candidate effects, linearised explanation and ranking by an information criterion, real-run
// fit of the best candidate's strength, error after, verdict.
#pragma once
#include <Eigen/Dense>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "comparison.h"
#include "measured_data.h"
#include "model_runner.h"
#include "setup_config.h"

namespace closure {

struct Prediction {
  std::map<std::string, double> strengths;   // effect variable -> strength (absent = 0)
  std::vector<Eigen::VectorXd> per_seed;
  Eigen::VectorXd mean;
  std::vector<Curve> mean_curves;             // per channel, on a fine abscissa grid (for the figure)
};

struct Candidate {
  std::string name, var, unit;
  double probe = 0;
  Eigen::VectorXd signature;        // d(model)/d(strength), from the probe runs with common packings
  double signature_snr = 0;         // |signature| / |its DEM noise| in the whitened norm
  double s_lin = 0;                 // linearised least-squares strength (clamped to its range)
  double s_std = 0;                 // its standard error from the noise model, 1 / |whitened signature|
  double s_pack = 0;                // packing-equivalent strength: RMS of the strengths fitted to each baseline
                                    // packing against the mean of the others (what packing scatter alone gives)
  double chi2_lin = 0;              // chi2 predicted by the linearisation at s_lin
  double chi2_probe = 0;            // chi2 of the real probe runs
  double delta_ic = 0;              // IC(candidate) - IC(no effect); negative = better
};

struct FitPoint { double s, chi2; };

struct PairPoint { double s1, s2, chi2; };

struct AddedEffect {
  std::string name, var, unit;
  double strength = 0;
};

// A fitted strength outside the effect's physically expected range for the data's specimen (expected_min/max)
struct ExpectedWarning {
  std::string effect;
  double strength = 0, expected_min = NAN, expected_max = NAN;
  std::string source;   // expected_source: why that range is expected
  std::string text;     // the sentence of the report
};

// The shape of a residual that is within noise in total. The total chi2 has n degrees of freedom; a systematic
// residual along one direction (a few neighbouring points off to the same side) can hide in it. The test asks how
// much of chi2 the best catalog direction removes (linearised, strength within its range): under pure noise that
// drop is chi2 with one degree of freedom, and the best of M directions is taken, so its p-value is M times the
// one-direction tail (Bonferroni). If p is below the two-sided normal tail at noise_z and the strength along that
// direction passes the packing guard (strength_z x its packing-equivalent strength, as a candidate above the noise
// must), the report says that the residual is not noise-like and along which candidate it lies. The verdict stays
// no_effect_needed: an effect is not added to a residual within noise.
struct ShapeTest {
  bool tested = false;
  std::string effect;     // the candidate direction that removes most of chi2
  double chi2_drop = 0;   // chi2 before minus the linearised chi2 along it
  int directions = 0;     // the candidates compared (signature/noise >= signature_snr_min)
  double p = 1;           // Bonferroni-corrected p-value of the drop under pure noise
  double alpha = 0;       // the threshold: two-sided normal tail at noise_z
  bool significant = false;
  std::string text;       // the report's sentence (empty when not significant)
};

struct ClosureResult {
  std::string verdict;              // explained / partly_explained / unexplained / no_effect_needed
  std::string message;
  std::string best;                 // the effect added ("" if none)
  double s_fit = 0;
  std::vector<AddedEffect> added;   // every effect added with its fitted strength (empty if none)
  std::vector<ExpectedWarning> warnings;   // fitted strengths outside their expected range
  std::vector<FitPoint> fit_points; // real-run chi2 along the best candidate's strength
  std::string pair_tried;           // the second effect tried jointly with the best one ("" if none)
  std::vector<PairPoint> pair_points;   // its real-run joint fit (strength of the best, of the second, chi2)
  double chi2_single = 0;           // real-run chi2 of the best single effect (before a pair was accepted)
  std::string pair_message;         // why the pair was or was not accepted
  ShapeTest shape;                  // the shape of a residual within noise (tested only then)
  double chi2_before = 0, chi2_after = 0;
  int n = 0;                        // compared entries
  double noise_limit = 0;           // chi2 counted as noise: n + z sqrt(2n)
  double strength_factor = 0;       // the guard of a strength against packing scatter (single and second effect):
                                    // |s| > factor x max(s_pack, s_std), the Student-t quantile of K-1 dof at z
  std::vector<Candidate> candidates;  // ranked best first
  Eigen::VectorXd joint_strengths;    // all candidates at once (linearised, unconstrained), catalog order
  Prediction before, after;
  Eigen::VectorXd sigma_total;        // diagonal of the noise covariance (for per-entry residual plots)
  Eigen::VectorXd residual_before, residual_after;   // data - model
};

class ClosureAnalysis {
 public:
  ClosureAnalysis(const Setup& setup, const MeasuredData& data, ModelRunner& runner);
  ClosureResult run();
  const Comparison& comparison() const { return *cmp_; }
  // |L^-1 v|^2 with the noise covariance of the analysis (after run()): the chi2 that a change v of the model adds
  double whitened_norm2(const Eigen::VectorXd& v) const { return whiten(v).squaredNorm(); }

 private:
  Prediction predict(const std::map<std::string, double>& strengths);
  void build_noise(const Prediction& base);
  Eigen::VectorXd whiten(const Eigen::VectorXd& v) const;
  double chi2(const Prediction& p) const;
  double penalty() const;
  void expected_warnings(ClosureResult& res) const;
  void shape_test(ClosureResult& res, double strength_factor) const;
  void fit_pair(ClosureResult& res, const Eigen::MatrixXd& A, const Eigen::VectorXd& w0, double pen, double zs,
                const EffectSpec& first);

  const Setup& setup_;
  const MeasuredData& data_;
  ModelRunner& runner_;
  std::unique_ptr<Comparison> cmp_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::VectorXd sigma_total_;
};

}  // namespace closure
