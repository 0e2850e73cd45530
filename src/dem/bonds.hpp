// Cohesive bonds at the shared faces of the tessellation, as flat arrays. Each bond is
// evaluated at the two Gauss points of its face (see laws/strain_bond.hpp and docs/model.md).
#pragma once

#include "common/vec.hpp"
#include "dem/wrench.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace thermodem::dem {

struct Bonds {
    // --- constant, but for the anchors, which follow the grains' scales ------------------
    std::vector<int> grain_a;
    std::vector<int> grain_b;
    std::vector<std::array<Vec2, 2>> anchor_a; ///< Gauss points on a's core, a's body frame (m)
    std::vector<std::array<Vec2, 2>> anchor_b; ///< Gauss points on b's core, b's body frame (m)
    /// The anchors at scale 1: anchor_a = s_a anchor0_a (World::set_shapes)
    std::vector<std::array<Vec2, 2>> anchor0_a;
    std::vector<std::array<Vec2, 2>> anchor0_b;
    std::vector<Vec2> normal_a;          ///< outward face normal of a (toward b), a's body frame
    std::vector<Vec2> normal_b;          ///< outward face normal of b (toward a), b's body frame
    std::vector<double> area;            ///< A = face length × thickness (m²)
    std::vector<double> length0;         ///< reference length L0 = r_a0 + r_b0 (m)
    std::vector<double> inverse_length0; ///< 1/L0 (1/m)
    std::vector<int> pair_params;        ///< index into the bond parameter table

    // --- state and per-step results ---------------------------------------------------------
    std::vector<std::uint8_t> broken;
    std::vector<std::array<Vec2, 2>> point; ///< application points (world), per Gauss point
    std::vector<std::array<Vec2, 2>> force; ///< force on grain b at each Gauss point (N)
    std::vector<std::array<double, 2>> normal_strain;     ///< ε_n per Gauss point
    std::vector<std::array<double, 2>> tangential_strain; ///< ε_t per Gauss point
    std::vector<Wrench> wrench; ///< two per bond: [2b] total on grain a, [2b+1] on grain b

    int size() const { return static_cast<int>(grain_a.size()); }
};

} // namespace thermodem::dem
