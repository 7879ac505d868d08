// Writes the closure result: JSON (machine-readable), a Markdown table (for people and commits), the curves
// and residuals as CSV, and the figure (PNG, by the set-up's python3-matplotlib script).
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "closure_analysis.h"

namespace closure {

// Insertion-ordered, so the report's keys read in the order they are written.
using Json = nlohmann::ordered_json;

struct ReportContext {
  std::string tool_command;     // how the report was made
  std::string data_file;
  double wall_seconds = 0;
  int runs_done = 0, runs_reused = 0;
  Json extra = Json::object();  // more top-level keys of the JSON report, e.g. the validation truth and checks
  std::string extra_markdown;
};

void write_report(const std::string& out_dir, const Setup& setup, const MeasuredData& data,
                  const ClosureAnalysis& analysis, const ClosureResult& res, const ReportContext& ctx);

// JSON files written by nlohmann::json (closure_report.json, truth.json); throws ClosureError if unwritable.
void write_json(const std::string& path, const Json& j);

// `mkdir -p` without a shell: creates dir and its parents; throws ClosureError if it is not a folder after.
void make_folder(const std::string& dir);

}  // namespace closure
