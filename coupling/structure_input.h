// The structure's input sent by the DEM side (message Input, protocol version 4).
//
// In an MPMD launch both applications start together, but the horizontal loading test writes the plates' input
// (plates.in) only after it has prepared the specimen. So the structure can be started without an input
// (`shellfe -partner`) and wait: fix shell/couple reads the file named by its `args "-in FILE ..."` and sends it,
// with the rest of args as the structure's options, before Hello. One statement of the partner's command line
// serves both ways of starting it (spawn and MPMD).
#ifndef DSPILE_COUPLING_STRUCTURE_INPUT_H
#define DSPILE_COUPLING_STRUCTURE_INPUT_H

#include <mpi.h>

#include <string>
#include <vector>

#include "message.h"

namespace dspile {
namespace coupling {

struct StructureInput {
  std::string origin;   // the file it was read from (for the structure's error messages)
  std::string options;  // the structure's options (PETSc options for shellfe), blank-separated
  std::string text;     // the input file's contents
};

// From the words of fix shell/couple's `args`: `-in FILE` names the input (required), `-partner` is the mode
// flag and dropped, every other word is an option. Throws CouplingError naming what is missing.
StructureInput structure_input_from_args(const std::vector<std::string> &args);
// Reads input.origin into input.text; throws CouplingError when the file cannot be read.
void read_structure_input(StructureInput &input);

Message encode_structure_input(const StructureInput &input);
// Throws CouplingError on another message type (a DEM side that sent Hello: it has no input to send, so the
// structure was started the wrong way; the message says both ways), a malformed one or another protocol version.
StructureInput decode_structure_input(const Message &m);

// Structure side, collective over `local`: waits for the Input message. The wait is not bounded in time: it spans
// the DEM side's preparation, and lmp tells a waiting partner when it ends without connecting (launch.h). A
// refused message is answered with Abort (so the DEM side stops with the reason too) and thrown.
StructureInput receive_structure_input(MPI_Comm inter, MPI_Comm local);

}  // namespace coupling
}  // namespace dspile

#endif
