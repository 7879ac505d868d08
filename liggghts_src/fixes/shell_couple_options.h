// The keywords of fix shell/couple (doc/fix_shell_couple.md), parsed in one place into one struct.
//
// Independent of LIGGGHTS' objects: parse_shell_couple_options() throws std::invalid_argument with the message the
// fix reports ("Illegal fix shell/couple command: ..."), so that the parser can be read and tested on its own.
#ifndef DSPILE_SHELL_COUPLE_OPTIONS_H
#define DSPILE_SHELL_COUPLE_OPTIONS_H

#include <string>
#include <vector>

#include "coupling_scheme.h"
#include "interface_stiffness.h"

namespace LAMMPS_NS {

struct ShellCoupleOptions {
  enum class Mode { Spawn, Mpmd, InProcess };
  Mode mode = Mode::Spawn;
  std::string command;                  // spawn: executable; inprocess: partner name
  std::vector<std::string> partner_args;  // args "STRING", split at blanks: spawn: the command line; mpmd:
                                        // -in FILE (sent to the partner with the other words as its options)
  int nprocs = 1;                       // spawned structure processes
  double timeout = 600.0;               // [s], longest wait for the partner
  long long every = 1;                  // DEM steps per exchange
  double rebuild_fraction = 0.25;       // of the neighbour skin
  bool extrapolate = false;             // motion extrapolate: x += v dt between exchanges
  std::vector<dspile::coupling::HeadMotion> heads;  // head SET DOF velocity V (sent to the partner)
  bool average = false;                 // average yes: send the mean force of the interval
  std::string stl_prefix;
  std::vector<std::string> mesh_ids;    // mesh fix per plate (empty: the plate names)
  long long expect_nodes = -1, expect_elements = -1;
  InterfaceStiffness stiffness;         // what is sent with the forces (none by default)
};

// arg[3..narg) are the keywords (arg[0..2] = ID group-ID shell/couple).
ShellCoupleOptions parse_shell_couple_options(int narg, char **arg);

}  // namespace LAMMPS_NS

#endif
