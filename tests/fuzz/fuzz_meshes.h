// The coupling meshes the fuzzers start from: grid plates of the mock structure (tests/coupling/mock_partner.h),
// shared by test_fuzz_readers.cpp and the seed writer of the libFuzzer target coupling_mesh.
#pragma once
#include <string>
#include <vector>

#include "message.h"
#include "mock_partner.h"

namespace fuzz {

inline dspile_test::GridPlate grid_plate(const std::string &name, double z, int side) {
  dspile_test::GridPlate g;
  g.name = name;
  g.origin = {{0, 0, z}};
  g.sand_side = side;
  return g;
}

// The Mesh messages of a one-plate and a two-plate grid.
inline std::vector<dspile::coupling::Message> seed_mesh_messages() {
  namespace cpl = dspile::coupling;
  return {cpl::encode_mesh(dspile_test::make_grid_mesh({grid_plate("a", 0, 1)})),
          cpl::encode_mesh(dspile_test::make_grid_mesh({grid_plate("a", 0, 1), grid_plate("b", 0.1, -1)}))};
}

}  // namespace fuzz
