// Paths as the reports and the predictions' headers name them. Reports are committed (results/closure/), so they
// must not name the folders of the machine that made them: a path inside the working directory (the repository
// top, where the tool is run from: doc/closure.md) is written relative to it; a path outside it is written as
// given. The runs themselves keep absolute paths (they start in their own cache folders).
#pragma once
#include <string>

namespace closure {

// `p` relative to the working directory if it lies inside it, else `p` unchanged.
std::string shown_path(const std::string& p);

// A command-line argument or a parameter value: an absolute path, or KEY=an absolute path (--set lmp=PATH),
// through shown_path; anything else unchanged.
std::string shown_value(const std::string& v);

// The tool's command line as it would be typed at the working directory: the arguments through shown_value and
// the program, when it lies outside the working directory, named by where scripts/build.sh puts it
// (build/closure/dspile-closure).
std::string shown_command_line(int argc, char** argv);

}  // namespace closure
