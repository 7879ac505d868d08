#include "coupling_scheme.h"

#include <iomanip>
#include <string>
#include <sstream>

#include "message.h"

namespace dspile {
namespace coupling {

namespace {
// The shortest decimal that reads back as v: two velocities that differ are never printed alike.
std::string shortest(double v) {
  for (int digits = 6;; ++digits) {
    std::ostringstream s;
    s << std::setprecision(digits) << v;
    if (digits >= 17 || std::stod(s.str()) == v) return s.str();
  }
}
}  // namespace

const char *motion_name(bool extrapolated) { return extrapolated ? "extrapolate" : "hold"; }

std::string describe_heads(const std::vector<HeadMotion> &heads) {
  if (heads.empty()) return "none";
  std::ostringstream s;
  for (std::size_t i = 0; i < heads.size(); ++i)
    s << (i ? ", " : "") << heads[i].set << " " << heads[i].dof << " velocity " << shortest(heads[i].velocity);
  return s.str();
}

void encode_scheme(const CouplingScheme &s, Message &hello) {
  hello.ints.resize(3);
  hello.ints[2] = s.interval_steps;
  hello.value = s.dt;
  if (!s.stated) return;
  hello.ints.push_back(s.extrapolated_motion ? 1 : 0);
  hello.ints.push_back(static_cast<std::int64_t>(s.heads.size()));
  hello.reals.clear();
  hello.text.clear();
  for (const HeadMotion &h : s.heads) {
    hello.reals.push_back(h.velocity);
    hello.text += h.set + " " + h.dof + "\n";
  }
}

CouplingScheme decode_scheme(const Message &hello) {
  CouplingScheme s;
  if (hello.ints.size() < 3) throw CouplingError("malformed Hello message");
  s.interval_steps = hello.ints[2];
  s.dt = hello.value;
  if (hello.ints.size() == 3) {
    s.stated = false;
    return s;
  }
  const std::int64_t nh = hello.ints.size() == 5 ? hello.ints[4] : -1;
  if (nh < 0 || (hello.ints[3] != 0 && hello.ints[3] != 1) || hello.reals.size() != static_cast<std::size_t>(nh))
    throw CouplingError("malformed Hello message: the coupling scheme (motion law, heads) is not readable");
  s.extrapolated_motion = hello.ints[3] == 1;
  std::istringstream lines(hello.text);
  for (std::int64_t k = 0; k < nh; ++k) {
    std::string line;
    HeadMotion h;
    if (!std::getline(lines, line) || !(std::istringstream(line) >> h.set >> h.dof))
      throw CouplingError("malformed Hello message: head " + std::to_string(k + 1) + " has no node set and dof");
    h.velocity = hello.reals[k];
    s.heads.push_back(h);
  }
  return s;
}

}  // namespace coupling
}  // namespace dspile
