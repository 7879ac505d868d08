// check_variables (check_variables.h, doc/check_variables.md): the input's variables against its table.
#include "check_variables.h"

#include <mpi.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "comm.h"
#include "error.h"
#include "input.h"
#include "liggghts_internals.h"
#include "variable.h"
#include "variable_table.h"


using namespace LAMMPS_NS;
namespace vt = dspile::vartable;

namespace {

// style 0 = index in every LAMMPS / LIGGGHTS version (the first entry of variable.cpp's style enum)
const int kIndexStyle = 0;

// rank 0's string on every rank
void bcast_string(std::string &s, MPI_Comm comm) {
  long n = static_cast<long>(s.size());
  MPI_Bcast(&n, 1, MPI_LONG, 0, comm);
  s.resize(static_cast<size_t>(n));
  if (n > 0) MPI_Bcast(&s[0], static_cast<int>(n), MPI_CHAR, 0, comm);
}

std::optional<std::string> value_of(Variable *variable, const std::string &name) {
  std::vector<char> buf(name.begin(), name.end());
  buf.push_back('\0');
  if (variable->find(buf.data()) < 0) return std::nullopt;
  char *v = variable->retrieve(buf.data());
  if (!v) return std::nullopt;
  return std::string(v);
}

// `record FILE`: one line "NAME VALUE" per variable of the table that is defined, written to FILE.tmp and
// renamed, so that FILE is complete whenever it exists (rank 0 only)
std::string write_record(const std::string &file, const std::vector<std::pair<std::string, std::string>> &values) {
  const std::string tmp = file + ".tmp";
  {
    std::ofstream out(tmp);
    for (const auto &nv : values) out << nv.first << ' ' << nv.second << '\n';
    out.flush();
    if (!out) return "check_variables: cannot write the settings record " + tmp;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) return "check_variables: cannot rename " + tmp + " to " + file + ": " + ec.message();
  return "";
}

// rank 0 reads a record written by write_record; every rank gets name -> value (false everywhere if it cannot
// be read)
bool read_record(const std::string &file, std::map<std::string, std::string> &values, int me, MPI_Comm comm) {
  std::string text;
  int ok = 1;
  if (me == 0) {
    std::ifstream in(file);
    ok = in ? 1 : 0;
    if (in) {
      std::ostringstream ss;
      ss << in.rdbuf();
      text = ss.str();
    }
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, comm);
  if (!ok) return false;
  bcast_string(text, comm);
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const size_t sp = line.find(' ');
    if (sp == std::string::npos) continue;
    values[line.substr(0, sp)] = line.substr(sp + 1);
  }
  return true;
}

std::set<std::string> split_commas(const std::string &list) {
  std::set<std::string> out;
  std::istringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) if (!item.empty()) out.insert(item);
  return out;
}

}  // namespace

void CheckVariables::command(int narg, char **arg) {
  const char *usage = "check_variables TABLE [folder VAR] [unknown error|warn] [record FILE] [same_as FILE] [may_differ A,B,...]";
  if (narg < 1) error->all(FLERR, (std::string("Illegal check_variables command: ") + usage).c_str());
  std::string table_arg = arg[0], folder_var, record_file, same_as_file;
  std::set<std::string> may_differ;
  bool unknown_is_error = true;
  for (int i = 1; i < narg; i += 2) {
    std::string k = arg[i];
    if (i + 1 >= narg) error->all(FLERR, ("Illegal check_variables command: " + k + " needs a value").c_str());
    std::string v = arg[i + 1];
    if (k == "folder") {
      folder_var = v;
    } else if (k == "unknown" && (v == "error" || v == "warn")) {
      unknown_is_error = v == "error";
    } else if (k == "record") {
      record_file = v;
    } else if (k == "same_as") {
      same_as_file = v;
    } else if (k == "may_differ") {
      may_differ = split_commas(v);
    } else {
      error->all(FLERR, ("Illegal check_variables command: '" + k + " " + v +
                         "'; allowed: folder VAR, unknown error|warn, record FILE, same_as FILE, may_differ A,B,...").c_str());
    }
  }

  // in.hload for .../in.hload.vars
  std::string iname = std::filesystem::path(table_arg).filename().string();
  if (iname.size() > 5 && iname.compare(iname.size() - 5, 5, ".vars") == 0) iname.resize(iname.size() - 5);

  std::string path = table_arg, folder;
  if (!folder_var.empty()) {
    std::optional<std::string> f = value_of(input->variable, folder_var);
    if (!f) error->all(FLERR, ("check_variables: folder variable " + folder_var + " is not defined").c_str());
    folder = *f;
    path = folder + "/" + table_arg;
  }

  // rank 0 reads the table; every rank parses the same text
  std::string text, open_error;
  if (comm->me == 0) {
    std::ifstream in(path);
    if (in) {
      std::ostringstream ss;
      ss << in.rdbuf();
      text = ss.str();
    } else if (!folder_var.empty()) {
      open_error = iname + ": variable " + folder_var + " = " + folder + "; allowed: an existing folder holding " +
                   table_arg;
    } else {
      open_error = "check_variables: cannot open the variable table " + path;
    }
  }
  bcast_string(open_error, world);
  if (!open_error.empty()) error->all(FLERR, open_error.c_str());
  bcast_string(text, world);

  vt::Table table;
  try {
    table = vt::parse_table(text, path);
  } catch (const std::exception &e) {
    error->all(FLERR, (std::string("check_variables: ") + e.what()).c_str());
  }

  Variable *variable = input->variable;
  vt::Lookup lookup = [variable](const std::string &n) { return value_of(variable, n); };

  // every rank checks (the values are the same everywhere); rank 0's verdict is the one that counts
  std::vector<std::string> bad, warnings;
  std::vector<std::pair<std::string, std::string>> defined;  // (name, value) of the table's defined variables
  int checked = 0;
  for (const vt::Row &row : table.rows) {
    std::optional<std::string> value = value_of(variable, row.name);
    if (value) defined.emplace_back(row.name, *value);
    if (!value) {
      if (row.where == iname)
        bad.push_back("check_variables: " + path + " line " + std::to_string(row.line) + ": " + row.name +
                      " is declared by " + iname + " (column where) but is not defined when check_variables runs");
      continue;  // declared by a file included later, and not given with -var: its default is set there
    }
    ++checked;
    std::string allowed;
    if (!vt::check_value(row, *value, lookup, allowed))
      bad.push_back(iname + ": variable " + row.name + " = " + *value + "; allowed: " + allowed);
  }

  // index variables (e.g. given with -var) that the table does not list: usually a typing error in the name
  // (the list of defined variables is private in LIGGGHTS 3.8's Variable: liggghts_internals.h)
  int nvar = dspile::internals::variable_count(*variable);
  char **names = dspile::internals::variable_names(*variable);
  int *styles = dspile::internals::variable_styles(*variable);
  for (int i = 0; i < nvar; ++i) {
    if (styles[i] != kIndexStyle || table.find(names[i])) continue;
    std::optional<std::string> value = value_of(variable, names[i]);
    std::string msg = iname + ": variable " + names[i] + " = " + (value ? *value : std::string()) +
                      "; allowed: only the variables of " + iname + " (listed in " + path + ")";
    std::vector<std::string> near = vt::similar_names(table, names[i]);
    if (!near.empty()) {
      msg += "; did you mean ";
      for (size_t k = 0; k < near.size(); ++k) msg += (k ? " or " : "") + near[k];
      msg += "?";
    }
    (unknown_is_error ? bad : warnings).push_back(msg);
  }

  // same_as: a resumed run has the settings of the run that wrote its checkpoint. A variable of the table that is
  // not defined yet (declared by a file the resumed run does not include, e.g. the plates' settings) is defined
  // with the recorded value; one that is defined (a default of the input, or -var) must equal it. (Every rank
  // does the same; rank 0's list of bad values is the one reported.)
  if (!same_as_file.empty()) {
    std::map<std::string, std::string> recorded;
    if (!read_record(same_as_file, recorded, comm->me, world)) {
      bad.push_back("check_variables: cannot read the settings record " + same_as_file +
                    " (written with each checkpoint; is the checkpoint complete?)");
    } else {
      for (const vt::Row &row : table.rows) {
        if (may_differ.count(row.name)) continue;
        std::optional<std::string> now = value_of(variable, row.name);
        auto rec = recorded.find(row.name);
        if (!now && rec != recorded.end()) {
          std::vector<char> n(row.name.begin(), row.name.end()), st{'i', 'n', 'd', 'e', 'x', '\0'},
              v(rec->second.begin(), rec->second.end());
          n.push_back('\0');
          v.push_back('\0');
          char *args[3] = {n.data(), st.data(), v.data()};
          variable->set(3, args);
          continue;
        }
        if (rec == recorded.end()) {
          if (now) bad.push_back(iname + ": variable " + row.name + " = " + *now + "; allowed: not set, as in the run " +
                                 "that wrote " + same_as_file + " (a resumed run keeps its checkpoint's settings)");
        } else if (!now || *now != rec->second) {
          bad.push_back(iname + ": variable " + row.name + " = " + (now ? *now : std::string("(not set)")) +
                        "; allowed: " + rec->second + ", the value of the run that wrote " + same_as_file +
                        " (a resumed run keeps its checkpoint's settings)");
        }
      }
    }
  }

  std::string joined;
  for (const std::string &b : bad) joined += b + '\n';
  bcast_string(joined, world);
  std::string joined_warn;
  for (const std::string &w : warnings) joined_warn += w + '\n';
  bcast_string(joined_warn, world);

  std::vector<std::string> lines;
  {
    std::istringstream ss(joined);
    std::string l;
    while (std::getline(ss, l)) lines.push_back(l);
  }
  if (comm->me == 0) {
    std::istringstream ws(joined_warn);
    std::string l;
    while (std::getline(ws, l)) error->warning(FLERR, l.c_str());
    // all but the last bad value here; the last one ends the run through error->all
    for (size_t k = 0; k + 1 < lines.size(); ++k) {
      if (screen) std::fprintf(screen, "ERROR: %s\n", lines[k].c_str());
      if (logfile) std::fprintf(logfile, "ERROR: %s\n", lines[k].c_str());
    }
  }
  if (!lines.empty()) error->all(FLERR, lines.back().c_str());

  if (!record_file.empty()) {
    std::string record_error;
    if (comm->me == 0) record_error = write_record(record_file, defined);
    bcast_string(record_error, world);
    if (!record_error.empty()) error->all(FLERR, record_error.c_str());
  }

  if (comm->me == 0) {
    std::string msg = "check_variables: " + std::to_string(checked) + " variables of " + iname + " allowed (" +
                      path + ")\n";
    if (screen) std::fputs(msg.c_str(), screen);
    if (logfile) std::fputs(msg.c_str(), logfile);
  }
}
