// libFuzzer target: coupling::decode_mesh, the decoder of the structure's Mesh message, and what the DEM side
// does next with the mesh (validate, build_contact_faces). Input: a Message as bytes (message_bytes.h; seeds:
// tests/fuzz/corpus/coupling_mesh/, written by write_coupling_seeds).
#include <typeinfo>

#include "fuzz_entry.h"
#include "message.h"
#include "message_bytes.h"
#include "shell_mesh.h"

namespace cpl = dspile::coupling;

DSPILE_FUZZ_TARGET(coupling_mesh) {
  const cpl::Message m = dspile_fuzz::message_from_bytes(data, size);
  try {
    const cpl::ShellMesh mesh = cpl::decode_mesh(m);
    mesh.validate();
    try {
      cpl::build_contact_faces(mesh);
    } catch (const std::runtime_error &e) {
      // its own refusals are plain std::runtime_error; a standard subclass (range_error, ...) is not a judgement
      if (typeid(e) != typeid(std::runtime_error)) throw;
      dspile_fuzz::expect_message("coupling_mesh", e.what());
    }
  } catch (const cpl::CouplingError &e) {
    dspile_fuzz::expect_message("coupling_mesh", e.what());
  }
  return 0;
}
