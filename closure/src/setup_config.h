// The model set-up file of the closure tool: an INI-like text, '[type name]' sections of 'key = value' lines.
// It says how to run the model (command template, parameters), which output columns are compared with which
// measured columns (channels), which scalar features are compared, and the catalog of candidate effects.
// See doc/closure.md for every key.
#pragma once
#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace closure {

struct ConfigSection {
  std::string type;   // model, params, channel, feature, effect, search
  std::string name;   // second word of the header ("" if none)
  int line = 0;
  std::map<std::string, std::string> values;
  std::map<std::string, int> value_line;
};

struct ConfigFile {
  std::string file;
  std::vector<ConfigSection> sections;
};

ConfigFile read_config(const std::string& path);

struct ChannelSpec {
  std::string name;
  std::string sim_column, data_column;
  std::string unit;            // required unit of the data column (from its '# columns:' header)
  double sigma = -1.0;         // data uncertainty (absolute); <0: read from the data header by sigma_label
  std::string sigma_label;     // phrase before "+-VALUE" in the data's comments
};

struct FeatureSpec {
  std::string name;
  std::string kind;       // max_angle, argmax, angle_at, max_dilatancy, initial_slope, value_at
  std::string channel;
  double x = 0.0;         // angle_at / value_at: abscissa (<0 = end of the compared range); initial_slope: x_max
  std::string unit;
};

struct EffectSpec {
  std::string name;
  std::string var;          // lmp variable carrying the strength
  double probe = 0.0;       // strength of the signature runs
  double min = 0.0, max = 1e300;  // physical range of the strength
  std::string unit;
  std::string physics;      // one line; the full text is in doc/closure.md
  // "shear" (default): acts after the preparation, so all strengths share a seed's packing; "preparation": acts
  // while the packing is made (e.g. the initial density), so its variable goes to the preparation run
  // (ModelRunner::preparation_of) and each strength gets its own packings
  std::string stage = "shear";
  // physically expected strength for the data's specimen (optional; NaN = not given) and why: a fit outside it
  // gets a warning in the report (ClosureResult::warnings)
  double expected_min = NAN, expected_max = NAN;
  std::string expected_source;
};

struct SearchSpec {
  std::vector<long> seeds;        // packings for the model and its DEM scatter (common to all candidates)
  int max_fit_runs = 3;           // real-run evaluations in the strength fit after the linearised estimate
  double fit_tol = 0.05;          // relative change of the strength that ends the fit
  double noise_z = 2.0;           // chi2 <= n + z sqrt(2n) counts as "within noise"
  std::string criterion = "BIC";  // AIC or BIC
  int scatter_window = 2;         // DEM variance smoothed over +-window points of a channel
  double signature_snr_min = 3.0; // a signature hardly above its packing noise explains nothing
  double strength_z = 2.0;        // an effect needs |strength| > strength_z x its packing-equivalent strength
  double shrinkage = 0.5;         // weight of the smoothed diagonal in the DEM covariance (rest: sample cov.)
  int max_effects = 1;            // 2: a pair fitted jointly when the best single effect leaves the residual above
                                  // noise (off by default: doc/closure.md, a false second effect on the fake model)
};

struct Setup {
  std::string file;
  std::string name;
  std::string command;                 // template with ${var} placeholders
  std::string abscissa_sim, abscissa_data, abscissa_unit;
  double abscissa_sigma = 0.0;
  std::string abscissa_sigma_label;
  std::string output_file;             // relative to the run folder
  std::vector<std::string> hashed_inputs;  // files whose content (and includes) keys the cache
  std::vector<std::string> hashed_binaries;  // further programs the model runs (e.g. the shellfe partner): their
                                             // bytes key the cache, as lmp's do
  std::string include_root_var;        // variable that ${...}-prefixes include paths (e.g. inputs)
  std::string lmp_binary;
  std::string python;
  std::string plot_script;
  std::string data_file;               // default measured data
  // optional preparation stage, run once per packing and shared by all runs on it (the model's command with
  // prepare_overrides; it must write prepare_output); the runs then get prepare_pass, where ${prepared} is the
  // path of that output
  std::map<std::string, std::string> prepare_overrides, prepare_pass;
  std::string prepare_output;
  std::map<std::string, std::string> params;  // fixed model parameters (-var values)
  std::vector<ChannelSpec> channels;
  std::vector<FeatureSpec> features;
  std::vector<EffectSpec> effects;
  SearchSpec search;
};

// Reads and checks a set-up; relative paths are taken from the set-up file's folder; ${VAR} in path values
// may refer to environment variables (e.g. ${DSPILE_LMP}); unknown keys and missing required keys are errors.
Setup load_setup(const std::string& path, const std::map<std::string, std::string>& overrides);

}  // namespace closure
