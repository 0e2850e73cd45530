// The numerical guards of the 3D world (dem/guard.hpp's checks for dem::World3), checked by
// World3::step() every `check_interval` steps; a failed check throws RunError (a penetration:
// PenetrationError) naming the step, the grain or pair and the quantity.
//
//  - finite state: position, velocity, orientation, angular velocity, force, torque;
//  - step displacement |v| Δt ≤ max_step_displacement × (bound radius + r);
//  - overlap of a core vertex with the other grain of a candidate pair whose bounding spheres
//    meet: δ = r_a + r_b − d(vertex, core b) ≤ max_overlap × (r_a + r_b), with
//    δ = r_a + r_b + depth for a vertex inside the other core (by default 1: a vertex must
//    not enter the other core, where the feature pairs are no longer defined). d is exact
//    for a convex core (the nearest of the faces the vertex sees). The same bound holds for
//    every point of each core edge (cores crossing edge through edge, no vertex inside the
//    other: the edge clipped by the other core's face planes, then its distance to that
//    core's edges);
//  - kinetic energy not growing geometrically (EnergyGrowthCheck).
#pragma once

#include "dem/guard.hpp"

#include <vector>

namespace thermodem::dem {

class World3;

/// Overlap δ of core vertex v of grain a with grain b's sphero-polyhedron (m): r_a + r_b − d,
/// d the distance of the vertex from b's core, negative d (its depth) when inside.
double vertex_overlap(const World3& world, int a, int v, int b);

class Guard3 {
  public:
    explicit Guard3(GuardSettings settings = {}) : settings_(settings) {}
    const GuardSettings& settings() const { return settings_; }
    /// Throws RunError when the world fails a check.
    void check(const World3& world);
    std::vector<double> state() const { return energy_.state(); }
    void set_state(const std::vector<double>& s) { energy_.set_state(s); }

  private:
    void check_finite(const World3& world) const;
    void check_displacement(const World3& world) const;
    void check_overlap(const World3& world) const;

    GuardSettings settings_;
    EnergyGrowthCheck energy_;
};

} // namespace thermodem::dem
