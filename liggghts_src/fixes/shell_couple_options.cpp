#include "shell_couple_options.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace LAMMPS_NS {

namespace {

const char *const kIllegal = "Illegal fix shell/couple command: ";

[[noreturn]] void illegal(const std::string &what) { throw std::invalid_argument(kIllegal + what); }

std::vector<std::string> split_words(const std::string &s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}

// The keyword at arg[i] with its values; every read is checked against narg.
class Words {
 public:
  Words(int narg, char **arg) : narg_(narg), arg_(arg) {}
  void need(int i, int n, const char *kw) const {
    if (i + n >= narg_) illegal(std::string("keyword '") + kw + "' needs " + std::to_string(n) + " value(s)");
  }
  std::string text(int i) const { return arg_[i]; }
  // A number >= lo; lo = -HUGE_VAL accepts any finite one. The bound is written as the user would type it (%g):
  // LIGGGHTS' error->all loses messages longer than its own line buffer.
  double number(int i, const char *kw, double lo) const {
    const char *v = arg_[i];
    char *end = nullptr;
    const double x = std::strtod(v, &end);
    if (end == v || *end != '\0' || !std::isfinite(x) || !(x >= lo)) {
      char bound[64] = "";
      if (std::isfinite(lo)) std::snprintf(bound, sizeof bound, " >= %g", lo);
      illegal(std::string("keyword '") + kw + "' value '" + v + "' (need a finite number" + bound + ")");
    }
    return x;
  }
  // A whole number >= lo (counts: steps, processes, nodes).
  long long count(int i, const char *kw, long long lo) const {
    const char *v = arg_[i];
    char *end = nullptr;
    const long long n = std::strtoll(v, &end, 10);
    if (end == v || *end != '\0' || n < lo)
      illegal(std::string("keyword '") + kw + "' value '" + v + "' (need a whole number >= " + std::to_string(lo) +
              ")");
    return n;
  }
  // One of two words (in the order the error message lists them); true for the second.
  bool second_of(int i, const char *kw, const char *first, const char *second) const {
    const std::string v = arg_[i];
    if (v != first && v != second) illegal(std::string(kw) + " '" + v + "' (allowed: " + first + ", " + second + ")");
    return v == second;
  }

 private:
  int narg_;
  char **arg_;
};

// interface_stiffness none | model | secant RATIO | hertz RATIO | contact KN KT; returns the words used after the
// keyword. `model` is bound to the contact model at init (interface_stiffness_model.h).
int parse_stiffness(const Words &w, int i, InterfaceStiffness &k) {
  w.need(i, 1, "interface_stiffness");
  const std::string v = w.text(i + 1);
  k = InterfaceStiffness();
  if (v == "none") return 1;
  if (v == "model") {
    k.law = InterfaceStiffness::Law::Model;
    return 1;
  }
  if (v == "secant" || v == "hertz") {
    w.need(i, 2, "interface_stiffness secant/hertz");
    k.law = v == "secant" ? InterfaceStiffness::Law::Secant : InterfaceStiffness::Law::Hertz;
    k.tangential_ratio = w.number(i + 2, "interface_stiffness ratio kt/kn", 0);
    return 2;
  }
  if (v == "contact") {
    w.need(i, 3, "interface_stiffness contact");
    k.law = InterfaceStiffness::Law::Contact;
    k.kn = w.number(i + 2, "interface_stiffness contact KN", 1e-300);  // > 0
    k.kt = w.number(i + 3, "interface_stiffness contact KT", 0);
    return 3;
  }
  illegal("interface_stiffness '" + v + "' (allowed: none, model, secant RATIO, hertz RATIO, contact KN KT)");
}

}  // namespace

ShellCoupleOptions parse_shell_couple_options(int narg, char **arg) {
  using Mode = ShellCoupleOptions::Mode;
  ShellCoupleOptions o;
  const Words w(narg, arg);
  bool have_partner = false;
  int i = 3;
  while (i < narg) {
    const std::string kw = arg[i];
    if (kw == "partner") {
      w.need(i, 1, "partner");
      const std::string m = arg[i + 1];
      if (m == "spawn" || m == "inprocess") {
        w.need(i, 2, "partner");
        o.mode = m == "spawn" ? Mode::Spawn : Mode::InProcess;
        o.command = arg[i + 2];
        i += 3;
      } else if (m == "mpmd") {
        o.mode = Mode::Mpmd;
        i += 2;
      } else {
        illegal("partner '" + m + "' (allowed: spawn COMMAND, mpmd, inprocess NAME)");
      }
      have_partner = true;
      continue;
    }
    if (kw == "meshes") {
      w.need(i, 1, "meshes");
      const int n = static_cast<int>(w.count(i + 1, "meshes", 1));
      w.need(i, 1 + n, "meshes");
      for (int k = 0; k < n; ++k) o.mesh_ids.push_back(arg[i + 2 + k]);
      i += 2 + n;
      continue;
    }
    if (kw == "head") {
      // head SET DOF velocity V: the partner prescribes SET's DOF as V t (t = DEM time since the coupling started)
      w.need(i, 4, "head");
      if (w.text(i + 3) != "velocity") illegal("head " + w.text(i + 1) + " " + w.text(i + 2) + " '" + w.text(i + 3) + "' (syntax: head SET DOF velocity V)");
      dspile::coupling::HeadMotion h;
      h.set = w.text(i + 1);
      h.dof = w.text(i + 2);
      h.velocity = w.number(i + 4, "head velocity", -HUGE_VAL);
      o.heads.push_back(h);
      i += 5;
      continue;
    }
    if (kw == "interface_stiffness") {
      i += 1 + parse_stiffness(w, i, o.stiffness);
      continue;
    }
    // The rest take one value.
    static const char *const kOneValue[] = {"args", "nprocs", "every", "timeout", "rebuild_fraction", "stl_prefix",
                                            "expect_nodes", "expect_elements", "average", "motion"};
    bool known = false;
    for (const char *k : kOneValue) known = known || kw == k;
    if (!known)
      illegal("unknown keyword '" + kw +
              "' (allowed: partner, args, nprocs, every, timeout, rebuild_fraction, stl_prefix, "
              "expect_nodes, expect_elements, interface_stiffness, motion, head, average, meshes)");
    w.need(i, 1, kw.c_str());
    const int v = i + 1;
    if (kw == "args") {
      o.partner_args = split_words(arg[v]);
    } else if (kw == "nprocs") {
      o.nprocs = static_cast<int>(w.count(v, "nprocs", 1));
    } else if (kw == "every") {
      o.every = static_cast<long long>(w.count(v, "every", 1));
    } else if (kw == "timeout") {
      o.timeout = w.number(v, "timeout", 1e-3);
    } else if (kw == "rebuild_fraction") {
      o.rebuild_fraction = w.number(v, "rebuild_fraction", 0);
      if (o.rebuild_fraction > 0.5) illegal("rebuild_fraction > 0.5 (LIGGGHTS itself rebuilds at 0.5 skin)");
    } else if (kw == "stl_prefix") {
      o.stl_prefix = arg[v];
    } else if (kw == "expect_nodes") {
      o.expect_nodes = static_cast<long long>(w.count(v, "expect_nodes", 1));
    } else if (kw == "expect_elements") {
      o.expect_elements = static_cast<long long>(w.count(v, "expect_elements", 1));
    } else if (kw == "average") {
      o.average = !w.second_of(v, "average", "yes", "no");
    } else {  // motion
      o.extrapolate = w.second_of(v, "motion", "hold", "extrapolate");
    }
    i += 2;
  }
  if (!have_partner) illegal("keyword 'partner' missing (spawn COMMAND, mpmd, inprocess NAME)");
  if (o.mode != Mode::Spawn && o.nprocs != 1) illegal("keyword 'nprocs' needs 'partner spawn'");
  if (o.mode == Mode::InProcess && !o.partner_args.empty()) illegal("keyword 'args' needs 'partner spawn' or 'partner mpmd'");
  if (o.mode == Mode::Mpmd && !o.partner_args.empty()) {
    bool named = false;
    for (std::size_t k = 0; k + 1 < o.partner_args.size(); ++k) named = named || o.partner_args[k] == "-in";
    if (!named)
      illegal("partner mpmd: args without '-in FILE' (the DEM side sends the structure that file and the other "
              "words as its options; without args the structure is started with its own -in FILE)");
  }
  return o;
}

}  // namespace LAMMPS_NS
