// Measurements of a DEM world: platen stress and strain, Love–Weber stresses, crack counts,
// kinetic energy and the unbalanced-force ratio. Sign conventions: Love–Weber stress is
// tension-positive (continuum convention); platen stress and axial strain are
// compression-positive (the rock-testing convention).
#pragma once

#include "dem/world.hpp"

#include <string>
#include <vector>

namespace thermodem::measure {

struct PlatenReading {
    std::string name;
    double normal_force; ///< force pressing the platen, along -normal (N), compression > 0
    double stress;       ///< normal_force / (loaded length × thickness) (Pa)
    double displacement; ///< distance moved along its normal since the start (m)
};

struct Snapshot {
    long step;
    double time;                   ///< (s)
    double kinetic_energy;         ///< Σ ½mv² + ½Iω² (J)
    double unbalanced_force_ratio; ///< mean |F_net| of free grains / mean |interaction force|
    int contacts_touching;
    int bonds_intact;
    int cracks_tensile;
    int cracks_shear;
    Mat2 mean_stress; ///< volume average of the grain stresses (Pa), tension > 0
    std::vector<PlatenReading> platens;
    double axial_strain; ///< between the first two platens, compression > 0; NaN if none
};

Snapshot snapshot(const dem::World& world);

/// Love–Weber stress of each grain, σ = (1/V) Σ_c (x_c − x) ⊗ f_c over its contacts, bonds and
/// platen contacts, with V = A t (Pa, tension positive).
std::vector<Mat2> grain_stresses(const dem::World& world);

} // namespace thermodem::measure
