#include "partner_spec.h"

#include <cmath>

namespace shellfe {

namespace {
// One `partner` line; fail() words the error as the input reader does ("FILE line N: partner: ...").
struct Command {
  const InputCommand &c;
  [[noreturn]] void fail(const std::string &msg) const {
    throw Error(c.origin + " line " + std::to_string(c.line) + ": " + c.words[0] + ": " + msg);
  }
  std::size_t size() const { return c.words.size(); }
  const std::string &str(std::size_t i, const std::string &what) const {
    if (i >= c.words.size()) fail("missing " + what);
    return c.words[i];
  }
  double num(std::size_t i, const std::string &what) const {
    if (i >= c.words.size()) fail("missing value for " + what);
    try {
      std::size_t pos;
      const double v = std::stod(c.words[i], &pos);
      if (pos != c.words[i].size()) throw std::invalid_argument("");
      if (!std::isfinite(v)) throw std::out_of_range("");
      return v;
    } catch (const std::exception &) {
      fail(what + " '" + c.words[i] + "' is not a finite number");
    }
  }
  // A set check of the mesh (throws Error) reported on this line.
  template <typename F>
  void check(F f) const {
    try {
      f();
    } catch (const Error &e) {
      fail(e.what());
    }
  }
};
}  // namespace

PartnerSpec read_partner_spec(const Problem &p) {
  PartnerSpec spec;
  for (const InputCommand &ic : p.partner_commands) {
    const Command l{ic};
    const std::string &what = l.str(1, "'plate', 'head', 'reaction' or 'motion'");
    if (what == "plate") {
      PartnerSpec::Plate pl;
      pl.element_set = l.str(2, "element set");
      l.check([&] { p.mesh.element_set(pl.element_set); });
      if (l.size() != 5 || ic.words[3] != "sand_side") l.fail("syntax: partner plate ELEMSET sand_side +1|-1");
      const std::string &side = ic.words[4];
      if (side == "+1" || side == "1") pl.sand_side = +1;
      else if (side == "-1") pl.sand_side = -1;
      else l.fail("sand_side '" + side + "' not allowed (allowed: +1 -1)");
      spec.plates.push_back(pl);
    } else if (what == "head") {
      PartnerSpec::Head h;
      h.set = l.str(2, "node set");
      l.check([&] {
        p.mesh.node_set(h.set);
        h.dof = dof_from_name(l.str(3, "dof"));
      });
      if (l.size() != 6 || ic.words[4] != "velocity") l.fail("syntax: partner head NODESET DOF velocity V");
      h.velocity = l.num(5, "velocity");
      spec.heads.push_back(h);
    } else if (what == "reaction") {
      const std::string &set = l.str(2, "node set");
      l.check([&] { p.mesh.node_set(set); });
      if (l.size() != 3) l.fail("syntax: partner reaction NODESET");
      spec.reactions.push_back(set);
    } else if (what == "motion") {
      const std::string &m = l.str(2, "'hold' or 'extrapolate'");
      if (m != "hold" && m != "extrapolate") l.fail("motion '" + m + "' not allowed (allowed: hold extrapolate)");
      if (l.size() != 3) l.fail("syntax: partner motion hold|extrapolate");
      spec.extrapolated_motion = m == "extrapolate";
    } else {
      l.fail("unknown kind '" + what + "' (allowed: plate head reaction motion)");
    }
  }
  return spec;
}

void prescribe_heads(Problem &p, const std::vector<PartnerSpec::Head> &heads) {
  for (const PartnerSpec::Head &h : heads) {
    if (p.spring_on(h.set, h.dof)) continue;
    bool given = false;
    for (const Prescribed &c : p.prescribed) given = given || (c.set == h.set && c.dof == h.dof);
    if (!given) p.prescribed.push_back({h.set, h.dof, 0.0});
  }
}

}  // namespace shellfe
