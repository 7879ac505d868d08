#include "structure_server.h"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "mpi_transport.h"

namespace dspile {
namespace coupling {

std::vector<Message> StructureServer::refuse(const std::string &reason) {
  error_ = "structure side: " + reason;
  finished_ = true;
  phase_ = Phase::Done;
  return {make_abort(error_)};
}

Message StructureServer::save_state(std::int64_t step) {
  const PartnerStateBlob b = partner_.save_state();
  Message r;
  r.type = MessageType::StateBlob;
  r.step = step;
  r.text = b.kind;
  std::int64_t sum_bits;
  std::memcpy(&sum_bits, &checksum_, sizeof sum_bits);
  // The server's own state (the last step, for the step check) and the mesh it belongs to, then the partner's.
  r.ints = {kStateFormat, last_step_, sum_bits};
  r.ints.insert(r.ints.end(), b.ints.begin(), b.ints.end());
  r.reals = b.reals;
  return r;
}

Message StructureServer::restore_state(const Message &m) {
  if (!restorable_)
    throw CouplingError("RestoreState at step " + std::to_string(m.step) +
                        " after the first exchange (a saved state is restored right after the handshake only)");
  if (m.ints.size() < 3 || m.ints[0] != kStateFormat)
    throw CouplingError("RestoreState: saved state of an unknown format (" +
                        (m.ints.empty() ? std::string("empty") : std::to_string(m.ints[0])) + ", this server reads " +
                        std::to_string(kStateFormat) + ")");
  std::uint64_t sum;
  std::memcpy(&sum, &m.ints[2], sizeof sum);
  if (sum != checksum_)
    throw CouplingError("RestoreState: the saved state belongs to another FE mesh (checksum " + std::to_string(sum) +
                        ", this mesh " + std::to_string(checksum_) + ")");
  PartnerStateBlob b;
  b.kind = m.text;
  b.ints.assign(m.ints.begin() + 3, m.ints.end());
  b.reals = m.reals;
  partner_.restore_state(b);
  last_step_ = m.ints[1];
  restorable_ = false;
  Message r;
  r.type = MessageType::StateRestored;
  r.step = m.step;
  return r;
}

std::vector<Message> StructureServer::handle(const Message &m) {
  if (m.type == MessageType::Abort) {
    error_ = "DEM side aborted the coupling: " + m.text;
    finished_ = true;
    phase_ = Phase::Done;
    return {};
  }
  try {
    switch (phase_) {
      case Phase::AwaitHello: {
        if (m.type == MessageType::Input)
          return refuse("the DEM side sent the structure's input (fix shell/couple partner mpmd args \"-in FILE\"), "
                        "but this structure was started with its own (-in FILE): start it as '-partner' alone, or "
                        "give partner mpmd without args");
        if (m.type != MessageType::Hello)
          return refuse(std::string("expected Hello, got ") + type_name(m.type));
        if (m.ints.size() < 3) return refuse("malformed Hello message");
        if (m.ints[0] != kProtocolVersion)
          return refuse("protocol version mismatch: DEM side speaks version " + std::to_string(m.ints[0]) +
                        ", structure version " + std::to_string(kProtocolVersion));
        if (m.ints[1] != kUnitsSI)
          return refuse("unit system mismatch: DEM side uses unit code " + std::to_string(m.ints[1]) +
                        ", the structure needs SI (code " + std::to_string(kUnitsSI) + ")");
        const CouplingScheme scheme = decode_scheme(m);
        interval_ = scheme.interval_steps;
        dem_dt_ = scheme.dt;
        if (scheme.stated) partner_.accept_scheme(scheme);
        mesh_ = partner_.mesh();
        mesh_.validate();
        checksum_ = mesh_.checksum();
        phase_ = Phase::AwaitAck;
        return {encode_mesh(mesh_)};
      }
      case Phase::AwaitAck: {
        if (m.type != MessageType::MeshAck) return refuse(std::string("expected MeshAck, got ") + type_name(m.type));
        if (m.ints.size() != 3) return refuse("malformed MeshAck message");
        std::uint64_t sum;
        std::memcpy(&sum, &m.ints[2], sizeof sum);
        if (m.ints[0] != static_cast<std::int64_t>(mesh_.num_nodes()) ||
            m.ints[1] != static_cast<std::int64_t>(mesh_.num_elements()) || sum != checksum_)
          return refuse("mesh mismatch at the handshake: DEM side acknowledged " + std::to_string(m.ints[0]) +
                        " nodes, " + std::to_string(m.ints[1]) + " elements, checksum " + std::to_string(sum) +
                        "; the structure has " + std::to_string(mesh_.num_nodes()) + " nodes, " +
                        std::to_string(mesh_.num_elements()) + " elements, checksum " + std::to_string(checksum_));
        phase_ = Phase::Running;
        restorable_ = true;
        Message ready;
        ready.type = MessageType::Ready;
        return {ready};
      }
      case Phase::Running: {
        if (m.type == MessageType::Shutdown) {
          partner_.finish();
          finished_ = true;
          phase_ = Phase::Done;
          Message ack;
          ack.type = MessageType::ShutdownAck;
          ack.step = m.step;
          return {ack};
        }
        if (m.type == MessageType::SaveState) return {save_state(m.step)};
        if (m.type == MessageType::RestoreState) return {restore_state(m)};
        if (m.type != MessageType::Forces)
          return refuse(std::string("expected Forces, SaveState, RestoreState or Shutdown, got ") + type_name(m.type));
        if (m.step <= last_step_)
          return refuse("step check failed: Forces for step " + std::to_string(m.step) + " after step " +
                        std::to_string(last_step_) + " (steps must increase)");
        const std::size_t n3 = 3 * mesh_.num_nodes();
        const bool with_k = !m.ints.empty() && m.ints[0] == 1;
        if (m.reals.size() != (with_k ? 2 : 1) * n3)
          return refuse("Forces message has " + std::to_string(m.reals.size()) + " values, need " +
                        (with_k ? "2 x 3 x " : "3 x ") + std::to_string(mesh_.num_nodes()) + " nodes");
        // A NaN or inf would poison the solver's state silently (or make its Newton fail far from the cause).
        const long bad = first_non_finite(m.reals);
        if (bad >= 0 || !std::isfinite(m.value))
          return refuse("refused non-finite numbers from the DEM side at step " + std::to_string(m.step) + ": " +
                        (bad < 0 ? "interval length dt = " + std::to_string(m.value)
                                 : static_cast<std::size_t>(bad) < n3
                                       ? describe_nodal(mesh_, "force f", bad, m.reals[bad])
                                       : describe_nodal(mesh_, "interface stiffness k", bad - n3, m.reals[bad])));
        last_step_ = m.step;
        restorable_ = false;
        const std::vector<double> f(m.reals.begin(), m.reals.begin() + n3);
        const std::vector<double> k = with_k ? std::vector<double>(m.reals.begin() + n3, m.reals.end()) : std::vector<double>();
        partner_.set_forces(m.step, f, k);
        partner_.advance(m.step, m.value);
        Message st;
        st.type = MessageType::State;
        st.step = m.step;
        st.reals = partner_.positions();
        const std::vector<double> v = partner_.velocities();
        st.reals.insert(st.reals.end(), v.begin(), v.end());
        for (const std::string &set : mesh_.reaction_sets) {
          const std::array<double, 3> r = partner_.reaction(set);
          st.reals.insert(st.reals.end(), r.begin(), r.end());
        }
        return {st};
      }
      case Phase::Done:
        return refuse(std::string("message ") + type_name(m.type) + " after the end of the session");
    }
  } catch (const std::exception &e) {
    return refuse(e.what());
  }
  return {};
}

int serve_structure(StructurePartner &partner, MPI_Comm intercomm, MPI_Comm local, double timeout_s) {
  int rank = 0;
  MPI_Comm_rank(local, &rank);
  StructureServer server(partner);
  IntercommTransport link(intercomm, local, timeout_s, "DEM side");
  std::string error;
  try {
    std::int64_t step = 0;
    while (!server.finished()) {
      const Message m = link.receive("message", step);
      step = m.step;
      for (const Message &r : server.handle(m)) link.send(r);
    }
    error = server.error();
  } catch (const std::exception &e) {
    error = e.what();
    // Tell the DEM side why (best effort: it may be gone).
    try {
      link.send(make_abort("structure side: " + error));
    } catch (...) {
    }
  }
  if (!error.empty()) {
    if (rank == 0) std::fprintf(stderr, "ERROR: %s\n", error.c_str());
    return 1;
  }
  return 0;
}

}  // namespace coupling
}  // namespace dspile
