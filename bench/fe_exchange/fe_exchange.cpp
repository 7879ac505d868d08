// fe_exchange: replays coupling exchanges on the shellfe partner without the DEM (bench/fe_exchange/run.sh).
//
//   fe_exchange INPUT [-preload P] [-preload_dt s] [-settle S] [-exchanges M] [-dt s] [-sand_height H] [-trace FILE]
//               [-force_noise a (0.02)] [-stiffness_noise b (0.02)]
//               [PETSc options, e.g. -shell_tangent_reuse 50 -log_view]
//
// INPUT is a shellfe input with `partner` commands (run.sh writes in.hload's plates). The driver calls the same
// ShellfePartner as `shellfe -partner` in the same order as the structure server does (set_forces, advance,
// positions, velocities, reactions), with synthetic sand forces and interface stiffnesses: a contact pressure
// p(z) = 50 kPa (1 + 0.3 (H - z)/H) (1 + 100 d) (d: head displacement [m]) on the contact-face nodes below the
// sand height, with a fixed random pattern (+-20 %) and a new +-a (2 %) per node each exchange, wall friction 0.3 p
// downward, and the secant interface stiffness K = 3e9 N/m^3 per unit node area normal to the plate (half of it in
// the plane), with a fixed +-30 % pattern and a new +-b (2 %) each exchange; the sand answers the face's last move
// elastically, -K v dt (v, dt: the face velocity and interval of the last exchange; the sand relaxes within one
// interval), so that the plates move on smoothly between exchanges as in the coupled run. P untimed exchanges of preload_dt load the
// plates (head moved to v_head P preload_dt), S untimed exchanges of dt (in.hload: 50 steps of 4e-6 s) let them settle
// into the exchanges' rhythm, then M timed exchanges of dt follow (defaults P 30, preload_dt 2e-3 s, S 50, M 100).
//
// Prints one line "fe_exchange key=value ..." with the wall time per exchange, the Newton iterations, tangents
// and factorisations per exchange, the per-call times of PETSc's events (MatSolve: the limit, one solve with a
// factorised matrix) and the final head reaction. -trace FILE writes the head reaction after every timed exchange.
#include <petscksp.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "shellfe/input.h"
#include "shellfe_partner.h"

namespace {

struct Event {
  double time = 0;
  int count = 0;
};

Event event(PetscLogStage stage, const char *name) {
  PetscLogEvent id;
  PetscEventPerfInfo info;
  Event e;
  if (PetscLogEventGetId(name, &id)) return e;
  if (PetscLogEventGetPerfInfo(stage, id, &info)) return e;
  e.time = info.time;
  e.count = info.count;
  return e;
}

int run(const char *path) {
  PetscInt preload = 30, settle = 50, exchanges = 100;
  PetscReal preload_dt = 2e-3, dt = 50 * 4e-6, H = 0.16, f_noise = 0.02, k_noise = 0.02;
  char trace[PETSC_MAX_PATH_LEN] = "";
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-preload", &preload, NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-settle", &settle, NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-exchanges", &exchanges, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-preload_dt", &preload_dt, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-dt", &dt, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-sand_height", &H, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-force_noise", &f_noise, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-stiffness_noise", &k_noise, NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-trace", trace, sizeof trace, NULL));
  int rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);

  const shellfe::Problem p = shellfe::read_input(path);
  shellfe::ShellfePartner partner(p, PETSC_COMM_WORLD);
  const dspile::coupling::ShellMesh mesh = partner.mesh();
  const int N = (int)mesh.num_nodes();
  const shellfe::PartnerSpec spec = shellfe::read_partner_spec(p);
  const double v_head = spec.heads.empty() ? 0.0 : spec.heads[0].velocity;
  // node areas (A/4 of each element), the direction toward the sand (the contact-face offset), the sand's nodes
  std::vector<double> area(N, 0.0), toward(3 * N, 0.0);
  for (const auto &q : p.mesh.quads) {
    const shellfe::Vec3 d1 = p.mesh.nodes[q[2]] - p.mesh.nodes[q[0]], d2 = p.mesh.nodes[q[3]] - p.mesh.nodes[q[1]];
    const double A = 0.5 * d1.cross(d2).norm();
    for (int n : q) area[n] += A / 4;
  }
  const std::vector<double> &off = partner.offsets();
  std::vector<char> sand(N, 0);
  for (int n = 0; n < N; ++n) {
    const double z = p.mesh.nodes[n](2), len = std::sqrt(off[3 * n] * off[3 * n] + off[3 * n + 1] * off[3 * n + 1] + off[3 * n + 2] * off[3 * n + 2]);
    for (int c = 0; c < 3; ++c) toward[3 * n + c] = len > 0 ? off[3 * n + c] / len : 0.0;
    sand[n] = z >= -1e-9 && z <= H + 1e-9 && len > 0;
  }
  std::mt19937_64 rng(20261216);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::vector<double> pattern_p(N), pattern_k(N);
  for (int n = 0; n < N; ++n) pattern_p[n] = 1 + 0.2 * uni(rng), pattern_k[n] = 1 + 0.3 * uni(rng);

  std::vector<double> f(3 * N), k(3 * N), v(3 * N, 0.0);
  double h_last = 0;
  double t = 0;
  std::int64_t step = 0;
  auto exchange = [&](double h) {
    const double d = v_head * (t + h);
    for (int n = 0; n < N; ++n) {
      for (int c = 0; c < 3; ++c) f[3 * n + c] = 0, k[3 * n + c] = 0;
      if (!sand[n]) continue;
      const double z = p.mesh.nodes[n](2);
      const double pr = 5e4 * (1 + 0.3 * (H - z) / H) * (1 + 100 * d) * pattern_p[n] * (1 + f_noise * uni(rng));
      const double kn = 3e9 * area[n] * pattern_k[n] * (1 + k_noise * uni(rng)), kt = 0.5 * kn;
      for (int c = 0; c < 3; ++c) {
        const double nc = toward[3 * n + c];
        f[3 * n + c] = -pr * area[n] * nc;  // the sand pushes the plate away from it
        k[3 * n + c] = kt + (kn - kt) * nc * nc;  // diagonal of kn n n^T + kt (I - n n^T)
      }
      f[3 * n + 2] -= 0.3 * pr * area[n];  // wall friction
      // the sand's elastic response to the face's last move (the sand relaxes in one interval)
      for (int c = 0; c < 3; ++c) f[3 * n + c] -= k[3 * n + c] * v[3 * n + c] * h_last;
    }
    step += 50;
    partner.set_forces(step, f, k);
    partner.advance(step, h);
    t += h;
    (void)partner.positions();
    v = partner.velocities();
    h_last = h;
    std::array<double, 3> r{};
    for (const std::string &s : mesh.reaction_sets) r = partner.reaction(s), (void)r;
    return partner.reaction(mesh.reaction_sets.at(0))[0];
  };

  for (PetscInt i = 0; i < preload; ++i) exchange(preload_dt);
  for (PetscInt i = 0; i < settle; ++i) exchange(dt);
  PetscLogStage stage;
  PetscCall(PetscLogStageRegister("Exchanges", &stage));
  std::FILE *tf = (rank == 0 && trace[0]) ? std::fopen(trace, "w") : nullptr;
  if (tf) std::fprintf(tf, "exchange,head_displacement_m,head_reaction_x_N\n");
  double R = 0;
  PetscCall(PetscLogStagePush(stage));
  const double t0 = MPI_Wtime();
  for (PetscInt i = 0; i < exchanges; ++i) {
    R = exchange(dt);
    if (tf) std::fprintf(tf, "%d,%.9e,%.12e\n", (int)i + 1, v_head * t, R);
  }
  const double wall = MPI_Wtime() - t0;
  PetscCall(PetscLogStagePop());
  if (tf) std::fclose(tf);
  const Event solve = event(stage, "MatSolve"), lu = event(stage, "MatLUFactorNum"), lus = event(stage, "MatLUFactorSym"),
              tan = event(stage, "ShellTangent"), frc = event(stage, "ShellIntForce"), ksp = event(stage, "KSPSolve"),
              pcs = event(stage, "PCSetUp");
  double umax = 0;
  for (const shellfe::Vec3 &u : partner.solver().displacements()) umax = std::max(umax, u.norm());
  const double M = (double)exchanges;
  auto per_call = [](const Event &e) { return e.count ? 1e3 * e.time / e.count : 0.0; };
  if (rank == 0)
    std::printf("fe_exchange nodes=%d dofs=%d elements=%zu exchanges=%d ms_per_exchange=%.4f newton_per_exchange=%.3f "
                "tangents_per_exchange=%.4f factorisations_per_exchange=%.4f ms_matsolve=%.4f ms_factor=%.4f "
                "ms_symbolic_total=%.3f ms_tangent=%.4f ms_force=%.4f ms_ksp_per_exchange=%.4f "
                "ms_linear_per_exchange=%.4f ms_tangent_per_exchange=%.4f ms_force_per_exchange=%.4f head_disp_m=%.9e head_reaction_N=%.12e "
                "umax_m=%.12e\n",
                N, 6 * N, p.mesh.quads.size(), (int)exchanges, 1e3 * wall / M, ksp.count / M, tan.count / M, lu.count / M,
                per_call(solve), per_call(lu), 1e3 * lus.time, per_call(tan), per_call(frc), 1e3 * ksp.time / M,
                1e3 * (ksp.time + pcs.time) / M, 1e3 * tan.time / M, 1e3 * frc.time / M, v_head * t, R, umax);
  return 0;
}

}  // namespace

int main(int argc, char **argv) {
  PetscCall(PetscInitialize(&argc, &argv, NULL, "fe_exchange INPUT [options]\n"));
  PetscCall(PetscLogDefaultBegin());
  int rc = 0;
  if (argc < 2 || argv[1][0] == '-') {
    std::fprintf(stderr, "usage: fe_exchange INPUT [-preload P] [-exchanges M] [-dt s] [PETSc options]\n");
    rc = 1;
  } else {
    try {
      rc = run(argv[1]);
    } catch (const std::exception &e) {
      std::fprintf(stderr, "ERROR: fe_exchange: %s\n", e.what());
      rc = 1;
    }
  }
  PetscCall(PetscFinalize());
  return rc;
}
