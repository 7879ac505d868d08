// fix mesh/servo/state (fix_mesh_servo_state.h, doc/fix_mesh_servo_state.md): the servo walls' velocities through a
// restart file.
#include "fix_mesh_servo_state.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>

#include "abstract_mesh.h"
#include "comm.h"
#include "error.h"
#include "fix_mesh_surface.h"
#include "modify.h"
#include "multi_vector_container.h"
#include "vector_container.h"

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {

const char *kSyntax = "fix ID group mesh/servo/state (no arguments)";

// the mesh's global vector property NAME (vcm, torquecm: registered by the servo module) or null. The servo module
// writes their element 0 without adding it (size() stays 0), which is why LIGGGHTS' own restart record of them,
// though declared restart_yes, is empty.
VectorContainer<double, 3> *global_vector(FixMeshSurface &wall, const char *name) {
  return wall.mesh()->prop().getGlobalProperty<VectorContainer<double, 3>>(name);
}

}  // namespace

FixMeshServoState::FixMeshServoState(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg) {
  if (narg != 3)
    error->all(FLERR, (std::string("Illegal fix mesh/servo/state command: ") + std::to_string(narg - 3) +
                       " arguments after the style (syntax: " + kSyntax + ")").c_str());
  restart_global = 1;
}

int FixMeshServoState::setmask() { return 0; }  // no step work: write_restart, restart and init only

std::vector<FixMeshSurface *> FixMeshServoState::servo_walls() const {
  std::vector<FixMeshSurface *> walls;
  for (int i = 0; i < modify->nfix; ++i)
    if (std::strcmp(modify->fix[i]->style, "mesh/surface/stress/servo") == 0)
      walls.push_back(static_cast<FixMeshSurface *>(modify->fix[i]));
  return walls;
}

// One line per servo wall, "ID vx vy vz wx wy wz" with the numbers in C's hexadecimal floating form (exact).
void FixMeshServoState::write_restart(FILE *fp) {
  std::string text;
  for (FixMeshSurface *w : servo_walls()) {
    VectorContainer<double, 3> *v = global_vector(*w, "vcm"), *om = global_vector(*w, "torquecm");
    if (!v || !om)
      error->one(FLERR, (std::string("fix mesh/servo/state: servo wall ") + w->id +
                         " has no velocity (mesh properties vcm, torquecm): not a LIGGGHTS 3.8 servo wall").c_str());
    double a[3], b[3];
    v->get(0, a);
    om->get(0, b);
    char line[512];
    std::snprintf(line, sizeof line, " %a %a %a %a %a %a\n", a[0], a[1], a[2], b[0], b[1], b[2]);
    text += std::string(w->id) + line;
  }
  // LIGGGHTS calls this on every rank; only rank 0 has the file open (vcm and torquecm are the same on every rank)
  if (comm->me != 0) return;
  const int n = static_cast<int>(text.size()) + 1;
  std::fwrite(&n, sizeof(int), 1, fp);
  std::fwrite(text.c_str(), 1, n, fp);
}

void FixMeshServoState::restart(char *buf) {
  std::istringstream in(buf);
  std::string line;
  restored_.clear();
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    WallState s;
    std::string num[6];
    ls >> s.id;
    for (auto &x : num) ls >> x;
    if (s.id.empty() || num[5].empty())
      error->all(FLERR, ("fix mesh/servo/state: the restart file's record is damaged: '" + line + "'").c_str());
    for (int k = 0; k < 3; ++k) s.vcm[k] = std::strtod(num[k].c_str(), nullptr);
    for (int k = 0; k < 3; ++k) s.omegacm[k] = std::strtod(num[3 + k].c_str(), nullptr);
    restored_.push_back(s);
  }
  pending_ = true;
}

// After a read_restart, before the first run: the walls' velocities as the uninterrupted run's final_integrate
// left them (vcm, torquecm; the node velocities v = vcm of a force-controlled wall, as the servo module's
// set_v_node; a torque-controlled wall's node velocities follow at the end of its first step).
void FixMeshServoState::init() {
  if (!pending_) return;
  pending_ = false;
  const std::vector<FixMeshSurface *> walls = servo_walls();
  for (const WallState &s : restored_) {
    FixMeshSurface *w = nullptr;
    for (FixMeshSurface *c : walls)
      if (s.id == c->id) w = c;
    if (!w)
      error->all(FLERR, ("fix mesh/servo/state: the restart file has the servo wall " + s.id +
                         ", which is not defined now (define the walls as in the run that wrote it)").c_str());
    VectorContainer<double, 3> *v = global_vector(*w, "vcm"), *om = global_vector(*w, "torquecm");
    if (!v || !om)
      error->all(FLERR, ("fix mesh/servo/state: servo wall " + s.id +
                         " has no velocity (mesh properties vcm, torquecm): not a LIGGGHTS 3.8 servo wall").c_str());
    double a[3] = {s.vcm[0], s.vcm[1], s.vcm[2]}, b[3] = {s.omegacm[0], s.omegacm[1], s.omegacm[2]};
    v->set(0, a);
    om->set(0, b);
    MultiVectorContainer<double, 3, 3> *nodes =
        w->mesh()->prop().getElementProperty<MultiVectorContainer<double, 3, 3>>("v");
    if (nodes) {
      const int nall = w->mesh()->size(), nn = w->mesh()->numNodes();
      for (int i = 0; i < nall; ++i)
        for (int j = 0; j < nn; ++j) nodes->set(i, j, a);
    }
  }
  for (FixMeshSurface *c : walls) {
    bool known = false;
    for (const WallState &s : restored_) known = known || s.id == c->id;
    if (!known)
      error->all(FLERR, (std::string("fix mesh/servo/state: the servo wall ") + c->id +
                         " is not in the restart file (its velocity would start from 0)").c_str());
  }
}
