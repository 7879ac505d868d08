// libFuzzer target: closure::load_setup, the closure set-up reader (seeds: tests/fuzz/corpus/closure_setup/).
// Relative paths in a set-up resolve against the scratch file's folder; the reader only names them, it does not
// open them, so the oracle is the same as in the set-up's own folder.
#include <cmath>
#include <fstream>
#include <string>

#include "closure_error.h"
#include "fuzz_entry.h"
#include "setup_config.h"

DSPILE_FUZZ_TARGET(closure_setup) {
  static const std::string path = dspile_fuzz::scratch_path("closure_setup", ".cfg");
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char *>(data), (std::streamsize)size);
  const char *t = "closure_setup";
  try {
    const closure::Setup st = closure::load_setup(path, {});
    for (const auto &ch : st.channels)
      if (!(ch.sigma < 0 ? !ch.sigma_label.empty() : std::isfinite(ch.sigma)))
        dspile_fuzz::fail(t, "channel " + ch.name + ": sigma " + std::to_string(ch.sigma));
    for (const auto &ef : st.effects)
      if (!std::isfinite(ef.probe) || ef.probe == 0) dspile_fuzz::fail(t, "effect " + ef.name + ": probe");
    for (const auto &fe : st.features)
      if (!std::isfinite(fe.x)) dspile_fuzz::fail(t, "feature " + fe.name + ": x");
    if (!(st.search.shrinkage >= 0 && st.search.shrinkage <= 1) || st.search.seeds.size() < 2 ||
        !std::isfinite(st.search.noise_z) || !std::isfinite(st.abscissa_sigma))
      dspile_fuzz::fail(t, "[search] or abscissa_sigma out of range");
  } catch (const closure::ClosureError &e) {
    dspile_fuzz::expect_message(t, e.what());
  }
  return 0;
}
