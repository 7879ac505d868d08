// fix shell/couple in-process with the mock structure (hooke/stiffness contacts, LIGGGHTS' built-in model):
//  - the nodal forces handed to the structure are LIGGGHTS' own per-triangle force sums (fix mesh/surface/stress)
//    shared with the barycentric weights of the contact points; total force and moment equal the stress module's
//    totals to round-off;
//  - positions received move the mesh exactly, and a particle resting on a moving facet follows it with the
//    static overlap m g / kn (which also needs the wall velocity passed to the contact).
// Runs on 2 ranks (processors 2 1 1): elements are split into owned and ghost copies.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "atom.h"
#include "fix_mesh_surface.h"
#include "fix_shell_couple.h"
#include "inprocess_transport.h"
#include "lammps.h"
#include "lammps_session.h"
#include "mock_partner.h"
#include "modify.h"
#include "tri_mesh.h"

namespace cpl = dspile::coupling;
using dspile_test::GridPlate;
using dspile_test::LammpsSession;
using dspile_test::MockOptions;
using dspile_test::MockPartner;

namespace {

const double kRadius = 0.001;       // [m]
const double kDensity = 2500;       // [kg/m3]
const double kG = 9.81;             // [m/s2]
const double kKn = 10.0;            // [N/m] soft, so that the static overlap m g / kn is 1 % of the radius
const double kMass = kDensity * 4.0 / 3.0 * M_PI * kRadius * kRadius * kRadius;

// Horizontal plate: mid-surface at z = -0.5 mm, 1 mm thick, sand above: contact face z = 0.
GridPlate base_plate() {
  GridPlate g;
  g.name = "base";
  g.origin = {{0.002, 0.002, -0.0005}};
  g.a = {{0.016, 0, 0}};
  g.b = {{0, 0.016, 0}};
  g.na = 4;
  g.nb = 4;
  g.thickness = 0.001;
  g.sand_side = +1;
  return g;
}

// The start of every input here: a 20 x 20 mm box over the base plate, atom types 1 (grains) and 2 (the wall), cut
// along x between the ranks.
const char *const kBoxScript = R"(units si
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
processors * 1 1
region box block 0 0.02 0 0.02 -0.005 0.02 units box
create_box 2 box
neighbor 0.0005 bin
neigh_modify delay 0
)";

// The end of every input here, after the contact model: the coupling fix with the in-process partner registered as
// `partner` (extra: its further keywords), the base plate's mesh and its wall of contact model `wall_model`.
std::string coupling_script(double dt, const std::string &partner, int every, const std::string &extra,
                            const char *wall_model) {
  char buf[1024];
  std::snprintf(buf, sizeof buf, R"(timestep %g
fix cpl all shell/couple partner inprocess %s every %d stl_prefix shell_couple_test_ %s
fix base all mesh/surface/stress file shell_couple_test_base.stl type 2 reference_point 0 0 0
fix wall all wall/gran model %s tangential history mesh n_meshes 1 meshes base
)",
                dt, partner.c_str(), every, extra.c_str(), wall_model);
  return buf;
}

// The input of the hooke/stiffness tests (kn = kt = kKn).
std::string setup_script(const std::string &partner, int every, double dt, const std::string &extra = "") {
  char buf[1024];
  std::snprintf(buf, sizeof buf, R"(fix kn all property/global kn peratomtypepair 2 %g %g %g %g
fix kt all property/global kt peratomtypepair 2 %g %g %g %g
fix gn all property/global gamman peratomtypepair 2 400 400 400 400
fix gt all property/global gammat peratomtypepair 2 400 400 400 400
fix mu all property/global coefficientFriction peratomtypepair 2 0.5 0.5 0.5 0.5
pair_style gran model hooke/stiffness tangential history
pair_coeff * *
)",
                kKn, kKn, kKn, kKn, kKn, kKn, kKn, kKn);
  return kBoxScript + std::string(buf) + coupling_script(dt, partner, every, extra, "hooke/stiffness");
}

// Six points over the interiors of distinct triangles of the base plate (cells are 4 mm; plate from 2 to 18 mm),
// on both ranks: where the grains of the nodal force tests sit.
const double kOverSixTriangles[6][2] = {{0.0031, 0.0047}, {0.0072, 0.0039}, {0.0093, 0.0135},
                                        {0.0137, 0.0052}, {0.0166, 0.0121}, {0.0113, 0.0171}};

LAMMPS_NS::FixShellCouple *coupling_fix(LammpsSession &s) {
  LAMMPS_NS::Modify *m = s.lmp()->modify;
  return dynamic_cast<LAMMPS_NS::FixShellCouple *>(m->fix[m->find_fix("cpl")]);
}
LAMMPS_NS::FixMeshSurface *mesh_fix(LammpsSession &s) {
  LAMMPS_NS::Modify *m = s.lmp()->modify;
  return dynamic_cast<LAMMPS_NS::FixMeshSurface *>(m->fix[m->find_fix("base")]);
}

// Position of atom `tag` on every rank.
void global_position(LammpsSession &s, int tag, double x[3]) {
  double mine[3] = {0, 0, 0}, has = s.position(tag, mine) ? 1.0 : 0.0;
  double buf[4] = {mine[0], mine[1], mine[2], has}, sum[4];
  MPI_Allreduce(buf, sum, 4, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  for (int d = 0; d < 3; ++d) x[d] = sum[d] / sum[3];
}

double tri_area_xy(const double *a, const double *b, const double *c) {
  return 0.5 * std::fabs((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]));
}

struct Registered {
  Registered(const std::string &n, cpl::StructurePartner *p) : name(n) { cpl::register_inprocess_partner(n, p); }
  ~Registered() { cpl::unregister_inprocess_partner(name); }
  std::string name;
};

}  // namespace

TEST(FixShellCouple, NodalForcesAreTheTriangleSumsSharedBarycentrically) {
  MockOptions opt;
  opt.k = 1e30;  // a rigid plate: the triangles stay where the contacts were found
  MockPartner partner({base_plate()}, opt);
  Registered reg("rigid", &partner);
  LammpsSession s(MPI_COMM_WORLD, /*verbose=*/true);  // LIGGGHTS 3.8 reads STL files with screen output on
  // Interface stiffness: fixed 7 N/m normal, 3 N/m tangential per overlapping contact.
  s.commands(setup_script("rigid", 10, 1e-5, "interface_stiffness contact 7 3"));
  for (auto &p : kOverSixTriangles) {
    char line[200];
    std::snprintf(line, sizeof line, "create_atoms 1 single %.6g %.6g %.6g units box", p[0], p[1], kRadius * 0.99);
    s.command(line);
  }
  s.commands(R"(set atom * diameter 0.002 density 2500
fix grav all gravity 9.81 vector 0 0 -1
fix nve all nve/sphere
run 300)");
  LAMMPS_NS::FixShellCouple *cplfix = coupling_fix(s);
  LAMMPS_NS::FixMeshSurface *fm = mesh_fix(s);
  ASSERT_NE(cplfix, nullptr);
  ASSERT_EQ(cplfix->last_exchange_step(), 300);
  const std::vector<double> &F = cplfix->last_forces();
  const std::vector<double> &X = cplfix->last_positions();
  const std::size_t n = F.size() / 3;
  ASSERT_EQ(n, 25u);
  // The structure received exactly these forces.
  ASSERT_EQ(partner.last_forces(), F);

  // Expected nodal forces from LIGGGHTS' per-triangle sums (owned elements) and the contact point of the particle
  // above each loaded triangle (the projection of its centre), with weights from sub-triangle areas.
  LAMMPS_NS::TriMesh *mesh = fm->triMesh();
  auto *ftri = mesh->prop().getElementProperty<LAMMPS_NS::VectorContainer<double, 3> >("f");
  ASSERT_NE(ftri, nullptr);
  double centres[6][3];
  for (int t = 0; t < 6; ++t) global_position(s, t + 1, centres[t]);
  std::vector<double> expected(3 * n, 0.0), expected_k(3 * n, 0.0);
  int loaded = 0;
  for (int i = 0; i < mesh->sizeLocal(); ++i) {
    const double *f = (*ftri)(i);
    if (f[0] == 0 && f[1] == 0 && f[2] == 0) continue;
    ++loaded;
    double x[3][3];
    int fe[3];
    for (int j = 0; j < 3; ++j) {
      mesh->node(i, j, x[j]);
      fe[j] = -1;
      for (std::size_t m = 0; m < n; ++m)
        if (X[3 * m] == x[j][0] && X[3 * m + 1] == x[j][1] && X[3 * m + 2] == x[j][2]) fe[j] = static_cast<int>(m);
      ASSERT_GE(fe[j], 0) << "mesh node is not an FE contact-face node";
    }
    const double A = tri_area_xy(x[0], x[1], x[2]);
    int owner = -1;
    for (int t = 0; t < 6; ++t) {
      const double a0 = tri_area_xy(centres[t], x[1], x[2]), a1 = tri_area_xy(x[0], centres[t], x[2]),
                   a2 = tri_area_xy(x[0], x[1], centres[t]);
      if (std::fabs(a0 + a1 + a2 - A) < 1e-12 * A) {
        owner = t;
        const double w[3] = {a0 / A, a1 / A, a2 / A};
        for (int j = 0; j < 3; ++j)
          for (int d = 0; d < 3; ++d) {
            expected[3 * fe[j] + d] += w[j] * f[d];
            expected_k[3 * fe[j] + d] += w[j] * (d == 2 ? 7.0 : 3.0);  // contact normal = z
          }
      }
    }
    ASSERT_GE(owner, 0) << "loaded triangle without a particle above it";
  }
  std::vector<double> expected_all(3 * n), expected_k_all(3 * n);
  MPI_Allreduce(expected.data(), expected_all.data(), static_cast<int>(3 * n), MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  MPI_Allreduce(expected_k.data(), expected_k_all.data(), static_cast<int>(3 * n), MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  int loaded_all = 0;
  MPI_Allreduce(&loaded, &loaded_all, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_EQ(loaded_all, 6);  // one triangle per particle
  double fmax = 0;
  for (double v : F) fmax = std::max(fmax, std::fabs(v));
  ASSERT_GT(fmax, 0.1 * kMass * kG);
  for (std::size_t k = 0; k < 3 * n; ++k) EXPECT_NEAR(F[k], expected_all[k], 1e-12 * fmax) << "component " << k;
  // The interface stiffness reached the structure, shared like the forces: per node w_j kn (normal z), w_j kt.
  const std::vector<double> &K = cplfix->last_stiffness();
  ASSERT_EQ(K.size(), 3 * n);
  EXPECT_EQ(partner.last_stiffness(), K);
  double ksum[3] = {0, 0, 0};
  for (std::size_t k = 0; k < 3 * n; ++k) {
    EXPECT_NEAR(K[k], expected_k_all[k], 1e-12) << "stiffness component " << k;
    ksum[k % 3] += K[k];
  }
  EXPECT_NEAR(ksum[2], 6 * 7.0, 1e-12);
  EXPECT_NEAR(ksum[0], 6 * 3.0, 1e-12);

  // Totals: the force and the moment about the origin equal fix mesh/surface/stress's f_total / torque_total.
  double sumF[3] = {0, 0, 0}, sumM[3] = {0, 0, 0};
  for (std::size_t m = 0; m < n; ++m) {
    const double *f = &F[3 * m], *x = &X[3 * m];
    for (int d = 0; d < 3; ++d) sumF[d] += f[d];
    sumM[0] += x[1] * f[2] - x[2] * f[1];
    sumM[1] += x[2] * f[0] - x[0] * f[2];
    sumM[2] += x[0] * f[1] - x[1] * f[0];
  }
  double ftot = 0;
  for (int d = 0; d < 3; ++d) ftot = std::max(ftot, std::fabs(fm->compute_vector(d)));
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(sumF[d], fm->compute_vector(d), 1e-13 * ftot) << "force component " << d;
    EXPECT_NEAR(sumM[d], fm->compute_vector(3 + d), 1e-13 * ftot * 0.02) << "moment component " << d;
    EXPECT_DOUBLE_EQ(cplfix->compute_vector(d), sumF[d]);
  }
  // The particles weigh on the plate: the total is downward and of the order of their weight.
  EXPECT_LT(sumF[2], 0.0);
}

// interface_stiffness model: the stiffness sent is the contact model's own. Six grains held still (no integrator)
// with an overlap of 10 um on the rigid plate, rrlinear contacts without dashpots: per contact kn = pi R Emod
// (ball-facet, doc/rrlinear.md) and kt = kn / kratio with the kratio of the particle-wall pair (2.5; the
// particle-particle pair has another value, 1.5, which must not be used). Contact normal = z: per node the z
// stiffness carries kn, x and y carry kt.
TEST(FixShellCouple, ModelInterfaceStiffnessIsTheContactModelsOwn) {
  const double kEmod = 1e6;         // [Pa]
  const double kRatioWall = 2.5;    // kn / ks of the particle-wall pair (types 1, 2)
  const double kRatioGrains = 1.5;  // of the particle-particle pair (types 1, 1)
  const double kOverlap = 1e-5;     // [m]
  MockOptions opt;
  opt.k = 1e30;  // rigid plate
  MockPartner partner({base_plate()}, opt);
  Registered reg("rigid_model", &partner);
  LammpsSession s(MPI_COMM_WORLD, /*verbose=*/true);
  char buf[1024];
  std::snprintf(buf, sizeof buf, R"(fix m_emod all property/global effectiveModulus peratomtypepair 2 %g %g %g %g
fix m_kratio all property/global normalToShearStiffnessRatio peratomtypepair 2 %g %g %g %g
fix m_fric all property/global coefficientFriction peratomtypepair 2 0.5 0.5 0.5 0.5
pair_style gran model rrlinear tangential history
pair_coeff * *
)",
                kEmod, kEmod, kEmod, kEmod, kRatioGrains, kRatioWall, kRatioWall, kRatioGrains);
  s.commands(kBoxScript + std::string(buf) + coupling_script(1e-5, "rigid_model", 10, "interface_stiffness model", "rrlinear"));
  for (auto &p : kOverSixTriangles) {
    char line[200];
    std::snprintf(line, sizeof line, "create_atoms 1 single %.6g %.6g %.17g units box", p[0], p[1], kRadius - kOverlap);
    s.command(line);
  }
  s.commands(R"(set atom * diameter 0.002 density 2500
run 10)");
  LAMMPS_NS::FixShellCouple *cplfix = coupling_fix(s);
  ASSERT_NE(cplfix, nullptr);
  ASSERT_EQ(cplfix->last_exchange_step(), 10);
  const std::vector<double> &K = cplfix->last_stiffness();
  ASSERT_EQ(K.size(), 3u * 25u);
  EXPECT_EQ(partner.last_stiffness(), K);
  const double kn = M_PI * kRadius * kEmod;  // [N/m]
  double ksum[3] = {0, 0, 0};
  int loaded = 0;
  for (std::size_t m = 0; m < K.size() / 3; ++m) {
    for (int d = 0; d < 3; ++d) ksum[d] += K[3 * m + d];
    if (K[3 * m + 2] == 0) continue;
    ++loaded;
    EXPECT_NEAR(K[3 * m + 0], K[3 * m + 2] / kRatioWall, 1e-12 * K[3 * m + 2]) << "node " << m;
    EXPECT_NEAR(K[3 * m + 1], K[3 * m + 2] / kRatioWall, 1e-12 * K[3 * m + 2]) << "node " << m;
  }
  EXPECT_GE(loaded, 6);
  EXPECT_NEAR(ksum[2], 6 * kn, 1e-9 * 6 * kn);
  EXPECT_NEAR(ksum[0], 6 * kn / kRatioWall, 1e-9 * 6 * kn);
  EXPECT_NEAR(ksum[1], 6 * kn / kRatioWall, 1e-9 * 6 * kn);
}

TEST(FixShellCouple, AveragedForcesAreTheMeanOfLiggghtsTotalsOverTheInterval) {
  MockOptions opt;
  opt.k = 1e30;  // rigid plate
  MockPartner partner({base_plate()}, opt);
  Registered reg("rigid_avg", &partner);
  LammpsSession s(MPI_COMM_WORLD, /*verbose=*/true);
  s.commands(setup_script("rigid_avg", 10, 1e-5, "average yes"));
  // Grains dropped from 20 um (they land after ~200 steps): the contact forces change from step to step.
  const double xy[4][2] = {{0.0031, 0.0047}, {0.0093, 0.0135}, {0.0137, 0.0052}, {0.0113, 0.0171}};
  for (auto &p : xy) {
    char line[200];
    std::snprintf(line, sizeof line, "create_atoms 1 single %.6g %.6g %.6g units box", p[0], p[1], kRadius + 2e-5);
    s.command(line);
  }
  // LIGGGHTS' own mean of the stress module's totals over the same 10 steps.
  s.commands(R"(set atom * diameter 0.002 density 2500
fix grav all gravity 9.81 vector 0 0 -1
fix nve all nve/sphere
fix mean all ave/time 1 10 10 f_base[1] f_base[2] f_base[3] f_base[4] f_base[5] f_base[6]
run 400)");
  LAMMPS_NS::FixShellCouple *cplfix = coupling_fix(s);
  LAMMPS_NS::Modify *m = s.lmp()->modify;
  LAMMPS_NS::Fix *mean = m->fix[m->find_fix("mean")];
  ASSERT_EQ(cplfix->last_exchange_step(), 400);
  double scale = 0, inst = 0;
  for (int d = 0; d < 3; ++d) {
    scale = std::max(scale, std::fabs(mean->compute_vector(d)));
    inst = std::max(inst, std::fabs(mesh_fix(s)->compute_vector(d) - mean->compute_vector(d)));
  }
  ASSERT_GT(scale, 0.0);
  for (int d = 0; d < 6; ++d)
    EXPECT_NEAR(cplfix->compute_vector(d), mean->compute_vector(d), 1e-12 * scale) << "component " << d;
  // The test means something: the last step's force differs from the interval mean.
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    std::printf("interval mean Fz %.9g N, last step %.9g N\n", mean->compute_vector(2), mesh_fix(s)->compute_vector(2));
  EXPECT_GT(inst, 1e-6 * scale);
}

namespace {
// A plate lifted at constant velocity under a resting particle. every: coupling interval; motion: hold or
// extrapolate; lag: how many steps the face seen by the last step's contact lags behind the structure's face.
void lift_a_resting_particle(int every, const std::string &motion, int lag) {
  const double v = 0.01;  // plate velocity [m/s], upward
  MockOptions opt;
  opt.mode = MockOptions::Mode::Prescribed;
  opt.velocity = {{0, 0, v}};
  MockPartner partner({base_plate()}, opt);
  Registered reg("lift", &partner);
  LammpsSession s(MPI_COMM_WORLD, /*verbose=*/true);  // LIGGGHTS 3.8 reads STL files with screen output on
  const double dt = 1e-4;
  s.commands(setup_script("lift", every, dt, "motion " + motion));
  const double overlap = kMass * kG / kKn;  // static overlap [m], about 1 % of the radius
  char line[300];
  std::snprintf(line, sizeof line, "create_atoms 1 single 0.0093 0.0135 %.17g units box", kRadius - overlap);
  s.command(line);
  s.commands(R"(set atom * diameter 0.002 density 2500
velocity all set 0 0 0.01 units box
fix grav all gravity 9.81 vector 0 0 -1
fix nve all nve/sphere
run 2000)");
  LAMMPS_NS::FixShellCouple *cplfix = coupling_fix(s);
  LAMMPS_NS::TriMesh *mesh = mesh_fix(s)->triMesh();
  const std::vector<double> P = partner.positions();
  // Every copy of every node (owned and ghost elements) is exactly at the position the structure sent.
  const int nall = mesh->sizeLocal() + mesh->sizeGhost();
  int matched = 0;
  for (int i = 0; i < nall; ++i)
    for (int j = 0; j < 3; ++j) {
      double x[3];
      mesh->node(i, j, x);
      bool found = false;
      for (std::size_t m = 0; m < P.size() / 3 && !found; ++m)
        found = x[0] == P[3 * m] && x[1] == P[3 * m + 1] && x[2] == P[3 * m + 2];
      EXPECT_TRUE(found) << "element " << i << " node " << j << " at z " << x[2];
      matched += found;
    }
  EXPECT_GT(matched, 0);
  // The face moved by v t (the mock integrates v over the exchanged time spans).
  const double z_face = v * 2000 * dt;  // 2 mm, four neighbour skins: rebuilds happened on the way
  EXPECT_NEAR(P[2], z_face, 1e-15);
  auto *vel = mesh->prop().getElementProperty<LAMMPS_NS::MultiVectorContainer<double, 3, 3> >("v");
  ASSERT_NE(vel, nullptr);
  for (int i = 0; i < mesh->sizeLocal(); ++i)
    for (int j = 0; j < 3; ++j) EXPECT_EQ(vel->begin()[i][j][2], v);
  // The particle rides on the facet: centre height above the face r - m g / kn, velocity v, and the wall carries its
  // weight. (Without the wall velocity in the contact the damping would add m * gamman * v / kn = 41 % of the
  // overlap.)
  // With `hold` the last exchange (end of step 2000) moved the face by v dt after the step's contact force was
  // computed: the particle rests on the face of the step before. With `extrapolate` the face was already there.
  double x[3];
  global_position(s, 1, x);
  EXPECT_NEAR(x[2] - (z_face - lag * v * dt), kRadius - overlap, 0.01 * overlap);
  double vp[3] = {0, 0, 0}, vsum[3];
  s.velocity(1, vp);
  MPI_Allreduce(vp, vsum, 3, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_NEAR(vsum[2], v, 0.01 * v);
  EXPECT_NEAR(mesh_fix(s)->compute_vector(2), -kMass * kG, 0.01 * kMass * kG);
  EXPECT_EQ(cplfix->last_exchange_step(), 2000);
}
}  // namespace

TEST(FixShellCouple, ReceivedPositionsMoveTheMeshAndARestingParticleFollows) { lift_a_resting_particle(1, "hold", 1); }

TEST(FixShellCouple, ExtrapolatedMotionFollowsAConstantVelocityExactly) {
  // Exchanges every 10 steps; between them the nodes move on with the received velocity: no lag, no jumps.
  lift_a_resting_particle(10, "extrapolate", 0);
}
