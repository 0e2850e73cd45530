// Convex sphero-polyhedra: a convex core polyhedron ⊕ a ball of radius r (the sweep radius).
//
// As in 2D, a tessellation cell becomes a grain by eroding it: every face plane moves inward
// by r and the core is the intersection of the moved half-spaces (faces, edges and vertices
// that vanish drop out). core ⊕ ball(r) is the cell with rounded edges and corners, so two
// cells that shared a face give grains whose cores are exactly r_i + r_j apart there.
//
// The half-space intersection is voro++'s convex cell (`voro::voronoicell_neighbor`: a box cut
// by planes, robust to the degenerate vertices of Voronoi cells), in coordinates scaled to
// the cell's size so that its absolute tolerance (1e-11) is relative.
#pragma once

#include "common/vec.hpp"

#include <string>
#include <vector>

namespace thermodem::geometry {

/// A convex polyhedron: vertices and faces, each face a loop of vertex indices
/// counter-clockwise seen from outside (its normal (v1 − v0) × (v2 − v0) points out).
struct ConvexPolyhedron {
    std::vector<Vec3> vertices;
    std::vector<std::vector<int>> faces;
    /// Per face, the index of the half-space it lies on when the polyhedron came from
    /// `intersect_half_spaces` (which plane of the cell survived as this face); else −1.
    std::vector<int> face_plane;
};

/// The half-space {x : n·x ≤ offset}, n a unit vector.
struct HalfSpace {
    Vec3 normal;
    double offset;
};

/// One edge between two faces: vertices a → b run counter-clockwise in face `left` (seen from
/// outside) and b → a in face `right`.
struct PolyhedronEdge {
    int a, b;
    int left, right;
};

/// Turns every face loop counter-clockwise seen from outside (the vertex mean is inside a
/// convex polyhedron).
void orient_faces_outward(ConvexPolyhedron& p);

/// Unit outward normal of face f (the sum of its fan's cross products about its first vertex).
Vec3 face_normal(const ConvexPolyhedron& p, std::size_t f);
double face_area(const ConvexPolyhedron& p, std::size_t f);
Vec3 face_centroid(const ConvexPolyhedron& p, std::size_t f);
std::vector<HalfSpace> face_planes(const ConvexPolyhedron& p);
/// Each edge once. Throws InputError naming `what` when an edge is not shared by exactly two
/// faces (the surface is not closed).
std::vector<PolyhedronEdge> polyhedron_edges(const ConvexPolyhedron& p,
                                             const std::string& what = "polyhedron");
double volume(const ConvexPolyhedron& p);
double surface_area(const ConvexPolyhedron& p);
/// The largest extent of the vertices' bounding box (m).
double bounding_size(const ConvexPolyhedron& p);

/// The intersection of the half-spaces inside the box [lo, hi] (which must contain it), with
/// each face's half-space index in `face_plane`. Throws InputError naming `what` when the
/// intersection has no interior (volume ≤ 1e-12 of the box's).
ConvexPolyhedron intersect_half_spaces(const std::vector<HalfSpace>& planes, const Vec3& lo,
                                       const Vec3& hi, const std::string& what);

/// A convex polyhedron from its vertices and face loops (any orientation), checked: at least
/// 4 vertices, finite, every face planar (within 1e-7 of the size) and a closed surface, the
/// solid convex (every vertex on the inner side of every face plane, to 1e-7), positive volume.
/// Face loops are turned counter-clockwise seen from outside. Throws InputError naming `what`.
ConvexPolyhedron checked_convex_polyhedron(ConvexPolyhedron p, const std::string& what);

/// Erodes a convex cell by r: the intersection of its faces' half-spaces moved inward by r.
/// `face_plane` of the core gives the cell face each core face came from. Throws InputError
/// naming `what` when nothing of positive volume is left (r too large for the cell).
ConvexPolyhedron erode(const ConvexPolyhedron& cell, double r, const std::string& what);

/// Exact volume and second moments of core ⊕ ball(r), per unit density.
struct MassProperties3 {
    double volume; ///< V = V_core + S_core r + M r² + 4/3 π r³ (Steiner) (m³)
    Vec3 centroid; ///< volume centroid (m), in the frame of the core's vertices
    Mat3 inertia;  ///< ∫ (|y|² 𝟙 − y yᵀ) dV, y = x − centroid (m⁵); × ρ: kg m²
};

/// Sums the exact moments of the pieces of core ⊕ ball(r): the core polyhedron, one slab
/// (face × [0, r] along its normal) per face, one cylindrical wedge per edge (opening angle
/// π − interior dihedral angle) and one ball sector per vertex (its normal cone).
MassProperties3 sphero_polyhedron_mass(const ConvexPolyhedron& core, double r);

/// Integrals over a convex spherical polygon P (vertices n_k on the unit sphere,
/// counter-clockwise seen from outside, joined by great-circle arcs): the solid angle
/// Ω = ∫dΩ, W1 = ∫u dΩ and W2 = ∫u uᵀ dΩ. u_i and u_i u_j − δ_ij/3 are spherical harmonics of
/// degree 1 and 2 (Δ_S Y = −l(l+1) Y), so Green's theorem on the sphere turns their integrals
/// into sums over the arcs, with m = p × q/|p × q| the arc's unit normal (pointing into P),
/// θ its angle and w = ∫u ds = p sin θ + (m × p)(1 − cos θ):
/// W1 = ½ Σ θ m,   W2 = Ω/3 𝟙 + ⅙ Σ (m wᵀ + w mᵀ).
/// Ω sums the triangles of a fan (Van Oosterom–Strackee:
/// tan(Ω/2) = a·(b × c)/(1 + a·b + b·c + c·a)). A vertex's ball sector needs them.
struct SphericalPolygonIntegrals {
    double solid_angle = 0.0;
    Vec3 first = Vec3::Zero();
    Mat3 second = Mat3::Zero();
};
SphericalPolygonIntegrals spherical_polygon_integrals(const std::vector<Vec3>& vertices);

/// Principal moments (ascending) and axes (columns, a right-handed frame) of an inertia
/// tensor.
struct PrincipalInertia {
    Vec3 moments;
    Mat3 axes;
};
PrincipalInertia principal_inertia(const Mat3& inertia);

} // namespace thermodem::geometry
