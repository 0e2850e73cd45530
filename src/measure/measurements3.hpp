// Measurements of a 3D world (dem::World3): Love–Weber stress, platen stress and strain,
// crack counts, kinetic energy and the unbalanced-force ratio. The conventions of
// measure/measurements.hpp: Love–Weber stress tension-positive, platen stress and axial strain
// compression-positive.
#pragma once

#include "common/vec.hpp"
#include "dem/world3.hpp"

#include <string>
#include <vector>

namespace thermodem::measure {

struct PlatenReading3 {
    std::string name;
    double normal_force; ///< force pressing the platen, along -normal (N), compression > 0
    double stress;       ///< normal_force / loaded area (Pa)
    double displacement; ///< distance moved along its normal since the start (m)
};

struct Snapshot3 {
    long step;
    double time;                   ///< (s)
    double kinetic_energy;         ///< Σ ½mv² + ½ωᵀIω (J)
    double unbalanced_force_ratio; ///< mean |F_net| over mean |interaction force|
    int contacts_touching;         ///< grain pairs with a touching feature pair
    int bonds_intact;
    int cracks_tensile;
    int cracks_shear;
    /// Love–Weber stress of the specimen, (1/V) Σ_grains Σ_c (x_c − x) ⊗ f_c over contacts,
    /// bonds and platen contacts, V the tessellation's volume (nominal stress) (Pa, tension > 0)
    Mat3 mean_stress;
    std::vector<PlatenReading3> platens;
    double axial_strain; ///< between the first two platens, compression > 0; NaN if none
};

/// `specimen_volume`: Σ of the tessellation's cell volumes (m³).
Snapshot3 snapshot(const dem::World3& world, double specimen_volume);

/// Σ over grains of Σ_c (x_c − x_g) ⊗ f_c (N m): the specimen's Love–Weber sum, its stress times
/// its volume. Each interaction counts on both grains (on a platen contact, on the grain only).
/// `contacts`: the world's (dem::World3::contacts(), a list made on each call).
Mat3 love_weber_sum(const dem::World3& world, const dem::FeatureContacts3& contacts);

} // namespace thermodem::measure
