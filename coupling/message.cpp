#include "message.h"

#include <cmath>
#include <cstring>
#include <sstream>

namespace dspile {
namespace coupling {

const char *type_name(MessageType t) {
  switch (t) {
    case MessageType::Hello: return "Hello";
    case MessageType::Mesh: return "Mesh";
    case MessageType::MeshAck: return "MeshAck";
    case MessageType::Ready: return "Ready";
    case MessageType::Forces: return "Forces";
    case MessageType::State: return "State";
    case MessageType::Shutdown: return "Shutdown";
    case MessageType::ShutdownAck: return "ShutdownAck";
    case MessageType::Abort: return "Abort";
    case MessageType::SaveState: return "SaveState";
    case MessageType::StateBlob: return "StateBlob";
    case MessageType::RestoreState: return "RestoreState";
    case MessageType::StateRestored: return "StateRestored";
    case MessageType::Input: return "Input";
  }
  return "unknown";
}

long first_non_finite(const std::vector<double> &v) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) return static_cast<long>(i);
  return -1;
}

std::string describe_nodal(const ShellMesh &mesh, const std::string &what, std::size_t i, double value) {
  std::ostringstream s;
  s << what << "xyz"[i % 3] << " of FE node ";
  if (i / 3 < mesh.node_ids.size())
    s << mesh.node_ids[i / 3];
  else
    s << "#" << i / 3;
  s << " is " << value;
  return s.str();
}

Message make_abort(const std::string &reason) {
  Message m;
  m.type = MessageType::Abort;
  m.text = reason;
  return m;
}

// Layout: ints = {version, units, nodes, elements, plates, sets, checksum, node ids..., elem nodes (4 each)...,
// elem plates..., sand sides...}; reals = {coords (3 per node)..., thicknesses...}; text = plate names then set
// names, one per line.
Message encode_mesh(const ShellMesh &mesh) {
  Message m;
  m.type = MessageType::Mesh;
  const std::uint64_t sum = mesh.checksum();
  std::int64_t sum_bits;
  std::memcpy(&sum_bits, &sum, sizeof sum);
  m.ints = {kProtocolVersion,
            kUnitsSI,
            static_cast<std::int64_t>(mesh.num_nodes()),
            static_cast<std::int64_t>(mesh.num_elements()),
            static_cast<std::int64_t>(mesh.plates.size()),
            static_cast<std::int64_t>(mesh.reaction_sets.size()),
            sum_bits};
  m.ints.insert(m.ints.end(), mesh.node_ids.begin(), mesh.node_ids.end());
  m.ints.insert(m.ints.end(), mesh.elem_nodes.begin(), mesh.elem_nodes.end());
  m.ints.insert(m.ints.end(), mesh.elem_plate.begin(), mesh.elem_plate.end());
  for (const Plate &p : mesh.plates) m.ints.push_back(p.sand_side);
  m.reals = mesh.coords;
  for (const Plate &p : mesh.plates) m.reals.push_back(p.thickness);
  for (const Plate &p : mesh.plates) m.text += p.name + "\n";
  for (const std::string &s : mesh.reaction_sets) m.text += s + "\n";
  return m;
}

ShellMesh decode_mesh(const Message &m) {
  if (m.type != MessageType::Mesh)
    throw CouplingError(std::string("expected a Mesh message, got ") + type_name(m.type));
  if (m.ints.size() < 7) throw CouplingError("malformed Mesh message: header too short");
  if (m.ints[0] != kProtocolVersion)
    throw CouplingError("protocol version mismatch: structure speaks version " + std::to_string(m.ints[0]) +
                        ", DEM side version " + std::to_string(kProtocolVersion));
  if (m.ints[1] != kUnitsSI)
    throw CouplingError("unit system mismatch: structure uses unit code " + std::to_string(m.ints[1]) +
                        ", DEM side needs SI (code " + std::to_string(kUnitsSI) + ")");
  const std::int64_t nn = m.ints[2], ne = m.ints[3], np = m.ints[4], ns = m.ints[5];
  if (nn < 0 || ne < 0 || np < 0 || ns < 0) throw CouplingError("malformed Mesh message: negative counts");
  // Each count is bounded by what was sent before the sizes are computed from them: counts near 2^62 would make
  // 7 + nn + 5 ne + np wrap around to the sizes sent and the decoding read far past the message.
  const auto n_sent = static_cast<std::int64_t>(m.ints.size());
  if (nn > n_sent || ne > n_sent || np > n_sent || ns > static_cast<std::int64_t>(m.text.size()))
    throw CouplingError("malformed Mesh message: counts " + std::to_string(nn) + " nodes, " + std::to_string(ne) +
                        " elements, " + std::to_string(np) + " plates, " + std::to_string(ns) +
                        " reaction sets do not fit a message of " + std::to_string(m.ints.size()) + " integers and " +
                        std::to_string(m.text.size()) + " characters of names");
  const std::size_t need_ints = 7 + nn + 4 * ne + ne + np;
  const std::size_t need_reals = 3 * nn + np;
  if (m.ints.size() != need_ints || m.reals.size() != need_reals)
    throw CouplingError("malformed Mesh message: " + std::to_string(m.ints.size()) + " integers and " +
                        std::to_string(m.reals.size()) + " reals for " + std::to_string(nn) + " nodes, " +
                        std::to_string(ne) + " elements, " + std::to_string(np) + " plates");
  ShellMesh mesh;
  auto it = m.ints.begin() + 7;
  mesh.node_ids.assign(it, it + nn);
  it += nn;
  mesh.elem_nodes.assign(it, it + 4 * ne);
  it += 4 * ne;
  for (std::int64_t e = 0; e < ne; ++e) mesh.elem_plate.push_back(static_cast<std::int32_t>(*it++));
  mesh.coords.assign(m.reals.begin(), m.reals.begin() + 3 * nn);
  std::istringstream names(m.text);
  mesh.plates.resize(np);
  for (std::int64_t p = 0; p < np; ++p) {
    mesh.plates[p].sand_side = static_cast<int>(*it++);
    mesh.plates[p].thickness = m.reals[3 * nn + p];
    if (!std::getline(names, mesh.plates[p].name)) throw CouplingError("malformed Mesh message: missing plate names");
  }
  for (std::int64_t s = 0; s < ns; ++s) {
    std::string name;
    if (!std::getline(names, name)) throw CouplingError("malformed Mesh message: missing reaction set names");
    mesh.reaction_sets.push_back(name);
  }
  try {
    mesh.validate();
  } catch (const std::exception &e) {
    throw CouplingError(std::string("structure sent an invalid mesh: ") + e.what());
  }
  std::uint64_t sent;
  std::memcpy(&sent, &m.ints[6], sizeof sent);
  if (sent != mesh.checksum())
    throw CouplingError("mesh checksum mismatch: the structure announced " + std::to_string(sent) +
                        ", the received mesh hashes to " + std::to_string(mesh.checksum()));
  return mesh;
}

}  // namespace coupling
}  // namespace dspile
