// The sand's contact forces on the coupled meshes as consistent nodal forces of the FE contact face, and (keyword
// interface_stiffness) the nodes' share of the contacts' stiffness.
//
// Each recorded contact (ShellMeshContactTap) acts at a point of one LIGGGHTS triangle, which is one FE contact-face
// triangle (ShellMeshDeformer maps its nodes). Its force is shared among the three FE nodes with the point's
// barycentric weights; its stiffness with the clipped weights (coupling/nodal_forces.h).
#ifndef DSPILE_SHELL_COUPLE_NODAL_FORCES_H
#define DSPILE_SHELL_COUPLE_NODAL_FORCES_H

#include <mpi.h>

#include <memory>
#include <string>
#include <vector>

#include "interface_stiffness.h"

namespace LAMMPS_NS {

class ShellMeshContactTap;
class ShellMeshDeformer;

// Adds this rank's contacts to `local`: 3 forces per FE node [N], then (stiffness.active()) 3 stiffnesses per FE
// node [N/m]; sized on first use. positions: the FE contact face the meshes have now. Returns "" or why a mesh
// element could not be mapped to the FE face.
std::string add_contacts_to_nodes(const std::vector<ShellMeshContactTap *> &taps,
                                  const std::vector<std::unique_ptr<ShellMeshDeformer>> &deformers,
                                  const std::vector<double> &positions, const InterfaceStiffness &stiffness,
                                  std::vector<double> &local);

// Sums `local` (laid out as above; empty: zero) over the DEM ranks into forces and stiffness (empty without).
void sum_nodal_loads(MPI_Comm world, std::vector<double> local, std::size_t n3, bool with_stiffness,
                     std::vector<double> &forces, std::vector<double> &stiffness);

// Total force [N] (0..2) and moment about the origin [N m] (3..5) of nodal forces at positions.
void force_and_moment(const std::vector<double> &forces, const std::vector<double> &positions, double out[6]);

}  // namespace LAMMPS_NS

#endif
