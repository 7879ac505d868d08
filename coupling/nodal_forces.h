// Consistent nodal forces: a point force on a triangle is shared by its three nodes with the barycentric weights
// of its point of application (doc/reference.md section 7; the scheme of Project Chrono's contact surface meshes and
// of the YADE-OOFEM coupling). The weights sum to one, so the total force is kept; sum_i w_i x_i is the point of
// application, so the moment about any point is kept too (exactly when the point lies in the triangle's plane,
// as a LIGGGHTS contact point does).
#ifndef DSPILE_COUPLING_NODAL_FORCES_H
#define DSPILE_COUPLING_NODAL_FORCES_H

namespace dspile {
namespace coupling {

// Barycentric weights of the orthogonal projection of p onto the plane of triangle (x0, x1, x2).
void barycentric_weights(const double x0[3], const double x1[3], const double x2[3], const double p[3], double w[3]);

// Weights for sharing a contact's stiffness among the nodes: the barycentric weights clipped to [0, 1] and
// renormalised to sum one. A point just outside its triangle (edge and corner contacts on a deformed mesh) has a
// negative barycentric weight; that keeps force and moment exact, but a spring must not be negative.
void stiffness_weights(const double w[3], double wk[3]);

}  // namespace coupling
}  // namespace dspile

#endif
