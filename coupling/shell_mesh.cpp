#include "shell_mesh.h"

#include <dspile/fnv1a.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

namespace dspile {
namespace coupling {

namespace {

std::string str(std::int64_t v) { return std::to_string(v); }

void cross(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

// Area-weighted (unnormalised) normal of the polygon given by node indices, from position array x.
void element_normal(const std::vector<double> &x, const std::int64_t *idx, int n, double out[3]) {
  out[0] = out[1] = out[2] = 0;
  // Fan from node 0: exact for planar quads, the mean plane for warped ones.
  for (int k = 1; k + 1 < n; ++k) {
    double a[3], b[3], c[3];
    for (int d = 0; d < 3; ++d) {
      a[d] = x[3 * idx[k] + d] - x[3 * idx[0] + d];
      b[d] = x[3 * idx[k + 1] + d] - x[3 * idx[0] + d];
    }
    cross(a, b, c);
    for (int d = 0; d < 3; ++d) out[d] += 0.5 * c[d];
  }
}

// Element connectivity as node indices (4 per element, -1 for the 4th node of a triangle).
std::vector<std::int64_t> element_indices(const ShellMesh &mesh) {
  std::unordered_map<std::int64_t, std::int64_t> index;
  for (std::size_t i = 0; i < mesh.node_ids.size(); ++i) index[mesh.node_ids[i]] = static_cast<std::int64_t>(i);
  std::vector<std::int64_t> idx(mesh.elem_nodes.size());
  for (std::size_t i = 0; i < idx.size(); ++i) {
    if (mesh.elem_nodes[i] < 0) {
      idx[i] = -1;
      continue;
    }
    auto it = index.find(mesh.elem_nodes[i]);
    if (it == index.end()) throw std::runtime_error("shell mesh: element refers to unknown node id " + str(mesh.elem_nodes[i]));
    idx[i] = it->second;
  }
  return idx;
}

}  // namespace

std::size_t ShellMesh::node_index(std::int64_t id) const {
  // Linear search: for occasional look-ups (tests, error messages); bulk conversion uses a hash map.
  for (std::size_t i = 0; i < node_ids.size(); ++i)
    if (node_ids[i] == id) return i;
  throw std::runtime_error("shell mesh: element refers to unknown node id " + str(id));
}

void ShellMesh::validate() const {
  const std::size_t n = node_ids.size(), ne = elem_plate.size();
  if (n == 0) throw std::runtime_error("shell mesh: no nodes");
  if (coords.size() != 3 * n)
    throw std::runtime_error("shell mesh: " + str(coords.size()) + " coordinates for " + str(n) + " nodes (need 3 each)");
  if (ne == 0) throw std::runtime_error("shell mesh: no elements");
  if (elem_nodes.size() != 4 * ne)
    throw std::runtime_error("shell mesh: " + str(elem_nodes.size()) + " connectivity entries for " + str(ne) +
                             " elements (need 4 each, -1 as the 4th of a triangle)");
  if (plates.empty()) throw std::runtime_error("shell mesh: no plates");
  for (std::size_t p = 0; p < plates.size(); ++p) {
    if (!(plates[p].thickness > 0))
      throw std::runtime_error("shell mesh: plate " + str(p) + " thickness " + std::to_string(plates[p].thickness) +
                               " (must be > 0)");
    if (plates[p].sand_side != 1 && plates[p].sand_side != -1)
      throw std::runtime_error("shell mesh: plate " + str(p) + " sand_side " + str(plates[p].sand_side) +
                               " (must be +1 or -1)");
    if (plates[p].name.empty() || plates[p].name.find_first_of(" \t\n/") != std::string::npos)
      throw std::runtime_error("shell mesh: plate " + str(p) + " name '" + plates[p].name +
                               "' (must be non-empty, without blanks or '/')");
  }
  std::unordered_map<std::int64_t, std::size_t> index;
  for (std::size_t i = 0; i < n; ++i)
    if (!index.emplace(node_ids[i], i).second) throw std::runtime_error("shell mesh: node id " + str(node_ids[i]) + " repeated");
  for (double c : coords)
    if (!std::isfinite(c)) throw std::runtime_error("shell mesh: non-finite node coordinate");
  std::vector<int> node_plate(n, -1);
  std::vector<std::size_t> plate_elems(plates.size(), 0);
  for (std::size_t e = 0; e < ne; ++e) {
    const int p = elem_plate[e];
    if (p < 0 || p >= static_cast<int>(plates.size()))
      throw std::runtime_error("shell mesh: element " + str(e) + " has plate index " + str(p) + " (have " +
                               str(plates.size()) + " plates)");
    ++plate_elems[p];
    const int nn = elem_nodes[4 * e + 3] < 0 ? 3 : 4;
    std::int64_t idx[4];
    for (int k = 0; k < nn; ++k) {
      auto it = index.find(elem_nodes[4 * e + k]);
      if (it == index.end())
        throw std::runtime_error("shell mesh: element " + str(e) + " refers to unknown node id " + str(elem_nodes[4 * e + k]));
      idx[k] = static_cast<std::int64_t>(it->second);
      for (int j = 0; j < k; ++j)
        if (idx[j] == idx[k]) throw std::runtime_error("shell mesh: element " + str(e) + " repeats a node");
      if (node_plate[idx[k]] >= 0 && node_plate[idx[k]] != p)
        throw std::runtime_error("shell mesh: node id " + str(elem_nodes[4 * e + k]) + " belongs to plates " +
                                 str(node_plate[idx[k]]) + " and " + str(p) + " (each plate needs its own nodes)");
      node_plate[idx[k]] = p;
    }
    double nrm[3];
    element_normal(coords, idx, nn, nrm);
    if (std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]) <= 0)
      throw std::runtime_error("shell mesh: element " + str(e) + " has zero area");
  }
  for (std::size_t p = 0; p < plates.size(); ++p)
    if (plate_elems[p] == 0) throw std::runtime_error("shell mesh: plate " + str(p) + " has no elements");
}

std::uint64_t ShellMesh::checksum() const {
  dspile::Fnv1a h;
  h.value(static_cast<std::uint64_t>(node_ids.size()));
  for (auto id : node_ids) h.value(id);
  for (double c : coords) h.value(c);
  h.value(static_cast<std::uint64_t>(elem_plate.size()));
  for (auto v : elem_nodes) h.value(v);
  for (auto v : elem_plate) h.value(v);
  for (const Plate &p : plates) {
    h.bytes(p.name.data(), p.name.size());
    h.value(p.thickness);
    h.value(p.sand_side);
  }
  return h.digest();
}

std::vector<double> offset_to_contact_face(const ShellMesh &mesh, const std::vector<double> &mid) {
  const std::size_t n = mesh.num_nodes();
  const std::vector<std::int64_t> idx = element_indices(mesh);
  std::vector<double> normal(3 * n, 0.0), half(n, 0.0);
  for (std::size_t e = 0; e < mesh.num_elements(); ++e) {
    const int nn = idx[4 * e + 3] < 0 ? 3 : 4;
    const Plate &p = mesh.plates[mesh.elem_plate[e]];
    double nrm[3];
    element_normal(mid, &idx[4 * e], nn, nrm);
    for (int k = 0; k < nn; ++k) {
      const std::int64_t i = idx[4 * e + k];
      for (int d = 0; d < 3; ++d) normal[3 * i + d] += p.sand_side * nrm[d];
      half[i] = 0.5 * p.thickness;
    }
  }
  std::vector<double> face(mid);
  for (std::size_t i = 0; i < n; ++i) {
    const double len = std::sqrt(normal[3 * i] * normal[3 * i] + normal[3 * i + 1] * normal[3 * i + 1] +
                                 normal[3 * i + 2] * normal[3 * i + 2]);
    if (len > 0)
      for (int d = 0; d < 3; ++d) face[3 * i + d] += half[i] * normal[3 * i + d] / len;
  }
  return face;
}

ContactFaces build_contact_faces(const ShellMesh &mesh) {
  mesh.validate();
  ContactFaces out;
  const std::vector<std::int64_t> idx = element_indices(mesh);
  out.of_plate.resize(mesh.plates.size());
  for (std::size_t e = 0; e < mesh.num_elements(); ++e) {
    const std::int64_t *q = &idx[4 * e];
    const std::int32_t p = mesh.elem_plate[e];
    auto add = [&](std::int64_t a, std::int64_t b, std::int64_t c) {
      out.of_plate[p].push_back(static_cast<std::int32_t>(out.triangles.size()));
      out.triangles.push_back(FaceTriangle{{static_cast<std::int32_t>(a), static_cast<std::int32_t>(b),
                                            static_cast<std::int32_t>(c)}, p});
    };
    add(q[0], q[1], q[2]);
    if (q[3] >= 0) add(q[0], q[2], q[3]);
  }
  out.face_coords = offset_to_contact_face(mesh, mesh.coords);
  return out;
}

bool write_plate_stl(const ShellMesh &mesh, const ContactFaces &faces, int plate, const std::string &path) {
  FILE *f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  const std::string &name = mesh.plates[plate].name;
  std::fprintf(f, "solid %s\n", name.c_str());
  for (std::int32_t t : faces.of_plate[plate]) {
    const FaceTriangle &tri = faces.triangles[t];
    const double *x[3];
    for (int k = 0; k < 3; ++k) x[k] = &faces.face_coords[3 * tri.node[k]];
    double a[3], b[3], nrm[3];
    for (int d = 0; d < 3; ++d) {
      a[d] = x[1][d] - x[0][d];
      b[d] = x[2][d] - x[0][d];
    }
    cross(a, b, nrm);
    const double len = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    std::fprintf(f, "  facet normal %.17g %.17g %.17g\n    outer loop\n", nrm[0] / len, nrm[1] / len, nrm[2] / len);
    // %.17g: the STL holds the exact doubles, so the LIGGGHTS mesh nodes equal the coupling positions bit for bit.
    for (int k = 0; k < 3; ++k) std::fprintf(f, "      vertex %.17g %.17g %.17g\n", x[k][0], x[k][1], x[k][2]);
    std::fprintf(f, "    endloop\n  endfacet\n");
  }
  std::fprintf(f, "endsolid %s\n", name.c_str());
  return std::fclose(f) == 0;
}

}  // namespace coupling
}  // namespace dspile
