// libFuzzer target: closure::load_measured, the measured-data reader, under the set-up of the tool tests
// (tests/closure/fake_triaxial.cfg, whose data is data/toyoura_triaxial_49kPa_dense.csv; seeds:
// tests/fuzz/corpus/closure_data/). DSPILE_SOURCE_DIR is compiled in; DSPILE_FUZZ_SETUP picks another set-up.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>

#include "closure_error.h"
#include "fuzz_entry.h"
#include "measured_data.h"
#include "setup_config.h"

namespace {
const closure::Setup &fuzz_setup() {
  static const closure::Setup setup = [] {
    const char *env = std::getenv("DSPILE_FUZZ_SETUP");
    return closure::load_setup(env && *env ? env : DSPILE_SOURCE_DIR "/tests/closure/fake_triaxial.cfg", {});
  }();
  return setup;
}
}  // namespace

DSPILE_FUZZ_TARGET(closure_data) {
  const closure::Setup &setup = fuzz_setup();
  static const std::string path = dspile_fuzz::scratch_path("closure_data", ".csv");
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char *>(data), (std::streamsize)size);
  const char *t = "closure_data";
  try {
    const closure::MeasuredData d = closure::load_measured(setup, path);
    for (const auto &r : d.table.rows)
      if (r.size() != d.table.columns.size()) dspile_fuzz::fail(t, "a row with the wrong number of cells");
    for (const auto &ch : d.channels) {
      if (!(ch.sigma >= 0) || !std::isfinite(ch.sigma)) dspile_fuzz::fail(t, "channel " + ch.name + " sigma");
      for (std::size_t k = 0; k < ch.x.size(); ++k)
        if (!std::isfinite(ch.x[k]) || !std::isfinite(ch.y[k])) dspile_fuzz::fail(t, "a non-finite point");
    }
    closure::sim_curve(d.table, d.table.columns.front(), d.table.columns.back());
  } catch (const closure::ClosureError &e) {
    dspile_fuzz::expect_message(t, e.what());
  }
  return 0;
}
