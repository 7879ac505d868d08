#include "dem_client.h"

#include <cstring>

namespace dspile {
namespace coupling {

Message DemClient::expect(MessageType type, const std::string &awaited, std::int64_t step) {
  Message m = t_->receive(awaited, step);
  if (m.type == MessageType::Abort) {
    closed_ = true;
    throw CouplingError("the " + t_->peer() + " aborted while the DEM side waited for " + awaited + " at step " +
                        std::to_string(step) + ": " + m.text);
  }
  if (m.type != type)
    throw CouplingError("protocol error: expected " + awaited + " (" + type_name(type) + ") from the " + t_->peer() +
                        " at step " + std::to_string(step) + ", got " + type_name(m.type));
  return m;
}

void DemClient::send_input(const StructureInput &input) { t_->send(encode_structure_input(input)); }

const ShellMesh &DemClient::handshake(const HandshakeRequest &req) {
  Message hello;
  hello.type = MessageType::Hello;
  hello.ints = {kProtocolVersion, kUnitsSI};
  CouplingScheme scheme;
  scheme.interval_steps = req.interval_steps;
  scheme.dt = req.dt;
  scheme.extrapolated_motion = req.extrapolated_motion;
  scheme.heads = req.heads;
  encode_scheme(scheme, hello);
  t_->send(hello);
  Message m = expect(MessageType::Mesh, "the FE mesh", 0);
  std::string refusal;
  try {
    mesh_ = decode_mesh(m);
  } catch (const CouplingError &e) {
    refusal = e.what();
  }
  if (refusal.empty() && req.expect_nodes >= 0 && req.expect_nodes != static_cast<std::int64_t>(mesh_.num_nodes()))
    refusal = "mesh mismatch at the handshake: the DEM input expects " + std::to_string(req.expect_nodes) +
              " FE nodes, the structure has " + std::to_string(mesh_.num_nodes());
  if (refusal.empty() && req.expect_elements >= 0 &&
      req.expect_elements != static_cast<std::int64_t>(mesh_.num_elements()))
    refusal = "mesh mismatch at the handshake: the DEM input expects " + std::to_string(req.expect_elements) +
              " FE elements, the structure has " + std::to_string(mesh_.num_elements());
  if (!refusal.empty()) {
    abort("DEM side refused the mesh: " + refusal);
    throw CouplingError(refusal);
  }
  Message ack;
  ack.type = MessageType::MeshAck;
  const std::uint64_t sum = mesh_.checksum();
  std::int64_t bits;
  std::memcpy(&bits, &sum, sizeof bits);
  ack.ints = {static_cast<std::int64_t>(mesh_.num_nodes()), static_cast<std::int64_t>(mesh_.num_elements()), bits};
  t_->send(ack);
  expect(MessageType::Ready, "the structure's acceptance of the handshake", 0);
  ready_ = true;
  return mesh_;
}

PartnerState DemClient::exchange(std::int64_t step, double dt, const std::vector<double> &forces,
                                 const std::vector<double> &interface_stiffness) {
  if (!connected()) throw CouplingError("coupling exchange at step " + std::to_string(step) + " without a session");
  // A NaN or inf must not reach the partner (it would poison its state): stop here, naming the node.
  for (const std::vector<double> *v : {&forces, &interface_stiffness}) {
    const long bad = first_non_finite(*v);
    if (bad < 0) continue;
    const std::string why = "non-finite " +
                            describe_nodal(mesh_, v == &forces ? "force f" : "interface stiffness k", bad, (*v)[bad]) +
                            " at step " + std::to_string(step) + " (not sent to the " + t_->peer() + ")";
    abort("DEM side: " + why);
    throw CouplingError(why);
  }
  Message f;
  f.type = MessageType::Forces;
  f.step = step;
  f.value = dt;
  f.reals = forces;
  f.ints = {interface_stiffness.empty() ? 0 : 1};
  f.reals.insert(f.reals.end(), interface_stiffness.begin(), interface_stiffness.end());
  t_->send(f);
  Message s = expect(MessageType::State, "node positions and velocities", step);
  if (s.step != step)
    throw CouplingError("step check failed: the DEM side sent forces of step " + std::to_string(step) + ", the " +
                        t_->peer() + " answered with its state at step " + std::to_string(s.step));
  const std::size_t n = 3 * mesh_.num_nodes(), nr = 3 * mesh_.reaction_sets.size();
  if (s.reals.size() != 2 * n + nr)
    throw CouplingError("the " + t_->peer() + " sent " + std::to_string(s.reals.size()) + " state values at step " +
                        std::to_string(step) + ", need " + std::to_string(2 * n + nr));
  const long bad = first_non_finite(s.reals);
  if (bad >= 0) {
    const std::size_t k = static_cast<std::size_t>(bad);
    const std::string what = k < n ? describe_nodal(mesh_, "position ", k, s.reals[k])
                             : k < 2 * n ? describe_nodal(mesh_, "velocity v", k - n, s.reals[k])
                                         : "reaction component " + std::to_string((k - 2 * n) % 3) + " of set '" +
                                               mesh_.reaction_sets[(k - 2 * n) / 3] + "' is " + std::to_string(s.reals[k]);
    const std::string why = "the " + t_->peer() + " answered non-finite numbers at step " + std::to_string(step) + ": " + what;
    abort("DEM side: " + why);
    throw CouplingError(why);
  }
  PartnerState out;
  out.positions.assign(s.reals.begin(), s.reals.begin() + n);
  out.velocities.assign(s.reals.begin() + n, s.reals.begin() + 2 * n);
  out.reactions.assign(s.reals.begin() + 2 * n, s.reals.end());
  return out;
}

PartnerStateBlob DemClient::save_state(std::int64_t step) {
  if (!connected()) throw CouplingError("saving the partner's state at step " + std::to_string(step) + " without a session");
  Message m;
  m.type = MessageType::SaveState;
  m.step = step;
  t_->send(m);
  Message r = expect(MessageType::StateBlob, "the structure's saved state", step);
  if (r.step != step)
    throw CouplingError("step check failed: the DEM side asked for the state at step " + std::to_string(step) + ", the " +
                        t_->peer() + " saved its state of step " + std::to_string(r.step));
  PartnerStateBlob b;
  b.kind = r.text;
  b.ints = std::move(r.ints);
  b.reals = std::move(r.reals);
  return b;
}

void DemClient::restore_state(std::int64_t step, const PartnerStateBlob &blob) {
  if (!connected()) throw CouplingError("restoring the partner's state at step " + std::to_string(step) + " without a session");
  Message m;
  m.type = MessageType::RestoreState;
  m.step = step;
  m.text = blob.kind;
  m.ints = blob.ints;
  m.reals = blob.reals;
  t_->send(m);
  expect(MessageType::StateRestored, "the structure's confirmation that it restored its saved state", step);
}

void DemClient::shutdown(std::int64_t step) {
  if (!connected()) return;
  Message m;
  m.type = MessageType::Shutdown;
  m.step = step;
  t_->send(m);
  closed_ = true;
  expect(MessageType::ShutdownAck, "the acknowledgement of the shutdown", step);
}

void DemClient::abort(const std::string &reason) noexcept {
  if (closed_) return;
  closed_ = true;
  try {
    t_->send(make_abort(reason));
  } catch (...) {
  }
}

}  // namespace coupling
}  // namespace dspile
