#include "coupling/relaxation.hpp"

#include "common/interrupt.hpp"
#include "measure/measurements.hpp"

#include <algorithm>
#include <cmath>

namespace thermodem::coupling {

void ramp_sweep_radii(dem::World& world, const std::vector<double>& target, long steps) {
    const std::vector<double> start = world.grains().radius;
    const int n = world.grains().size();
    for (long s = 1; s <= steps; ++s) {
        const double f = static_cast<double>(s) / steps;
        std::vector<double>& r = world.grains().radius;
        for (int g = 0; g < n; ++g)
            r[g] = start[g] + f * (target[g] - start[g]);
        world.step();
    }
    world.grains().radius = target;
}

double thermal_reference_force(const dem::World& world) {
    const dem::Grains& g = world.grains();
    const dem::Bonds& b = world.bonds();
    double sum = 0.0;
    int count = 0;
    for (int k = 0; k < b.size(); ++k) {
        if (b.broken[k]) continue;
        const int a = b.grain_a[k], c = b.grain_b[k];
        const double growth = (g.radius[a] - g.radius0[a]) + (g.radius[c] - g.radius0[c]);
        const double stiffness =
            world.bond_params()[b.pair_params[k]].normal_modulus * b.area[k] / b.length0[k];
        sum += stiffness * std::abs(growth);
        ++count;
    }
    return count ? sum / count : 0.0;
}

double equilibrium_ratio(const dem::World& world, double reference_force) {
    const measure::ForceBalance f = measure::force_balance(world);
    const double scale = std::max(f.mean_interaction, reference_force);
    return scale > 0.0 ? f.mean_unbalanced / scale : 0.0;
}

RelaxationResult relax(dem::World& world, const RelaxationSettings& settings,
                       std::optional<double> reference_force) {
    const double reference = reference_force ? *reference_force : thermal_reference_force(world);
    RelaxationResult r;
    while (r.steps < settings.max_steps) {
        const long n = std::min(settings.check_interval, settings.max_steps - r.steps);
        for (long i = 0; i < n; ++i)
            world.step();
        r.steps += n;
        r.ratio = equilibrium_ratio(world, reference);
        if (r.ratio < settings.tolerance) {
            r.converged = true;
            break;
        }
        if (interrupt_requested()) break; // the run writes what it has and stops
    }
    return r;
}

} // namespace thermodem::coupling
