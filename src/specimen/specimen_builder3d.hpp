// 3D specimens: grains (eroded cells with exact mass properties, in their principal frames)
// and bond seeds (the shared faces) from a 3D tessellation.
#pragma once

#include "geometry/sphero_polyhedron.hpp"
#include "specimen/tessellation3d.hpp"

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace thermodem::specimen {

struct GrainShape3 {
    Vec3 centroid;                  ///< mass centre in the world frame (m)
    Eigen::Quaterniond orientation; ///< principal frame → world (the body frame)
    /// The core in the body frame: vertices about the centroid along the principal axes (m).
    geometry::ConvexPolyhedron core;
    double sweep_radius; ///< r0 (m)
    double volume;       ///< V of core ⊕ ball(r0) (m³)
    Vec3 principal_moments; ///< ∫ (|y|² − y_k²) dV about the principal axes (m⁵); × ρ: kg m²
    double cell_volume;     ///< of the uneroded cell (m³)
    /// L_c = 3V/S of the uneroded cell (m), the 3D form of 2D's 2A/P (Eq. 8's length).
    double characteristic_length;
    int physical_group; ///< index into Specimen3::physical_groups, −1 when none
};

/// Two grains bonded at the shared face of their uneroded cells (world frame).
struct BondSeed3 {
    int grain_a;
    int grain_b;
    std::vector<Vec3> polygon; ///< counter-clockwise about `normal`
    Vec3 normal;               ///< unit, from a to b
};

struct Specimen3 {
    std::vector<GrainShape3> grains;
    std::vector<BondSeed3> bonds;
    std::vector<std::string> physical_groups;
    std::string source;
    Vec3 lower = Vec3::Zero(); ///< bounding box of the uneroded cells (m)
    Vec3 upper = Vec3::Zero();
};

/// Every cell is checked convex, eroded by `sweep_radius` and given exact mass properties;
/// every face shared by two cells with an area above 1e-9 of the mean cell's face area² scale
/// (V^(2/3)) becomes a bond seed (slivers of Voronoi rounding carry no bond). Grains are
/// numbered along the Z-order curve of the cells' centres (the mean of their vertices;
/// specimen/z_order.hpp), bonds sorted by their grains. Throws InputError naming the cell (its
/// index in the tessellation) when one cannot be eroded.
Specimen3 build_specimen3(const Tessellation3D& tess, double sweep_radius);

} // namespace thermodem::specimen
