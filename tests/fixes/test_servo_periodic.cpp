// fix servo/periodic: stress-controlled periodic cell.
//  - affine motion and rate limit, checked exactly on particles without contacts (no stress -> rate = -maxrate):
//    L = L0 (1 - maxrate dt)^N and every particle keeps its fractional box coordinate;
//  - the velocities carry the affine field: fluctuation kept across a moving boundary, BCC pair whose shear
//    springs see the affine sliding (kt |u_t| then mu Fn), local damping on the fluctuation only, a packing in
//    axial compression on the stress path of LIGGGHTS' fix deform remap v;
//  - a 512-particle periodic packing reaches and holds 50 kPa isotropic within 1 % (stress read back from an
//    independent compute pressure on the pair virial);
//  - strain-controlled axial loading: the axial length follows L0 (1 + rate dt)^N exactly, the lateral stresses
//    stay within 3 % of 50 kPa while the axial stress rises.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "input.h"
#include "lammps.h"
#include "lammps_session.h"
#include "variable.h"

using dspile_test::LammpsSession;

namespace {

double ev(LammpsSession &s, const std::string &expr) {
  s.command("variable dspile_tmp equal " + expr);
  return s.lmp()->input->variable->compute_equal(s.lmp()->input->variable->find((char *)"dspile_tmp"));
}

const char *kPacking =
    "units si\natom_style sphere\natom_modify map array\nboundary p p p\nnewton off\n"
    "communicate single vel yes\n"
    "region box block 0 0.02 0 0.02 0 0.02 units box\ncreate_box 1 box\nlattice sc 0.0025\n"
    "create_atoms 1 box\ndisplace_atoms all random 0.0004 0.0004 0.0004 15485863 units box\n"
    // seven sizes 1.6 ... 2.4 mm
    "variable d atom 0.0016+0.0008*(id%7)/6\nset group all diameter 0.002 density 2650\n"
    "set group all diameter v_d\n"
    "fix m1 all property/global kn peratomtypepair 1 1.0e4\n"
    "fix m2 all property/global kt peratomtypepair 1 5.0e3\n"
    "fix m3 all property/global gamman peratomtypepair 1 0.0\n"
    "fix m4 all property/global gammat peratomtypepair 1 0.0\n"
    "fix m5 all property/global coefficientFriction peratomtypepair 1 0.3\n"
    "pair_style gran model hooke/stiffness tangential history\npair_coeff * *\n"
    "timestep 2e-6\nneighbor 0.0003 bin\nneigh_modify delay 0\n"
    "fix nve all nve/sphere\nfix damp all damping/local 0.7\n"
    "compute p all pressure thermo_temp pair\n";

// Material and contact law used by the small cases: LIGGGHTS' own linear spring (constant kn, kt), no dashpots.
std::string linear_contacts(double kn, double kt, double mu) {
  char buf[600];
  std::snprintf(buf, sizeof buf,
                "fix m1 all property/global kn peratomtypepair 1 %.17g\n"
                "fix m2 all property/global kt peratomtypepair 1 %.17g\n"
                "fix m3 all property/global gamman peratomtypepair 1 0.0\n"
                "fix m4 all property/global gammat peratomtypepair 1 0.0\n"
                "fix m5 all property/global coefficientFriction peratomtypepair 1 %.17g\n"
                "pair_style gran model hooke/stiffness tangential history\npair_coeff * *\n",
                kn, kt, mu);
  return buf;
}

// Fluctuation velocity u = v - rate (x - c) of atom `tag` in a cell deforming about its centre c.
bool fluctuation(LammpsSession &s, int tag, const double rate[3], double u[3]) {
  double x[3], v[3];
  if (!s.velocity(tag, v) || !s.position(tag, x)) return false;
  LAMMPS_NS::Domain *dom = s.lmp()->domain;
  for (int k = 0; k < 3; k++) u[k] = v[k] - rate[k] * (x[k] - 0.5 * (dom->boxlo[k] + dom->boxhi[k]));
  return true;
}

}  // namespace

TEST(FixServoPeriodic, AffineRemapAndMaxRateWithoutContacts) {
  LammpsSession s;
  s.commands(
      "units si\natom_style sphere\natom_modify map array\nboundary p p p\nnewton off\n"
      "communicate single vel yes\nregion box block 0 0.02 0 0.03 0 0.04 units box\ncreate_box 1 box\n"
      "create_atoms 1 single 0.003 0.004 0.005 units box\ncreate_atoms 1 single 0.017 0.021 0.033 units box\n"
      "set group all diameter 0.001 density 2650\n"
      "fix m1 all property/global kn peratomtypepair 1 1.0e4\n"
      "fix m2 all property/global kt peratomtypepair 1 5.0e3\n"
      "fix m3 all property/global gamman peratomtypepair 1 0.0\n"
      "fix m4 all property/global gammat peratomtypepair 1 0.0\n"
      "fix m5 all property/global coefficientFriction peratomtypepair 1 0.3\n"
      "pair_style gran model hooke/stiffness tangential history\npair_coeff * *\n"
      "timestep 1e-5\nneighbor 0.0005 bin\nneigh_modify delay 0\nfix nve all nve/sphere\n"
      "fix servo all servo/periodic mode iso target 5e4 5e4 5e4 maxrate 2 gain auto 0.5 kn 1e4\n"
      "thermo_style custom step f_servo[1] f_servo[7]\nrun 1000\n");
  const double shrink = std::pow(1.0 - 2.0 * 1e-5, 1000);
  const double l0[3] = {0.02, 0.03, 0.04};
  const double x0[2][3] = {{0.003, 0.004, 0.005}, {0.017, 0.021, 0.033}};
  LAMMPS_NS::Domain *dom = s.lmp()->domain;
  for (int k = 0; k < 3; k++) {
    EXPECT_NEAR(dom->prd[k], l0[k] * shrink, 1e-14);
    EXPECT_NEAR(0.5 * (dom->boxlo[k] + dom->boxhi[k]), 0.5 * l0[k], 1e-15);  // about the centre
    EXPECT_NEAR(ev(s, "f_servo[" + std::to_string(7 + k) + "]"), -2.0, 1e-15);
  }
  for (int tag = 1; tag <= 2; tag++) {
    double x[3];
    if (!s.position(tag, x)) continue;
    for (int k = 0; k < 3; k++)
      EXPECT_NEAR((x[k] - dom->boxlo[k]) / dom->prd[k], x0[tag - 1][k] / l0[k], 1e-12) << "atom " << tag;
  }
}


// The velocities carry the cell's affine field; an atom leaving through the moving hi face re-enters at lo with
// its velocity shifted by -dL/dt (the affine field's jump over one period), so its fluctuation velocity
// u = v - rate (x - c) is the same before and after (no kick), and unfix gives u back as the velocity.
TEST(FixServoPeriodic, FluctuationVelocityKeptAcrossMovingBoundary) {
  LammpsSession s;
  s.commands(
      "units si\natom_style sphere\natom_modify map array\nboundary p p p\nnewton off\n"
      "communicate single vel yes\nregion box block 0 0.02 0 0.02 0 0.02 units box\ncreate_box 1 box\n"
      "create_atoms 1 single 0.0195 0.01 0.01 units box\nset group all diameter 0.001 density 2650\n"
      "velocity all set 1.0 0 0 units box\n" +
      linear_contacts(1e4, 5e3, 0.3) +
      "timestep 1e-5\nneighbor 0.0005 bin\nneigh_modify delay 0\nfix nve all nve/sphere\n"
      "fix servo all servo/periodic mode iso target 5e4 5e4 5e4 maxrate 2 gain auto 0.5 kn 1e4\n"
      "run 200\n");
  const double rate[3] = {-2.0, -2.0, -2.0};  // no contacts: the servo compresses at maxrate
  double x[3], u[3];
  if (s.position(1, x)) {
    ASSERT_LT(x[0], 0.01) << "test set-up: the atom must have crossed the x boundary";
    ASSERT_TRUE(fluctuation(s, 1, rate, u));
    EXPECT_NEAR(u[0], 1.0, 1e-12);
    EXPECT_NEAR(u[1], 0.0, 1e-15);
    EXPECT_NEAR(u[2], 0.0, 1e-15);
  }
  s.command("unfix servo");
  double v[3];
  if (s.velocity(1, v)) {
    EXPECT_NEAR(v[0], 1.0, 1e-12) << "unfix must take the affine field out of the velocities";
    EXPECT_NEAR(v[1], 0.0, 1e-15);
  }
}

// BCC pair: atoms at a cube's corner and centre, every contact on a body diagonal, so any homogeneous strain of
// the cell is carried out purely affinely (the forces on each atom cancel by symmetry). The cell holds 3 x 3 x 3
// lattice cells (54 atoms): LIGGGHTS keys a contact's history by the partner's tag, so a single cell, in which
// one atom touches 8 images of the same partner, would mix the histories at each neighbour-list build.
// fix freeze zeroes the (symmetric, vanishing) net forces and torques: once the contacts slide, the BCC lattice
// has no tangential stiffness left and round-off would pick a non-affine mechanism (measured: fluctuation
// velocities of 1e-2 m/s from 0.4 % strain on); the atoms then move with the affine field they were given. z is shortened by the
// servo (x, y held by a vanishing gain). Each contact's branch vector d = (a/2)(sx, sy, s sz), s = Lz / a, so
//   normal:      Fn = kn (2R - |d|),  |d| = (a/2) sqrt(2 + s^2)
//   tangential:  |u_t| = integral from s to 1 of (a/2) sqrt(1 - n_z^2) ds',  n_z = s' / sqrt(2 + s'^2)
// (the relative displacement's part in the tangent plane, turned with it), Ft = kt |u_t| until Ft = mu Fn.
// Fn and Ft are read from the contact stress (compute pressure on the pair virial, 8 equal contacts):
//   sigma_zz V / (4 a m) = Fn p^2 + Ft p q,   sigma_xx V / (4 a m) = nx^2 (Fn - Ft p / q),
//   m = sqrt(2 + s^2), p = n_z = s / m, q = sqrt(1 - p^2), nx = 1 / m.
TEST(FixServoPeriodic, BccPairShearSpringSeesTheAffineSliding) {
  const double a = 0.002, kn = 1.0e5, kt = 5.0e4, mu = 0.5, rate = -1.0, dt = 1e-6;
  const double radius = 1.0005 * a * std::sqrt(3.0) / 4.0;
  char geometry[600];
  std::snprintf(geometry, sizeof geometry,
                "units si\natom_style sphere\natom_modify map array\nboundary p p p\nnewton off\n"
                "communicate single vel yes\nlattice bcc %.17g origin 0.25 0.25 0.25\n"
                "region box block 0 3 0 3 0 3 units lattice\ncreate_box 1 box\ncreate_atoms 1 box\n"
                "set group all diameter %.17g density 2650\n",
                a, 2.0 * radius);
  LammpsSession s;
  s.commands(std::string(geometry) + linear_contacts(kn, kt, mu) +
             "timestep 1e-6\nneighbor 0.0002 bin\nneigh_modify delay 0\nfix nve all nve/sphere\n"
             "fix hold all freeze\n"
             "compute p all pressure thermo_temp pair\nthermo_style custom step c_p[1] c_p[3]\n"
             "fix servo all servo/periodic mode triax axis z rate -1 sigma3 1e5 maxrate 2 gain value 1e-30\n");
  auto expected_ut = [&](double s_end) {  // Simpson's rule, 2000 intervals
    const int n = 2000;
    double sum = 0.0;
    for (int i = 0; i <= n; i++) {
      const double sp = s_end + (1.0 - s_end) * i / n;
      const double pz = sp / std::sqrt(2.0 + sp * sp);
      const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      sum += w * 0.5 * a * std::sqrt(1.0 - pz * pz);
    }
    return sum * (1.0 - s_end) / (3.0 * n);
  };
  bool slipped = false, checked_elastic = false;
  int steps = 0;
  for (int block = 0; block < 30; block++) {
    s.command("run 500");
    steps += 500;
    const double sgm = std::pow(1.0 + rate * dt, steps);
    ASSERT_NEAR(s.lmp()->domain->prd[2] / (3.0 * a), sgm, 1e-12);
    const double m = std::sqrt(2.0 + sgm * sgm), p = sgm / m, q = std::sqrt(1.0 - p * p), nx2 = 1.0 / (m * m);
    const double volume = a * a * a * sgm;  // per lattice cell: 8 contacts
    const double A = ev(s, "c_p[3]") * volume / (4.0 * a * m), B = ev(s, "c_p[1]") * volume / (4.0 * a * m);
    const double ft = q * (A - p * p * B / nx2) / p;
    const double fn = A - ft * p * q;  // divided by p^2 below
    const double fn_read = fn / (p * p);
    const double fn_expected = kn * (2.0 * radius - 0.5 * a * m);
    const double ft_elastic = kt * expected_ut(sgm);
    EXPECT_NEAR(fn_read, fn_expected, 1e-6 * fn_expected) << "strain " << 1.0 - sgm;
    if (ft_elastic < mu * fn_expected * (1.0 - 1e-3)) {
      EXPECT_NEAR(ft, ft_elastic, 1e-3 * ft_elastic) << "elastic, strain " << 1.0 - sgm;
      if (1.0 - sgm >= 0.0025 && !checked_elastic) {
        if (s.lmp()->comm->me == 0)
          std::printf("  BCC pair at %.3f %% z strain: Ft %.6g N, kt |u_t| %.6g N, Fn %.6g N\n", 100 * (1 - sgm), ft,
                      ft_elastic, fn_read);
        checked_elastic = true;
      }
    } else if (ft_elastic > mu * fn_expected * (1.0 + 1e-3)) {
      EXPECT_NEAR(ft, mu * fn_expected, 1e-6 * mu * fn_expected) << "sliding, strain " << 1.0 - sgm;
      slipped = true;
    }
  }
  EXPECT_TRUE(checked_elastic) << "test set-up: 0.25 % strain must be reached before the contacts slip";
  EXPECT_TRUE(slipped) << "test set-up: the contacts must reach the Coulomb limit";
}

// Local damping acts on the fluctuation only. Two contact-free atoms in a cell compressed at maxrate (affine
// velocity rate (z - c) of either sign, 0.014 m/s) under a constant force along +z (fix addforce), starting with
// the fluctuation u = 1 mm/s up: u accelerates at (1 - alpha) F / m whatever the sign of the affine velocity. Damping the full velocity would
// give (1 + alpha) F / m to the atom above the centre, whose full velocity points down.
TEST(FixServoPeriodic, LocalDampingLeavesTheAffineMotionAlone) {
  const double alpha = 0.7, force = 1e-6, dt = 1e-5;
  const int steps = 300;
  LammpsSession s;
  s.commands(
      "units si\natom_style sphere\natom_modify map array\nboundary p p p\nnewton off\n"
      "communicate single vel yes\nregion box block 0 0.02 0 0.02 0 0.02 units box\ncreate_box 1 box\n"
      "create_atoms 1 single 0.005 0.005 0.017 units box\ncreate_atoms 1 single 0.015 0.015 0.003 units box\n"
      "set group all diameter 0.001 density 2650\n" +
      linear_contacts(1e4, 5e3, 0.3) +
      "timestep 1e-5\nneighbor 0.0005 bin\nneigh_modify delay 0\nfix nve all nve/sphere\n"
      "velocity all set 0 0 1e-3 units box\nfix push all addforce 0 0 1e-6\nfix damp all damping/local 0.7\n"
      "fix servo all servo/periodic mode iso target 5e4 5e4 5e4 maxrate 2 gain auto 0.5 kn 1e4\n"
      "run 300\n");
  const double mass = 2650.0 * 4.0 / 3.0 * 3.14159265358979323846 * std::pow(0.0005, 3);
  const double rate[3] = {-2.0, -2.0, -2.0};
  for (int tag = 1; tag <= 2; tag++) {
    double u[3];
    if (!fluctuation(s, tag, rate, u)) continue;
    const double expected = 1e-3 + (1.0 - alpha) * force / mass * steps * dt;  // u0 = 1e-3 m/s > 0 throughout
    EXPECT_NEAR(u[2], expected, 1e-9 * expected) << "atom " << tag;
    EXPECT_NEAR(u[0], 0.0, 1e-15);
  }
}

// A frictionless 512-particle specimen at rest (its equilibrium needs no shear spring, so the data file, which
// keeps no contact history, holds the state exactly), then friction 0.3 and one step of axial compression by the
// servo (z at rate r, x and y fixed). The stress change of that step must be the affine (Voigt) response of the
// contact network, computed here from the specimen's contact list: with the branch increment dd = eps d_z e_z
// (eps = r dt) of every contact, images included,
//   df = -kn (n.dd) n + kn delta (dd - (n.dd) n) / |d| - kt (dd - (n.dd) n)      (normal, its turn, shear spring)
//   d sigma_kk = (1/V) sum_c (dd_k f_k + d_k df_k) - sigma_kk eps
// (sigma = (1/V) sum d (x) f, compression positive; the volume grows by eps). One step is exact to first order:
// the out-of-balance forces that the affine strain creates move the atoms only from the next step on. The
// same step with rate 0 is subtracted, which removes the drift of the specimen's residual forces. The earlier
// positions-only remap misses the -kt term (a large share of d sigma at kt = kn / 2).
// LIGGGHTS' fix deform ... remap v is no reference to round-off: it moves its box after the drift, so its
// images run one step behind, and its first step gives the contacts across the boundary one step of sliding
// (measured: 1.7 Pa extra in a first zz increment of 5.7 Pa).
TEST(FixServoPeriodic, AxialCompressionStepIsTheAffineElasticResponse) {
  int nprocs = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &nprocs);  // the 1- and 2-rank runs may share this folder at the same time
  const std::string data = "servo_periodic_packing_np" + std::to_string(nprocs) + ".data";
  const double kn = 1.0e4, kt = 5.0e3, r = -0.5, dt = 2e-6;
  {
    LammpsSession s;
    s.commands(kPacking);
    s.commands("fix m5 all property/global coefficientFriction peratomtypepair 1 0.0\n"
               "fix servo all servo/periodic mode iso target 5e4 5e4 5e4 maxrate 5 gain auto 0.5 kn 1e4\n"
               "run 36000\nunfix servo\nrun 20000\nunfix damp\n");
    LAMMPS_NS::Atom *atom = s.lmp()->atom;  // the specimen at rest (LIGGGHTS' set/velocity have no omega)
    for (int i = 0; i < atom->nlocal; i++)
      for (int k = 0; k < 3; k++) atom->v[i][k] = atom->omega[i][k] = 0.0;
    s.command("write_data " + data);
  }
  const std::string setup =
      "units si\natom_style sphere\natom_modify map array\nboundary p p p\nnewton off\n"
      "communicate single vel yes\nread_data " + data + "\n" + linear_contacts(kn, kt, 0.3) +
      "timestep 2e-6\nneighbor 0.0003 bin\nneigh_modify delay 0\nfix nve all nve/sphere\n"
      "compute p all pressure thermo_temp pair\nthermo_style custom step c_p[1] c_p[2] c_p[3]\nrun 0\n";
  LammpsSession a, a0;
  a.commands(setup);
  a0.commands(setup);
  // The contact list of the specimen, gathered by tag (positions, radii, box).
  LAMMPS_NS::Atom *atom = a.lmp()->atom;
  const int n = static_cast<int>(atom->natoms);
  std::vector<double> local(4 * n, 0.0), all(4 * n, 0.0);
  for (int i = 0; i < atom->nlocal; i++) {
    const int t = atom->tag[i] - 1;
    for (int k = 0; k < 3; k++) local[4 * t + k] = atom->x[i][k];
    local[4 * t + 3] = atom->radius[i];
  }
  MPI_Allreduce(local.data(), all.data(), 4 * n, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  const double *prd = a.lmp()->domain->prd;
  const double volume = prd[0] * prd[1] * prd[2], eps = r * dt;
  double sigma0[3] = {0.0, 0.0, 0.0}, dsigma[3] = {0.0, 0.0, 0.0};
  int contacts = 0;
  for (int i = 0; i < n; i++)
    for (int j = i + 1; j < n; j++) {
      double d[3], dist2 = 0.0;
      for (int k = 0; k < 3; k++) {
        d[k] = all[4 * i + k] - all[4 * j + k];
        d[k] -= prd[k] * std::round(d[k] / prd[k]);  // nearest image
        dist2 += d[k] * d[k];
      }
      const double dist = std::sqrt(dist2), delta = all[4 * i + 3] + all[4 * j + 3] - dist;
      if (delta <= 0.0) continue;
      contacts++;
      double nrm[3], f[3], dd[3] = {0.0, 0.0, eps * d[2]};
      for (int k = 0; k < 3; k++) nrm[k] = d[k] / dist;
      const double ndd = nrm[0] * dd[0] + nrm[1] * dd[1] + nrm[2] * dd[2];
      for (int k = 0; k < 3; k++) {
        f[k] = kn * delta * nrm[k];
        const double tangential = dd[k] - ndd * nrm[k];
        const double df = -kn * ndd * nrm[k] + kn * delta * tangential / dist - kt * tangential;
        sigma0[k] += d[k] * f[k] / volume;
        dsigma[k] += (dd[k] * f[k] + d[k] * df) / volume;
      }
    }
  for (int k = 0; k < 3; k++) dsigma[k] -= sigma0[k] * eps;
  const double measured0[3] = {ev(a, "c_p[1]"), ev(a, "c_p[2]"), ev(a, "c_p[3]")};
  a.command("fix servo all servo/periodic mode triax axis z rate -0.5 sigma3 5e4 maxrate 1 gain value 1e-30");
  a0.command("fix servo all servo/periodic mode triax axis z rate 0 sigma3 5e4 maxrate 1 gain value 1e-30");
  a.command("run 1");
  a0.command("run 1");
  for (int k = 0; k < 3; k++) {
    const std::string c = "c_p[" + std::to_string(k + 1) + "]";
    EXPECT_NEAR(measured0[k], sigma0[k], 1e-9 * sigma0[k]) << "contact list reproduces the stress, component " << k;
    const double ds = ev(a, c) - ev(a0, c);
    EXPECT_NEAR(ds, dsigma[k], 2e-5 * std::fabs(dsigma[k])) << "component " << k;
    if (a.lmp()->comm->me == 0)
      std::printf("  one step of axial strain %.2g (%d contacts), d sigma_%c: servo %.8g Pa, affine response %.8g Pa\n",
                  eps, contacts, "xyz"[k], ds, dsigma[k]);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  if (a.lmp()->comm->me == 0) std::remove(data.c_str());
}

TEST(FixServoPeriodic, IsotropicThenTriaxialLoading) {
  const double target = 5.0e4;  // Pa
  LammpsSession s;
  s.commands(kPacking);
  s.commands("fix servo all servo/periodic mode iso target 5e4 5e4 5e4 maxrate 5 gain auto 0.5 kn 1e4\n"
             "thermo_style custom step c_p[1] c_p[2] c_p[3] f_servo[10]\nthermo 1000\nrun 36000\n");
  // hold: 10 samples over 10000 steps, each component within 1 % (compute pressure, independent of the fix)
  double worst = 0.0;
  for (int n = 0; n < 10; n++) {
    s.command("run 1000");
    for (int k = 1; k <= 3; k++) {
      const double sk = ev(s, "c_p[" + std::to_string(k) + "]");
      worst = std::fmax(worst, std::fabs(sk / target - 1.0));
      EXPECT_NEAR(sk, target, 0.01 * target) << "sample " << n << " component " << k;
    }
  }
  const double porosity = ev(s, "f_servo[10]");
  if (s.lmp()->comm->me == 0)
    std::printf("  isotropic: worst stress deviation %.3g %% over 10000 steps, porosity %.4f\n", 100 * worst,
                porosity);
  EXPECT_LT(porosity, 0.45);  // a dense packing, not a gas held by a numerical artefact

  // Triaxial: z shortened at 2 /s, x and y held at 50 kPa.
  const double lz0 = s.lmp()->domain->prd[2];
  s.commands("unfix servo\n"
             "fix servo all servo/periodic mode triax axis z rate -2 sigma3 5e4 maxrate 5 gain auto 0.5 kn 1e4\n");
  double worst_lateral = 0.0, szz = 0.0;
  const int blocks = 10, per_block = 2000;
  for (int n = 0; n < blocks; n++) {
    s.command("run " + std::to_string(per_block));
    for (int k = 1; k <= 2; k++) {
      const double sk = ev(s, "c_p[" + std::to_string(k) + "]");
      worst_lateral = std::fmax(worst_lateral, std::fabs(sk / target - 1.0));
      EXPECT_NEAR(sk, target, 0.03 * target) << "triax block " << n << " lateral component " << k;
    }
    szz = ev(s, "c_p[3]");
  }
  const double lz_expected = lz0 * std::pow(1.0 - 2.0 * 2e-6, blocks * per_block);
  EXPECT_NEAR(s.lmp()->domain->prd[2], lz_expected, 1e-12 * lz0);
  if (s.lmp()->comm->me == 0)
    std::printf("  triaxial: axial strain %.4f, sigma_zz %.4g Pa (ratio %.3f), worst lateral deviation %.3g %%\n",
                s.lmp()->domain->prd[2] / lz0 - 1.0, szz, szz / target, 100 * worst_lateral);
  EXPECT_GT(szz, 1.3 * target);  // the sample carries a deviatoric load
}
