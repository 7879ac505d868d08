#include "csv_table.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "closure_error.h"
#include "trim.h"

namespace closure {
namespace {

std::vector<std::string> split_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

}  // namespace

int CsvTable::column(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  std::string have;
  for (const auto& c : columns) have += (have.empty() ? "" : ", ") + c;
  throw ClosureError(file + ": missing column '" + name + "' (columns present: " + have + ")");
}

std::vector<double> CsvTable::values(const std::string& name) const {
  int c = column(name);
  std::vector<double> v;
  v.reserve(rows.size());
  for (const auto& r : rows) v.push_back(r[c]);
  return v;
}

CsvTable read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ClosureError(path + ": cannot open the file");
  CsvTable t;
  t.file = path;
  std::string line;
  int lineno = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++lineno;
    std::string s = trim(line);
    if (s.empty()) continue;
    if (s[0] == '#') {
      t.comments.push_back(trim(s.substr(1)));
      continue;
    }
    auto cells = split_cells(s);
    if (!have_header) {
      for (size_t i = 0; i < cells.size(); ++i) {
        if (cells[i].empty())
          throw ClosureError(path + ":" + std::to_string(lineno) + ": header column " + std::to_string(i + 1) +
                             " has no name");
        t.columns.push_back(cells[i]);
      }
      have_header = true;
      continue;
    }
    if (cells.size() != t.columns.size())
      throw ClosureError(path + ":" + std::to_string(lineno) + ": " + std::to_string(cells.size()) +
                         " cells, the header has " + std::to_string(t.columns.size()));
    std::vector<double> row(cells.size());
    for (size_t i = 0; i < cells.size(); ++i) {
      if (cells[i].empty()) {
        row[i] = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      char* end = nullptr;
      row[i] = std::strtod(cells[i].c_str(), &end);
      if (end == cells[i].c_str() || *end != '\0' || !std::isfinite(row[i]))
        throw ClosureError(path + ":" + std::to_string(lineno) + ": column '" + t.columns[i] +
                           "': not a finite number: '" + cells[i] + "'");
    }
    t.rows.push_back(row);
    t.row_line.push_back(lineno);
  }
  if (!have_header) throw ClosureError(path + ": no header line (a comma-separated list of column names)");
  if (t.rows.empty()) throw ClosureError(path + ": header but no data rows");
  return t;
}

void require_nondecreasing(const CsvTable& t, const std::string& name) {
  int c = t.column(name);
  double last = -std::numeric_limits<double>::infinity();
  int last_line = 0;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    double x = t.rows[r][c];
    if (std::isnan(x)) {
      throw ClosureError(t.file + ":" + std::to_string(t.row_line[r]) + ": column '" + name +
                         "' (the abscissa) is empty");
    }
    if (x < last)
      throw ClosureError(t.file + ":" + std::to_string(t.row_line[r]) + ": column '" + name +
                         "' (the abscissa) decreases: " + std::to_string(x) + " after " + std::to_string(last) +
                         " on line " + std::to_string(last_line) + "; it must not decrease");
    last = x;
    last_line = t.row_line[r];
  }
}

std::map<std::string, std::string> declared_units(const CsvTable& t) {
  for (const auto& c : t.comments) {
    if (c.rfind("columns:", 0) != 0) continue;
    std::string body = c.substr(8);
    std::vector<std::string> parts;
    std::string part;
    std::istringstream in(body);
    while (std::getline(in, part, ';')) parts.push_back(part);
    if (parts.size() != t.columns.size())
      throw ClosureError(t.file + ": the '# columns:' units header lists " + std::to_string(parts.size()) +
                         " columns separated by ';', the table has " + std::to_string(t.columns.size()));
    std::map<std::string, std::string> units;
    for (size_t i = 0; i < parts.size(); ++i) {
      // the first "[...]" of the part (found by hand: std::regex recurses per character and overflows the stack
      // on a long part)
      const size_t a = parts[i].find('[');
      const size_t b = a == std::string::npos ? a : parts[i].find(']', a + 1);
      if (b == std::string::npos)
        throw ClosureError(t.file + ": the '# columns:' units header gives no [unit] for column " +
                           std::to_string(i + 1) + " ('" + t.columns[i] + "'): '" + trim(parts[i]) + "'");
      units[t.columns[i]] = trim(parts[i].substr(a + 1, b - a - 1));
    }
    return units;
  }
  throw ClosureError(t.file + ": missing units header: a comment line '# columns: name [unit]; name [unit]; ...'"
                     " giving the unit of each column in order");
}

}  // namespace closure
