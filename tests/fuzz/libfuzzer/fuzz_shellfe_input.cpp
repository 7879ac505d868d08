// libFuzzer target: shellfe::parse_input, the shellfe input reader (seeds: tests/fuzz/corpus/shellfe_input/).
#include <string>

#include "fuzz_entry.h"
#include "shellfe/input.h"

DSPILE_FUZZ_TARGET(shellfe_input) {
  const std::string text(reinterpret_cast<const char *>(data), size);
  try {
    const shellfe::Problem p = shellfe::parse_input(text, "fuzz.in");
    for (const auto &x : p.mesh.nodes)
      if (!x.allFinite()) dspile_fuzz::fail("shellfe_input", "a node coordinate is not finite");
    for (const auto &kv : p.mesh.node_sets)
      for (int n : kv.second)
        if (n < 0 || n >= (int)p.mesh.nodes.size()) dspile_fuzz::fail("shellfe_input", "node set " + kv.first + " out of range");
    for (const auto &kv : p.mesh.element_sets)
      for (int e : kv.second)
        if (e < 0 || e >= (int)p.mesh.quads.size()) dspile_fuzz::fail("shellfe_input", "element set " + kv.first + " out of range");
  } catch (const shellfe::Error &e) {
    dspile_fuzz::expect_message("shellfe_input", e.what());
  }
  return 0;
}
