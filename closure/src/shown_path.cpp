#include "shown_path.h"

#include <filesystem>

namespace closure {
namespace {

namespace fs = std::filesystem;

// "" when p lies outside the working directory
std::string inside_working_directory(const std::string& p) {
  std::error_code ec;
  const fs::path cwd = fs::current_path(ec);
  if (ec) return "";
  // canonical where the path exists: the set-up's paths are realpath()s, and so is the working directory
  fs::path abs = fs::weakly_canonical(fs::absolute(p, ec), ec);
  if (ec) abs = fs::absolute(p).lexically_normal();
  const fs::path rel = abs.lexically_relative(cwd);
  if (rel.empty() || *rel.begin() == "..") return "";
  return rel.string();
}

}  // namespace

std::string shown_path(const std::string& p) {
  if (p.empty() || p[0] != '/') return p;
  const std::string rel = inside_working_directory(p);
  return rel.empty() ? p : rel;
}

std::string shown_value(const std::string& v) {
  if (!v.empty() && v[0] == '/') return shown_path(v);
  const size_t eq = v.find('=');
  if (eq != std::string::npos && eq + 1 < v.size() && v[eq + 1] == '/')
    return v.substr(0, eq + 1) + shown_path(v.substr(eq + 1));
  return v;
}

std::string shown_command_line(int argc, char** argv) {
  std::string line;
  if (argc > 0) {
    const std::string program = argv[0];
    const bool has_folder = program.find('/') != std::string::npos;
    if (!has_folder) line = program;   // found on the PATH
    else {
      const std::string rel = inside_working_directory(program);
      line = !rel.empty() ? rel : program[0] == '/' ? "build/closure/dspile-closure" : program;
    }
  }
  for (int i = 1; i < argc; ++i) line += " " + shown_value(argv[i]);
  return line;
}

}  // namespace closure
