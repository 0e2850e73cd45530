#include "dem/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace thermodem::dem {

std::vector<double> grain_stiffness_bound(const World& world) {
    const Grains& g = world.grains();
    const Bonds& b = world.bonds();
    std::vector<double> k(g.size(), 0.0);
    for (int i = 0; i < b.size(); ++i) {
        const Material& ma = world.materials()[g.material[b.grain_a[i]]];
        const Material& mb = world.materials()[g.material[b.grain_b[i]]];
        const double modulus = std::max(world.bond_law().modulus_bound(ma.bond),
                                        world.bond_law().modulus_bound(mb.bond));
        const double kb = modulus * b.area[i] / b.length0[i];
        k[b.grain_a[i]] += kb;
        k[b.grain_b[i]] += kb;
    }
    double platen_k = 0.0;
    for (const Platen& p : world.platens())
        platen_k = std::max(platen_k, world.contact_law().stiffness_bound(p.contact));
    for (int i = 0; i < g.size(); ++i) {
        const Material& m = world.materials()[g.material[i]];
        k[i] += 2.0 * g.vertex_count(i) *
                std::max(world.contact_law().stiffness_bound(m.contact), platen_k);
    }
    return k;
}

TimeStepEstimate critical_time_step(const World& world) {
    const Grains& g = world.grains();
    const std::vector<double> k = grain_stiffness_bound(world);
    TimeStepEstimate best{1e300, -1};
    for (int i = 0; i < g.size(); ++i) {
        const double reach = g.bound_radius[i] + g.radius[i];
        const double dt =
            std::min(std::sqrt(g.mass[i] / k[i]), std::sqrt(g.inertia[i] / (k[i] * reach * reach)));
        if (dt < best.critical) best = {dt, i};
    }
    return best;
}

DensityScaling scale_density_to_median_step(World& world) {
    Grains& g = world.grains();
    const std::vector<double> k = grain_stiffness_bound(world);
    DensityScaling s{critical_time_step(world).critical, 0.0, 0.0, 0.0, 0.0};
    std::vector<double> steps(g.size());
    for (int i = 0; i < g.size(); ++i)
        steps[i] = std::sqrt(g.mass[i] / k[i]);
    std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
    const double target = steps[steps.size() / 2];
    for (int i = 0; i < g.size(); ++i) {
        const double reach = g.bound_radius[i] + g.radius[i];
        const double mass = std::max(g.mass[i], k[i] * target * target);
        const double inertia = std::max(g.inertia[i], k[i] * reach * reach * target * target);
        s.mass_factor_mean += mass / g.mass[i] / g.size();
        s.mass_factor_max = std::max(s.mass_factor_max, mass / g.mass[i]);
        s.inertia_factor_mean += inertia / g.inertia[i] / g.size();
        g.mass[i] = mass;
        g.inertia[i] = inertia;
        g.inertia0[i] = inertia / (g.scale[i] * g.scale[i]);
    }
    s.critical_after = critical_time_step(world).critical;
    return s;
}

} // namespace thermodem::dem
