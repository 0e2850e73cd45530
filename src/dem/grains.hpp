// Grain state as structure-of-arrays. Hot state (integrated every step) is kept apart from
// cold per-grain constants and from the flat vertex arrays shared by all grains.
#pragma once

#include "common/vec.hpp"
#include "dem/rigid_bodies.hpp"

#include <cstdint>
#include <vector>

namespace thermodem::dem {

/// Which degrees of freedom of a grain follow a prescribed velocity instead of Newton's law.
enum DofMask : std::uint8_t { kFree = 0, kPrescribeX = 1, kPrescribeY = 2, kPrescribeRotation = 4 };
static_assert(translation_bit(0) == kPrescribeX && translation_bit(1) == kPrescribeY &&
                  kRotationBit == kPrescribeRotation,
              "the 2D masks are the rigid bodies' bits (dem/rigid_motion.hpp)");

/// The 2D grains: the rigid-body state (dem/rigid_bodies.hpp; orientation θ in rad, mass
/// m = ρ t A, inertia I = ρ t J s² at the current scale) and the sphero-polygon shapes.
struct Grains : RigidBodies<Space2> {
    // --- hot state beyond the rigid bodies' ------------------------------------------------
    std::vector<double> scale; ///< homothetic factor s of the shape about its mass centre (1 at
                               ///< the reference state; thermal expansion, World::set_shapes)
    std::vector<double> temperature; ///< T (°C) projected from the heat solver; empty
                                     ///< when the run has no thermal coupling

    // --- cold per-grain constants ------------------------------------------------------------
    std::vector<double> inertia0;      ///< I at scale 1 (kg m²)
    std::vector<double> radius0;       ///< r at the reference temperature (m)
    std::vector<double> area;          ///< sphero-polygon area at r0, scale 1 (m²)
    std::vector<double> cell_area;     ///< area of the tessellation cell at scale 1 (m²)
    std::vector<double> char_length;   ///< L_c = 2A/P of the uneroded cell (m)
    std::vector<double> bound_radius;  ///< max distance of a core vertex from the centre (m)
    std::vector<double> bound_radius0; ///< bound_radius at scale 1 (m)

    // --- vertices of all grains, flat -----------------------------------------------------
    std::vector<int> vertex_begin{0};         ///< CSR offsets, size grains + 1
    std::vector<Vec2> local_vertex;           ///< core vertices in the body frame, × scale (m)
    std::vector<double> edge_inverse_length;  ///< 1/|edge| of the core edge from each vertex (1/m)
    std::vector<Vec2> local_vertex0;          ///< local_vertex at scale 1 (m)
    std::vector<double> edge_inverse_length0; ///< edge_inverse_length at scale 1 (1/m)
    std::vector<Vec2> world_vertex; ///< core vertices in the world frame, updated each step
    std::vector<Vec2> rotation;     ///< (cos θ, sin θ) per grain, updated with world_vertex

    int vertex_count(int g) const { return vertex_begin[g + 1] - vertex_begin[g]; }
    /// Global index of the vertex after global vertex k of grain g (wrapping).
    int next_vertex(int g, int k) const {
        return k + 1 < vertex_begin[g + 1] ? k + 1 : vertex_begin[g];
    }
};

/// The thermal state of the grains' shapes: sweep radius r and homothetic scale s of each grain
/// (coupling/thermal_expansion.hpp computes them from the temperatures; World::set_shapes
/// applies them).
struct GrainShapes {
    std::vector<double> radius; ///< r (m)
    std::vector<double> scale;  ///< s (–)
};

} // namespace thermodem::dem
