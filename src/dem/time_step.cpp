#include "dem/time_step.hpp"

#include <algorithm>
#include <cmath>

namespace thermodem::dem {

TimeStepEstimate critical_time_step(const World& world) {
    const Grains& g = world.grains();
    const Bonds& b = world.bonds();
    std::vector<double> k(g.size(), 0.0);
    for (int i = 0; i < b.size(); ++i) {
        const Material& ma = world.materials()[g.material[b.grain_a[i]]];
        const Material& mb = world.materials()[g.material[b.grain_b[i]]];
        const double modulus = std::max({ma.bond_normal_modulus, ma.bond_tangential_modulus,
                                         mb.bond_normal_modulus, mb.bond_tangential_modulus});
        const double kb = modulus * b.area[i] / b.length0[i];
        k[b.grain_a[i]] += kb;
        k[b.grain_b[i]] += kb;
    }
    double platen_k = 0.0;
    for (const Platen& p : world.platens())
        platen_k = std::max({platen_k, p.params.normal_stiffness, p.params.tangential_stiffness});
    TimeStepEstimate best{1e300, -1};
    for (int i = 0; i < g.size(); ++i) {
        const Material& m = world.materials()[g.material[i]];
        k[i] += 2.0 * g.vertex_count(i) *
                std::max({m.contact_normal_stiffness, m.contact_tangential_stiffness, platen_k});
        const double reach = g.bound_radius[i] + g.radius[i];
        const double dt =
            std::min(std::sqrt(g.mass[i] / k[i]), std::sqrt(g.inertia[i] / (k[i] * reach * reach)));
        if (dt < best.critical) best = {dt, i};
    }
    return best;
}

} // namespace thermodem::dem
