// The closure tool's one notion of white space around a value, for the set-up file's lines and the CSV cells.
#pragma once
#include <string>

namespace closure {

// `s` without its leading and trailing blanks, tabs and line ends ("" when nothing else is left).
inline std::string trim(const std::string& s) {
  size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  size_t b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

}  // namespace closure
