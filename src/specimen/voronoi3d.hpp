// 3D Voronoi specimens: seeds thrown at random with a minimum spacing (seeded, SplitMix64),
// optionally relaxed toward centroidal Voronoi cells (Lloyd), and the Voronoi cells of voro++
// (`voro::container`, O(N), neighbours from `voronoicell_neighbor::neighbors`) inside a convex
// solid, optionally minus a central borehole along z.
//
// Every cell stays a convex intersection of half-spaces that conforms to its neighbours (the
// shared faces of two cells coincide):
// - the outer solid is an intersection of planes that cut every cell alike (after voro++ has
//   cut it by its neighbours). A cylinder's lateral surface is a regular prism of n planes
//   whose edges lie on the circle (like the 2D disc outline). voro++'s wall_cylinder is not
//   used: it cuts each cell by the plane tangent at its seed's foot point, a different plane
//   per cell, so the faces of neighbouring cells near the wall do not coincide (measured: 452
//   of 2578 pairs, and the cells overhang the cylinder by 1.5% of its volume);
// - the borehole is concave for the solid, so it is made by mirror seeds as in 2D: each seed
//   within a radius of the hole is reflected across the plane tangent to the hole at its foot
//   point, and the bisector of seed and mirror is that tangent plane. The hole is then a
//   polyhedron around the cylinder, no cell inside it: most of its wall (measured: 70% of the
//   area at a = d, 80% at 1.5 d, 90% at 3 d, worst of 20 seeds each) lies on those tangent
//   planes, the rest on bisectors of a seed and a neighbour's mirror, up to 0.36 d outside
//   the cylinder. A borehole needs a radius a ≥ the grain size d.
// voro++ works in coordinates scaled to the domain's size, since its tolerance (1e-11) is
// absolute.
#pragma once

#include "specimen/tessellation3d.hpp"
#include "specimen/voronoi.hpp"

#include <optional>
#include <string>
#include <vector>

namespace thermodem::specimen {

/// The solid to fill: a convex polyhedron (the intersection of half-spaces) inside a bounding
/// box, optionally minus a cylindrical borehole parallel to z through it.
struct Domain3D {
    std::vector<geometry::HalfSpace> planes;
    Vec3 lo, hi; ///< bounding box of the convex solid (m)
    struct Borehole {
        Vec2 axis;     ///< (x, y) of the borehole's axis (m)
        double radius; ///< m
    };
    std::optional<Borehole> borehole;
    double volume = 0.0; ///< the convex solid's exact volume minus π a² × height (m³)
    std::string name;    ///< for messages
};

/// [0, a] × [0, b] × [0, c].
Domain3D box_domain(double a, double b, double c);
/// A cylinder of radius R along z, z in [0, H] (a UCS specimen: H = 2 × 2R). Its lateral
/// surface is a regular prism of n = max(24, ⌈2πR / segment_length⌉) faces with its edges on
/// the circle: volume n/2 R² sin(2π/n) H, below π R² H by a fraction ≈ (2π/n)²/6.
Domain3D cylinder_domain(double radius, double height, double segment_length);
/// A Brazilian disc: the cylinder of radius R and thickness t, z in [0, t].
Domain3D disc_domain(double radius, double thickness, double segment_length);
/// [−a/2, a/2] × [−b/2, b/2] × [0, c] with a borehole of radius r along the z axis.
Domain3D box_with_borehole_domain(double a, double b, double c, double hole_radius);
/// The cylinder of `cylinder_domain` with a borehole of radius r along its axis.
Domain3D cylinder_with_borehole_domain(double radius, double height, double hole_radius,
                                       double segment_length);

/// The Voronoi tessellation of the domain, one cell per seed: N = round(V / (π d³/6)) seeds
/// for the grain size d (the equivalent sphere diameter of the mean cell), seeds at least
/// spacing × (w_i + w_j)/2 apart (spacing 0.7 (V/N)^⅓, w in [1 − spread, 1 + spread]) and
/// half that from the walls. The cells are numbered along the Z-order (Morton) curve of the
/// bounding box through their first seeds, so that neighbouring grains are near each other in
/// memory (the step's cost per grain then stays flat with the specimen's size). Faces on the
/// outer solid are kOuterBoundary, faces on the borehole kHoleBoundary. Throws InputError when the
/// grain size does not fit the domain, the seeds cannot be placed, or the borehole's radius is
/// below the grain size.
Tessellation3D voronoi_tessellation3d(const Domain3D& domain, const VoronoiSettings& settings);

/// Grain-size statistics of a 3D tessellation: equivalent sphere diameters d = (6V/π)^⅓ of
/// the cell volumes (m³).
GrainSizeStatistics grain_size_statistics3d(const std::vector<double>& cell_volumes);

} // namespace thermodem::specimen
