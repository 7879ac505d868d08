// libFuzzer target: shellfe::read_quad_mesh, the quad-mesh file reader (seeds: tests/fuzz/corpus/shellfe_quad_mesh/).
// The reader takes a path, so each input goes through a per-process scratch file.
#include <fstream>
#include <string>

#include "fuzz_entry.h"
#include "shellfe/mesh.h"

DSPILE_FUZZ_TARGET(shellfe_quad_mesh) {
  static const std::string path = dspile_fuzz::scratch_path("shellfe_quad_mesh", ".mesh");
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char *>(data), (std::streamsize)size);
  try {
    shellfe::Mesh mesh;
    shellfe::read_quad_mesh(mesh, path);
    for (const auto &q : mesh.quads)
      for (int n : q)
        if (n < 0 || n >= (int)mesh.nodes.size()) dspile_fuzz::fail("shellfe_quad_mesh", "a quad node out of range");
  } catch (const shellfe::Error &e) {
    dspile_fuzz::expect_message("shellfe_quad_mesh", e.what());
  }
  return 0;
}
