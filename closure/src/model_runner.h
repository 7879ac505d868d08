// Runs the model through lmp, side by side (a pool of `jobs` runs), each run in its own cache folder keyed by
// the hash of its inputs, its -var values other than those at the inputs' own defaults (a catalog effect at
// strength 0 is the run without it), its seed and the lmp binary. A folder is only published (renamed to
// its key) when the run ended well and wrote its output, so a killed or failed run is never reused.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "csv_table.h"
#include "setup_config.h"

namespace closure {

struct RunRequest {
  std::map<std::string, std::string> vars;   // every -var of the run (params, seed, effect strengths)
};

struct RunResult {
  CsvTable table;
  std::string folder;
  bool cached = false;
};

class ModelRunner {
 public:
  ModelRunner(const Setup& setup, std::string cache_root, int jobs);
  // Runs (or reuses) all requests; results in request order. Throws on the first failed run with its log tail.
  std::vector<RunResult> run(const std::vector<RunRequest>& requests);
  // Request for one packing with the given effect strengths (names are the effects' variables).
  RunRequest request(long seed, const std::map<std::string, double>& strengths) const;
  // The run that prepares the packing of request r (set-ups with prepare_output; model_runner.cpp says which
  // variables it carries).
  RunRequest preparation_of(const RunRequest& r) const;
  int runs_done() const { return runs_done_; }
  int runs_reused() const { return runs_reused_; }
  double seconds_in_runs() const { return seconds_in_runs_; }

 private:
  std::string binaries_hash() const;
  std::string key(const RunRequest& r) const;
  std::string command(const RunRequest& r, const std::string& out_dir) const;
  // check_file: the file a good run must leave; parse: read it as the run's CSV table
  RunResult run_one(const RunRequest& r, const std::string& check_file, bool parse);
  std::vector<RunResult> run_pool(const std::vector<RunRequest>& requests, const std::string& check_file,
                                  bool parse);

  const Setup& setup_;
  std::string cache_root_;
  int jobs_;
  std::string binary_hash_;
  int runs_done_ = 0, runs_reused_ = 0;
  double seconds_in_runs_ = 0.0;
};

std::string format_number(double v);

// s in single quotes for /bin/sh, its own single quotes escaped: a path with spaces or quotes stays one word.
std::string shell_quote(const std::string& s);

}  // namespace closure
