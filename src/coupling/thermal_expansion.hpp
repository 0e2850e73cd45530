// Thermal expansion of the grains: the shape of every grain at its temperature.
//
// Homothetic expansion (the default, `[coupling] expansion = "homothetic"`): a grain at
// temperature T is its reference sphero-polygon scaled about its mass centre by
//   s = 1 + α (T − T0)                                                            (–)
// core vertices and sweep radius alike (r = s r0); the mass is kept, the moment of inertia is
// × s², and every bond's anchors scale with their own grain (dem::World::set_shapes). A free
// specimen of one material is then, at equilibrium, the reference specimen scaled by s about
// any point: every bond and contact is unstrained on any tessellation, and the strain is α ΔT.
//
// Sweep-radius expansion (the paper's Eq. 8, `expansion = "sweep_radius"`):
//   r(T) = r0 + α L_c (T − T0),   L_c = 2A/P of the uneroded cell               (m)
// with the core rigid. It moves every face of a square or a triangle by α ΔT times the face's
// distance from the cell's incentre, as the homothety does; but the bonds' anchors stay put
// on the rigid cores, so neighbours whose centres are offset along their face slide against
// each other by α ΔT × the offset, and a Voronoi cell (not tangential) does not move all its
// faces by the same strain: a free specimen of triangles or Voronoi cells builds stress
// (docs/model.md, "Thermal expansion").
//
// α (1/K) is the grain's material's, T0 (°C) the temperature at which the specimen was built
// stress-free.
#pragma once

#include "coupling/expansion_model.hpp"
#include "dem/grains.hpp"
#include "dem/material.hpp"
#include "dem/world.hpp"

#include <vector>

namespace thermodem::coupling {

inline double expanded_sweep_radius(double r0, double alpha, double char_length,
                                    double temperature_change) {
    return r0 + alpha * char_length * temperature_change;
}

inline double homothetic_scale(double alpha, double temperature_change) {
    return 1.0 + alpha * temperature_change;
}

/// The shape (sweep radius, scale) of every grain at its temperature (grains.temperature,
/// °C). Throws RunError when cooling would shrink a sweep radius or a scale to zero.
dem::GrainShapes thermal_shapes(const dem::Grains& grains,
                                const std::vector<dem::Material>& materials,
                                double reference_temperature, ExpansionModel model);

/// Gives every grain of the world its shape at its temperature (World::set_shapes).
void apply_thermal_expansion(dem::World& world, double reference_temperature, ExpansionModel model);

/// How far grain g's faces have moved out by its thermal growth (m): (s − 1) L_c for the
/// homothety, r − r0 for Eq. 8 (the sum of both in general). The scale of the force a
/// constrained expansion carries (coupling/relaxation.hpp).
inline double thermal_face_growth(const dem::Grains& grains, int g) {
    return (grains.radius[g] - grains.scale[g] * grains.radius0[g]) +
           (grains.scale[g] - 1.0) * grains.char_length[g];
}

} // namespace thermodem::coupling
