// 2D Voronoi specimens: seeds thrown at random with a minimum spacing (seeded), optionally
// relaxed toward centroidal Voronoi cells (Lloyd), the Voronoi diagram of CGAL's Delaunay
// triangulation clipped to a convex outline, and a circular hole made by mirror seeds (each
// seed near the hole is reflected across the hole's tangent at its foot point, so the
// bisectors of seed and mirror approximate the circle and every cell stays a convex
// intersection of half-planes, conforming to its neighbours).
#pragma once

#include "specimen/tessellation.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace thermodem::specimen {

/// The region to fill: a convex polygon (counter-clockwise), optionally minus a circle.
struct Outline {
    std::vector<Vec2> boundary;
    struct Hole {
        Vec2 center;
        double radius;
    };
    std::optional<Hole> hole;
    std::string name; ///< for messages
};

Outline rectangle_outline(double width, double height);            ///< [0, w] × [0, h]
Outline disc_outline(double radius, double segment_length);        ///< centred at the origin
Outline square_with_hole_outline(double side, double hole_radius); ///< centred at the origin

struct VoronoiSettings {
    double grain_size = 0;  ///< target mean grain size: equivalent diameter of the mean cell (m)
    double size_spread = 0; ///< in [0, 0.9): seed spacing varies by ± this fraction
    int lloyd_iterations = 0;
    std::uint64_t seed = 1;
};

/// The Voronoi tessellation of the outline. Throws InputError when the grain size does not fit
/// the outline or the seeds cannot be placed.
Tessellation voronoi_tessellation(const Outline& outline, const VoronoiSettings& settings);

/// Equivalent diameters d = √(4A/π) of the cells of a tessellation (m), the grain-size
/// distribution a run reports.
struct GrainSizeStatistics {
    int count = 0;
    double mean = 0, stddev = 0, min = 0, max = 0, d10 = 0, d50 = 0, d90 = 0;
};
GrainSizeStatistics grain_size_statistics(const std::vector<double>& cell_areas);

} // namespace thermodem::specimen
