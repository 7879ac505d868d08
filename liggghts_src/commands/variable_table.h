// The variable tables of dspile's inputs (inputs/checks/*.vars, doc/check_variables.md): reading a table and
// checking one value against one row. No LIGGGHTS here: the command check_variables (check_variables.h) feeds it
// the values of LIGGGHTS' variables.
#ifndef DSPILE_VARIABLE_TABLE_H
#define DSPILE_VARIABLE_TABLE_H

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace dspile {
namespace vartable {

// One row: `name type allowed where meaning...` (doc/check_variables.md).
struct Row {
  std::string name;
  std::string type;     // real | int | prime | enum | string | dir | file | outfile | exe
  std::string allowed;  // range, values, pattern, ... as written in the table
  std::string where;    // the file that declares the variable, relative to the inputs folder
  std::string meaning;  // the rest of the line (may be empty)
  int line = 0;
};

struct Table {
  std::string path;
  std::vector<Row> rows;
  const Row *find(const std::string &name) const;
};

// Parses a table's text. Throws std::runtime_error("PATH line N: what is wrong") on a malformed row
// (unknown type, bad range, duplicate name, ...).
Table parse_table(const std::string &text, const std::string &path);

// The current value of another variable (for ${name} in file templates), or nothing if it is not defined.
using Lookup = std::function<std::optional<std::string>(const std::string &)>;

// Checks `value` against `row`. Returns true if it is allowed. Always sets `allowed` to the description of what
// the row allows (for the error message), e.g. "a number, d_end > 0 (m, final head displacement)".
bool check_value(const Row &row, const std::string &value, const Lookup &lookup, std::string &allowed);

// Strict number parsing: the whole string must be the number (no blanks, no trailing characters); a real must be
// finite.
bool parse_real(const std::string &s, double &v);
bool parse_int(const std::string &s, long long &v);

// The row names closest to `name` (edit distance at most 2), for "did you mean ...?".
std::vector<std::string> similar_names(const Table &table, const std::string &name);

}  // namespace vartable
}  // namespace dspile

#endif
