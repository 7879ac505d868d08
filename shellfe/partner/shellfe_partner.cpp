#include "shellfe_partner.h"

#include <algorithm>

namespace shellfe {

namespace cpl = dspile::coupling;

namespace {
// Partner mode with modified Newton (tangent_reuse > 0): the factorised tangent may serve many exchanges (it is
// refreshed when the residual falls by less than -shell_tangent_refresh_ratio per iteration), so the input's
// count is raised to at least this unless -shell_tangent_reuse is given (bench/fe_exchange: 120 elements per plate,
// 10 iterations: a tangent every 3 exchanges, 100: every 11).
constexpr int kPartnerTangentReuse = 100;

shellfe::Problem partner_problem(const shellfe::Problem &p) {
  shellfe::Problem q = p;
  PetscBool given = PETSC_FALSE;
  if (PetscOptionsHasName(NULL, "shell_", "-tangent_reuse", &given)) given = PETSC_FALSE;
  if (!given && q.analysis.nonlinear && q.analysis.tangent_reuse > 0)
    q.analysis.tangent_reuse = std::max(q.analysis.tangent_reuse, kPartnerTangentReuse);
  return q;
}
}  // namespace

ShellfePartner::ShellfePartner(const shellfe::Problem &problem, std::vector<ShellfePlate> plates,
                               std::vector<std::string> reaction_sets, std::vector<PrescribedMotion> motions,
                               MPI_Comm comm)
    : comm_(comm), solver_(new shellfe::Solver(partner_problem(problem), comm)), motions_(std::move(motions)) {
  const std::vector<shellfe::Vec3> &X = solver_->reference_coordinates();
  for (std::size_t i = 0; i < X.size(); ++i) {
    mesh_.node_ids.push_back(static_cast<std::int64_t>(i) + 1);  // FE node ids: 1-based shellfe indices
    for (int d = 0; d < 3; ++d) mesh_.coords.push_back(X[i](d));
  }
  for (std::size_t p = 0; p < plates.size(); ++p) {
    for (int e : problem.mesh.element_set(plates[p].element_set)) {
      for (int n : problem.mesh.quads[e]) mesh_.elem_nodes.push_back(n + 1);
      mesh_.elem_plate.push_back(static_cast<std::int32_t>(p));
    }
    mesh_.plates.push_back(cpl::Plate{plates[p].element_set, problem.section.thickness, plates[p].sand_side});
  }
  mesh_.reaction_sets = std::move(reaction_sets);
  const std::vector<double> face = cpl::offset_to_contact_face(mesh_, mesh_.coords);
  offsets_.resize(face.size());
  for (std::size_t i = 0; i < face.size(); ++i) offsets_[i] = face[i] - mesh_.coords[i];
}

std::vector<ShellfePlate> partner_plates(const PartnerSpec &spec) {
  if (spec.plates.empty())
    throw Error("partner mode: no plate in contact with the sand (add 'partner plate ELEMSET sand_side +1|-1')");
  std::vector<ShellfePlate> out;
  for (const PartnerSpec::Plate &pl : spec.plates) out.push_back({pl.element_set, pl.sand_side});
  return out;
}

std::vector<PrescribedMotion> partner_motions(const PartnerSpec &spec) {
  std::vector<PrescribedMotion> out;
  for (const PartnerSpec::Head &h : spec.heads) out.push_back({h.set, h.dof, h.velocity});
  return out;
}

namespace {
// The problem with its partner heads prescribed (prescribe_heads), as the partner's solver needs it.
Problem with_heads(const Problem &p, const PartnerSpec &spec) {
  Problem q = p;
  prescribe_heads(q, spec.heads);
  return q;
}
}  // namespace

ShellfePartner::ShellfePartner(const shellfe::Problem &problem, MPI_Comm comm)
    : ShellfePartner(problem, read_partner_spec(problem), comm) {}

ShellfePartner::ShellfePartner(const shellfe::Problem &problem, const PartnerSpec &spec, MPI_Comm comm)
    : ShellfePartner(with_heads(problem, spec), partner_plates(spec), spec.reactions, partner_motions(spec), comm) {
  stated_motion_ = spec.extrapolated_motion;
  extrapolated_motion_ = stated_motion_.value_or(false);
}

namespace {
std::vector<cpl::HeadMotion> as_scheme_heads(const std::vector<PrescribedMotion> &motions) {
  std::vector<cpl::HeadMotion> out;
  for (const PrescribedMotion &m : motions) out.push_back({m.set, dof_name(m.dof), m.velocity});
  return out;
}
}  // namespace

void ShellfePartner::accept_scheme(const cpl::CouplingScheme &scheme) {
  const std::string mismatch = "coupling scheme mismatch at the handshake: the DEM side (fix shell/couple) states ";
  if (stated_motion_ && *stated_motion_ != scheme.extrapolated_motion)
    throw Error(mismatch + "motion " + cpl::motion_name(scheme.extrapolated_motion) +
                ", the structure's input states partner motion " + cpl::motion_name(*stated_motion_));
  stated_motion_ = extrapolated_motion_ = scheme.extrapolated_motion;
  if (scheme.heads.empty()) return;  // the DEM input states no head motion: this partner's own, if any
  std::vector<PrescribedMotion> heads;
  for (const cpl::HeadMotion &h : scheme.heads) {
    solver_->problem().mesh.node_set(h.set);  // throws Error naming an unknown set
    heads.push_back({h.set, dof_from_name(h.dof), h.velocity});
  }
  bool same = heads.size() == motions_.size();
  for (std::size_t k = 0; same && k < heads.size(); ++k)
    same = heads[k].set == motions_[k].set && heads[k].dof == motions_[k].dof && heads[k].velocity == motions_[k].velocity;
  if (!motions_.empty() && !same)
    throw Error(mismatch + "head " + cpl::describe_heads(scheme.heads) + ", the structure's input states partner head " +
                cpl::describe_heads(as_scheme_heads(motions_)));
  if (motions_.empty()) take_heads(heads);
}

// The DEM side's heads on a partner whose input states none: each head dof becomes a prescribed dof (value 0 until
// the first exchange moves it, unless the input fixes it already or a spring holds it), as the input reader does
// for `partner head`, and the solver is built again with them (before the first exchange: nothing is lost).
void ShellfePartner::take_heads(const std::vector<PrescribedMotion> &heads) {
  shellfe::Problem q = solver_->problem();
  std::vector<PartnerSpec::Head> spec_heads;
  for (const PrescribedMotion &h : heads) spec_heads.push_back({h.set, h.dof, h.velocity});
  prescribe_heads(q, spec_heads);
  solver_.reset(new shellfe::Solver(partner_problem(q), comm_));
  motions_ = heads;
}

void ShellfePartner::set_forces(std::int64_t, const std::vector<double> &f, const std::vector<double> &k) {
  solver_->set_external_forces(f, 3);
  pending_k_ = k;  // the springs' anchor depends on the interval length, known in advance()
}

void ShellfePartner::advance(std::int64_t, double dt) {
  std::vector<double> u0;
  for (const shellfe::Vec3 &u : solver_->displacements())
    for (int d = 0; d < 3; ++d) u0.push_back(u(d));
  if (pending_k_.empty()) {
    solver_->set_interface_springs({}, {});
  } else {
    // Springs k (u - u_DEM) added to the internal force, anchored where the DEM face was when the forces were
    // taken: the sent state, or (motion extrapolate) the sent state moved on by the sent velocity times dt.
    std::vector<double> anchor = u0;
    if (extrapolated_motion_) {
      const std::vector<double> v = velocities();
      for (std::size_t i = 0; i < anchor.size() && i < v.size(); ++i) anchor[i] += v[i] * dt;
    }
    solver_->set_interface_springs(pending_k_, anchor);
  }
  time_ += dt;
  const double scale = last_dt_ > 0 ? dt / last_dt_ : 0.0;  // predictor: the last increment times dt / last dt
  last_dt_ = dt;
  prev_face_ = positions();
  for (const PrescribedMotion &m : motions_) {
    if (solver_->problem().spring_on(m.set, m.dof))
      solver_->set_spring_anchor(m.set, m.dof, m.velocity * time_);  // the actuator behind a compliant frame
    else
      solver_->set_prescribed(m.set, m.dof, m.velocity * time_);
  }
  if (solver_->problem().analysis.dynamic) {
    solver_->advance(dt);
  } else {
    solver_->predict(scale);  // no-op unless -shell_predictor (on with tangent_reuse > 0)
    solver_->solve_static(1);
  }
}

std::vector<double> ShellfePartner::contact_face(const shellfe::Solver &s, const std::vector<double> &offsets) {
  const std::vector<shellfe::Vec3> x = s.positions();
  const std::vector<shellfe::Mat3> &R = s.rotations();
  const std::vector<shellfe::Vec3> theta = s.rotation_vectors();
  const bool nonlinear = s.problem().analysis.nonlinear;
  std::vector<double> out(3 * x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const shellfe::Vec3 o(offsets[3 * i], offsets[3 * i + 1], offsets[3 * i + 2]);
    // The director turns with the node: R o (co-rotational), o + theta x o (linear, small rotations).
    const shellfe::Vec3 f = nonlinear ? shellfe::Vec3(x[i] + R[i] * o) : shellfe::Vec3(x[i] + o + theta[i].cross(o));
    for (int d = 0; d < 3; ++d) out[3 * i + d] = f(d);
  }
  return out;
}

std::vector<double> ShellfePartner::positions() { return contact_face(*solver_, offsets_); }

std::vector<double> ShellfePartner::velocities() {
  std::vector<double> out;
  if (solver_->problem().analysis.dynamic) {
    for (const shellfe::Vec3 &v : solver_->velocities())
      for (int d = 0; d < 3; ++d) out.push_back(v(d));
    return out;
  }
  // Static steps have no velocity: the face's mean velocity over the interval.
  const std::vector<double> now = positions();
  out.assign(now.size(), 0.0);
  if (last_dt_ > 0 && prev_face_.size() == now.size())
    for (std::size_t i = 0; i < now.size(); ++i) out[i] = (now[i] - prev_face_[i]) / last_dt_;
  return out;
}

std::array<double, 3> ShellfePartner::reaction(const std::string &set) {
  const shellfe::Vec6 r = solver_->reaction(set);
  return {{r(0), r(1), r(2)}};
}

// Blob: ints {sizes of the solver state, prev_face_, pending_k_}; reals {time_, last_dt_, solver state, prev_face_,
// pending_k_}. The plates, heads and reaction sets come from the input of the restarted partner (the mesh checksum,
// checked by the server, ties the blob to the same FE mesh).
dspile::coupling::PartnerStateBlob ShellfePartner::save_state() {
  dspile::coupling::PartnerStateBlob b;
  b.kind = "shellfe 1";
  const std::vector<double> solver = solver_->save_state();
  b.ints = {static_cast<std::int64_t>(solver.size()), static_cast<std::int64_t>(prev_face_.size()),
            static_cast<std::int64_t>(pending_k_.size())};
  b.reals = {time_, last_dt_};
  for (const std::vector<double> *v : {&solver, static_cast<const std::vector<double> *>(&prev_face_), static_cast<const std::vector<double> *>(&pending_k_)})
    b.reals.insert(b.reals.end(), v->begin(), v->end());
  return b;
}

void ShellfePartner::restore_state(const dspile::coupling::PartnerStateBlob &b) {
  if (b.kind != "shellfe 1")
    throw shellfe::Error("partner restart: the saved state is of kind '" + b.kind + "', not a shellfe partner state ('shellfe 1')");
  std::size_t total = 2;
  for (std::int64_t n : b.ints) total += n >= 0 ? static_cast<std::size_t>(n) : b.reals.size() + 1;
  if (b.ints.size() != 3 || total != b.reals.size())
    throw shellfe::Error("partner restart: the saved shellfe partner state is malformed (" + std::to_string(b.reals.size()) +
                         " values, the header announces " + std::to_string(total) + ")");
  const std::size_t n3 = offsets_.size();
  if ((b.ints[1] != 0 && static_cast<std::size_t>(b.ints[1]) != n3) || (b.ints[2] != 0 && static_cast<std::size_t>(b.ints[2]) != n3))
    throw shellfe::Error("partner restart: the saved state has " + std::to_string(b.ints[1] / 3) +
                         " contact-face nodes, this mesh " + std::to_string(n3 / 3));
  auto it = b.reals.begin() + 2;
  const std::vector<double> solver(it, it + b.ints[0]);
  it += b.ints[0];
  solver_->restore_state(solver);  // checks the sizes against this problem
  prev_face_.assign(it, it + b.ints[1]);
  it += b.ints[1];
  pending_k_.assign(it, it + b.ints[2]);
  time_ = b.reals[0];
  last_dt_ = b.reals[1];
}

}  // namespace shellfe
