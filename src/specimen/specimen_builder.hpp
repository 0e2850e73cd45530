// Turns a tessellation into grains (eroded sphero-polygons with exact mass properties) and
// bond seeds (one per shared edge).
#pragma once

#include "specimen/tessellation.hpp"

#include <string>
#include <vector>

namespace thermodem::specimen {

struct GrainShape {
    Vec2 centroid;                ///< mass centre in the world frame (m)
    std::vector<Vec2> core;       ///< core vertices relative to the centroid, CCW (m)
    double sweep_radius;          ///< r0 (m)
    double area;                  ///< sphero-polygon area A_core + P r + π r² (m²)
    double polar_moment;          ///< ∫|x - c|² dA (m⁴)
    double cell_area;             ///< area of the uneroded tessellation cell (m²)
    double characteristic_length; ///< L_c = 2A/P of the uneroded cell (m), Eq. 8
    int physical_group;           ///< index into Specimen::physical_groups, -1 when none
};

/// Two grains bonded along the shared face [p0, p1] of their uneroded cells.
struct BondSeed {
    int grain_a;
    int grain_b;
    Vec2 p0;
    Vec2 p1;
};

struct Specimen {
    std::vector<GrainShape> grains;
    std::vector<BondSeed> bonds;
    std::vector<std::string> physical_groups;
    std::string source;
    Vec2 lower = Vec2::Zero(); ///< bounding box of the uneroded cells (m)
    Vec2 upper = Vec2::Zero();
};

/// Every cell is checked convex, eroded by `sweep_radius` and given exact mass properties;
/// every edge shared by two cells becomes a bond seed. Grains are numbered along a Z-order
/// curve of the cell centres (memory locality), not in the tessellation's cell order.
Specimen build_specimen(const Tessellation& tess, double sweep_radius);

} // namespace thermodem::specimen
