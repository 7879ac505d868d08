#include "measured_data.h"

#include <cmath>
#include <algorithm>
#include <cctype>
#include <cstdlib>

#include "closure_error.h"

namespace closure {
namespace {

// "<label> +-VALUE" anywhere in the comments (e.g. "stress ratio +-0.05"): the label (any case), blanks, "+-",
// blanks, an unsigned number. Scanned by hand: std::regex recurses per character and overflows the stack on a
// long comment.
double sigma_from_comments(const CsvTable& t, const std::string& label) {
  auto lower = [](std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  };
  const std::string want = lower(label);
  auto digits = [](const std::string& s, size_t i) {
    size_t j = i;
    while (j < s.size() && std::isdigit(static_cast<unsigned char>(s[j]))) ++j;
    return j;
  };
  for (const auto& comment : t.comments) {
    const std::string c = lower(comment);
    for (size_t at = c.find(want); at != std::string::npos; at = c.find(want, at + 1)) {
      size_t i = at + want.size();
      while (i < c.size() && std::isspace(static_cast<unsigned char>(c[i]))) ++i;
      if (c.compare(i, 2, "+-") != 0) continue;
      i += 2;
      while (i < c.size() && std::isspace(static_cast<unsigned char>(c[i]))) ++i;
      // [0-9]*\.?[0-9]+([eE][-+]?[0-9]+)?
      const size_t start = i;
      size_t j = digits(c, i);
      if (j < c.size() && c[j] == '.') j = digits(c, j + 1);
      if (j == start || (j == start + 1 && c[start] == '.')) continue;
      if (j < c.size() && c[j] == 'e') {
        size_t k = j + 1;
        if (k < c.size() && (c[k] == '+' || c[k] == '-')) ++k;
        if (digits(c, k) > k) j = digits(c, k);
      }
      const std::string text = c.substr(start, j - start);
      const double v = std::strtod(text.c_str(), nullptr);
      if (!std::isfinite(v))
        throw ClosureError(t.file + ": the uncertainty '" + label + " +-" + text.substr(0, 40) +
                           (text.size() > 40 ? "..." : "") + "' in the '#' comment lines is not a finite number");
      return v;
    }
  }
  throw ClosureError(t.file + ": no uncertainty '" + label + " +-VALUE' in the '#' comment lines (the set-up's"
                     " sigma_label); give it there or set sigma = VALUE in the set-up's channel");
}

}  // namespace

MeasuredData load_measured(const Setup& setup, const std::string& path) {
  MeasuredData d;
  d.file = path;
  d.table = read_csv(path);
  const auto units = declared_units(d.table);
  auto check_unit = [&](const std::string& col, const std::string& want) {
    d.table.column(col);
    auto it = units.find(col);
    if (it->second != want)
      throw ClosureError(path + ": column '" + col + "' is in [" + it->second + "], the set-up expects [" + want +
                         "]");
  };
  check_unit(setup.abscissa_data, setup.abscissa_unit);
  require_nondecreasing(d.table, setup.abscissa_data);
  d.sigma_x = setup.abscissa_sigma_label.empty() ? setup.abscissa_sigma
                                                 : sigma_from_comments(d.table, setup.abscissa_sigma_label);
  const int cx = d.table.column(setup.abscissa_data);
  for (const auto& ch : setup.channels) {
    check_unit(ch.data_column, ch.unit);
    ChannelPoints p;
    p.name = ch.name;
    p.sigma = ch.sigma >= 0.0 ? ch.sigma : sigma_from_comments(d.table, ch.sigma_label);
    const int cy = d.table.column(ch.data_column);
    for (size_t r = 0; r < d.table.rows.size(); ++r) {
      double y = d.table.rows[r][cy];
      if (std::isnan(y)) continue;   // this row carries another channel
      p.x.push_back(d.table.rows[r][cx]);
      p.y.push_back(y);
      p.line.push_back(d.table.row_line[r]);
    }
    if (p.x.size() < 3)
      throw ClosureError(path + ": column '" + ch.data_column + "' has " + std::to_string(p.x.size()) +
                         " values; the comparison needs at least 3");
    d.channels.push_back(p);
  }
  return d;
}

double Curve::at(double xq) const {
  if (xq <= x.front()) return y.front();
  if (xq >= x.back()) return y.back();
  size_t hi = std::upper_bound(x.begin(), x.end(), xq) - x.begin();
  size_t lo = hi - 1;
  double t = (xq - x[lo]) / (x[hi] - x[lo]);
  return y[lo] + t * (y[hi] - y[lo]);
}

double Curve::slope_at(double xq) const {
  if (x.size() < 2) return 0.0;
  size_t hi = std::upper_bound(x.begin(), x.end(), xq) - x.begin();
  if (hi == 0) hi = 1;
  if (hi >= x.size()) hi = x.size() - 1;
  size_t lo = hi - 1;
  size_t a = lo > 0 ? lo - 1 : lo, b = hi + 1 < x.size() ? hi + 1 : hi;
  return (y[b] - y[a]) / (x[b] - x[a]);
}

Curve sim_curve(const CsvTable& t, const std::string& x_column, const std::string& y_column) {
  const int cx = t.column(x_column), cy = t.column(y_column);
  Curve c;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    double x = t.rows[r][cx], y = t.rows[r][cy];
    if (std::isnan(x) || std::isnan(y)) continue;
    if (!c.x.empty() && x < c.x.back())
      throw ClosureError(t.file + ":" + std::to_string(t.row_line[r]) + ": column '" + x_column +
                         "' (the abscissa) decreases: " + std::to_string(x) + " after " + std::to_string(c.x.back()));
    if (!c.x.empty() && x == c.x.back()) { c.y.back() = y; continue; }   // repeated abscissa: keep the last
    c.x.push_back(x);
    c.y.push_back(y);
  }
  if (c.x.size() < 2)
    throw ClosureError(t.file + ": fewer than two rows with both '" + x_column + "' and '" + y_column + "'");
  return c;
}

}  // namespace closure
