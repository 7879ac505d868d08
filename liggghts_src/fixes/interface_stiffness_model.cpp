#include "interface_stiffness_model.h"

#include <cmath>
#include <cstdio>

#include "atom.h"
#include "fix_mesh_surface.h"
#include "fix_wall_gran.h"
#include "force.h"
#include "modify.h"
#include "rrlinear_material.h"
#include "shell_mesh_contact_tap.h"

namespace LAMMPS_NS {

namespace {

const char *const kCaller = "fix shell/couple (interface_stiffness model)";

// A given kt/kn equal to 1 / kratio within round-off of the input's own arithmetic (1.0/${kratio} is written
// with 15 digits).
const double kRatioTolerance = 1e-12;

// LIGGGHTS 3.8's normal models, for naming the one a wall uses.
const char *const kOtherNormalModels[] = {"hooke", "hooke/stiffness", "hooke/hysteresis", "hertz", "hertz/stiffness",
                                          "edinburgh", "edinburgh/stiffness", "luding", "thornton_ning"};

std::string normal_model_name(FixWallGran &wall) {
  if (wall.contact_match("normal", "rrlinear")) return "rrlinear";
  for (const char *m : kOtherNormalModels)
    if (wall.contact_match("normal", m)) return m;
  return "unknown";
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  return buf;
}

}  // namespace

std::string bind_interface_stiffness(LAMMPS *lmp, const std::vector<ShellMeshContactTap *> &taps,
                                     const std::vector<std::string> &ids, InterfaceStiffness &stiffness) {
  using Law = InterfaceStiffness::Law;
  stiffness.model_kratio.clear();
  if (stiffness.law == Law::None || stiffness.law == Law::Contact) return "";
  const std::string keyword = stiffness.law == Law::Model    ? "interface_stiffness model"
                              : stiffness.law == Law::Secant ? "interface_stiffness secant " + number(stiffness.tangential_ratio)
                                                             : "interface_stiffness hertz " + number(stiffness.tangential_ratio);
  Modify *modify = lmp->modify;
  const int ntypes = lmp->atom->ntypes;
  for (std::size_t p = 0; p < taps.size(); ++p) {
    FixMeshSurface *mesh = taps[p]->fix();
    // The walls whose contacts this mesh carries.
    std::vector<std::string> models;
    for (int i = 0; i < modify->nfix; ++i) {
      FixWallGran *wall = dynamic_cast<FixWallGran *>(modify->fix[i]);
      if (!wall || !wall->is_mesh_wall()) continue;
      for (int m = 0; m < wall->n_meshes(); ++m)
        if (wall->mesh_list()[m] == mesh) models.push_back(normal_model_name(*wall));
    }
    bool rrlinear = !models.empty();
    for (const std::string &m : models) rrlinear = rrlinear && m == "rrlinear";
    if (stiffness.law == Law::Model && !rrlinear) {
      if (models.empty())
        return keyword + ": no fix wall/gran lists mesh '" + ids[p] +
               "'; the stiffness is taken from the contact model of the wall that does (define it before the run)";
      return keyword + ": mesh '" + ids[p] + "' has contacts of model " + models.front() +
             "; 'model' needs model rrlinear (kt/kn from normalToShearStiffnessRatio); for other contact models give "
             "the ratio (secant RATIO, hertz RATIO) or the stiffnesses (contact KN KT)";
    }
    if (!rrlinear) continue;  // secant / hertz with a model that holds no ratio of its own: taken as given
    if (stiffness.law == Law::Hertz)
      return keyword + ": mesh '" + ids[p] +
             "' has contacts of the linear model rrlinear, whose tangent stiffness is the secant |F_n|/overlap (no "
             "Hertz factor 1.5); use interface_stiffness model";

    // The table the model reads: registered with the model's own creator (the same one the model registers, so
    // the registry accepts both), created now if the model has not connected yet.
    PropertyRegistry &registry = lmp->force->registry;
    registry.registerProperty(dspile::rrlinear::kStiffnessRatio, &dspile::rrlinear::createStiffnessRatio);
    MatrixProperty *table = registry.getMatrixProperty(dspile::rrlinear::kStiffnessRatio, kCaller);
    const int wall_type = mesh->atomTypeWall();
    std::vector<double> kratio(ntypes + 1, 0.0);
    for (int t = 1; t <= ntypes; ++t) {
      kratio[t] = table->data[t][wall_type];
      if (stiffness.law == Law::Secant && std::fabs(stiffness.tangential_ratio * kratio[t] - 1.0) > kRatioTolerance)
        return keyword + " contradicts the contact model of mesh '" + ids[p] +
               "' (rrlinear): its kt/kn = 1/normalToShearStiffnessRatio = 1/" + number(kratio[t]) + " = " +
               number(1.0 / kratio[t]) + " for atom types " + std::to_string(t) + " and " +
               std::to_string(wall_type) + ", the keyword gives " + number(stiffness.tangential_ratio) +
               "; use interface_stiffness model";
    }
    if (stiffness.law == Law::Model) stiffness.model_kratio.push_back(kratio);
  }
  return "";
}

}  // namespace LAMMPS_NS
