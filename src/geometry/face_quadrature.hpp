// The quadrature of a bonded face: the four points at which a 3D bond measures its strains.
//
// A bond between two grains that shared a planar convex face acts as a distributed spring over
// that face. Its stiffness against opening, sliding, bending and twisting is that of the face's
// area A, its first moments (the centroid c) and its second moments (the principal moments
// I_1, I_2 about c along the principal axes e_1, e_2 in the face's plane). Four points of weight
// A/4 on the principal axes,
//   c ± √(2 I_1/A) e_1,   c ± √(2 I_2/A) e_2,     I_k = ∫ (x·e_k)² dA  (m⁴),
// integrate every polynomial of degree ≤ 2 over the face exactly (∫1, ∫x_k, ∫x_k x_l), so a
// linear strain field gives the exact face resultant and moment. It is the 3D form of the 2D
// bond's two Gauss points at ±L/(2√3) = ±√(I/A) of a segment of length L (weights L/2).
// For a square of side s the points are at s/√6 from the centre, inside the face; for an
// equilateral triangle they lie at the inradius, on its edges, and a slender triangle's can lie
// beyond them. The anchors are body points of the grains and need not lie on the face.
#pragma once

#include "common/vec.hpp"

#include <array>
#include <vector>

namespace thermodem::geometry {

struct FaceQuadrature {
    double area;                  ///< A (m²)
    Vec3 centroid;                ///< c (m)
    Vec3 normal;                  ///< unit normal of the face (as given)
    std::array<Vec3, 2> axis;     ///< principal axes e_1, e_2 in the plane (e_1 × e_2 = normal)
    std::array<double, 2> moment; ///< I_1 ≤ I_2 about c (m⁴)
    std::array<Vec3, 4> point; ///< c + √(2I_1/A) e_1, c − …, c + √(2I_2/A) e_2, c − …
    double weight;             ///< A/4 (m²), the same for the four points
};

/// The quadrature of the planar convex polygon (vertices in order about `normal`, unit).
FaceQuadrature face_quadrature(const std::vector<Vec3>& polygon, const Vec3& normal);

} // namespace thermodem::geometry
