#include "structure_input.h"

#include <fstream>
#include <limits>
#include <sstream>

#include "mpi_transport.h"

namespace dspile {
namespace coupling {

StructureInput structure_input_from_args(const std::vector<std::string> &args) {
  StructureInput in;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "-in") {
      if (i + 1 == args.size()) throw CouplingError("args: '-in' needs the structure's input file");
      in.origin = args[++i];
    } else if (args[i] != "-partner") {
      in.options += (in.options.empty() ? "" : " ") + args[i];
    }
  }
  if (in.origin.empty())
    throw CouplingError("args: no '-in FILE': with partner mpmd the DEM side sends the structure's input, so args "
                        "must name it (args \"-in FILE [options]\")");
  return in;
}

void read_structure_input(StructureInput &input) {
  std::ifstream f(input.origin);
  std::stringstream ss;
  if (f) ss << f.rdbuf();
  if (!f || f.bad())
    throw CouplingError("args: cannot read the structure's input '-in " + input.origin + "'");
  input.text = ss.str();
}

Message encode_structure_input(const StructureInput &input) {
  Message m;
  m.type = MessageType::Input;
  m.ints = {kProtocolVersion, static_cast<std::int64_t>(input.options.size()),
            static_cast<std::int64_t>(input.origin.size())};
  m.text = input.options + input.origin + input.text;
  return m;
}

StructureInput decode_structure_input(const Message &m) {
  if (m.type == MessageType::Hello)
    throw CouplingError("the structure was started without an input (-partner without -in FILE), and the DEM side "
                        "sent none: either start it with '-in FILE', or give fix shell/couple partner mpmd "
                        "args \"-in FILE ...\" so that the DEM side sends it");
  if (m.type != MessageType::Input)
    throw CouplingError(std::string("expected the structure's input (Input) from the DEM side, got ") + type_name(m.type));
  if (m.ints.size() != 3 || m.ints[0] != kProtocolVersion)
    throw CouplingError("protocol version mismatch: the DEM side's Input is version " +
                        (m.ints.empty() ? std::string("?") : std::to_string(m.ints[0])) + ", the structure's " +
                        std::to_string(kProtocolVersion));
  const std::size_t no = static_cast<std::size_t>(m.ints[1]), nf = static_cast<std::size_t>(m.ints[2]);
  if (m.ints[1] < 0 || m.ints[2] < 0 || no + nf > m.text.size()) throw CouplingError("malformed Input message");
  StructureInput in;
  in.options = m.text.substr(0, no);
  in.origin = m.text.substr(no, nf);
  in.text = m.text.substr(no + nf);
  return in;
}

StructureInput receive_structure_input(MPI_Comm inter, MPI_Comm local) {
  IntercommTransport link(inter, local, std::numeric_limits<double>::infinity(), "DEM side");
  const Message m = link.receive("the structure's input", 0);
  if (m.type == MessageType::Abort) throw CouplingError("the DEM side ended before it sent the structure's input: " + m.text);
  try {
    return decode_structure_input(m);
  } catch (const CouplingError &e) {
    try {
      link.send(make_abort(std::string("structure side: ") + e.what()));
    } catch (...) {
    }
    throw;
  }
}

}  // namespace coupling
}  // namespace dspile
