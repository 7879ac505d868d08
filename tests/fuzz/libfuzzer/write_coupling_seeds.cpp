// Writes the seed corpus of the coupling_mesh fuzz target: the Mesh messages of grid meshes of one and two plates
// (fuzz_meshes.h, the same meshes test_fuzz_readers.cpp starts from), as bytes (message_bytes.h).
//   write_coupling_seeds DIR
#include <fstream>
#include <iostream>

#include "fuzz_meshes.h"
#include "message_bytes.h"

int main(int argc, char **argv) {
  if (argc != 2) {
    std::cerr << "usage: write_coupling_seeds DIR\n";
    return 2;
  }
  const std::string dir = argv[1];
  const auto seeds = fuzz::seed_mesh_messages();
  std::ofstream(dir + "/mesh_1plate.bin", std::ios::binary) << dspile_fuzz::message_to_bytes(seeds.at(0));
  std::ofstream(dir + "/mesh_2plates.bin", std::ios::binary) << dspile_fuzz::message_to_bytes(seeds.at(1));
  return 0;
}
