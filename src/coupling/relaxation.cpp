#include "coupling/relaxation.hpp"

#include "coupling/thermal_expansion.hpp"
#include "measure/measurements.hpp"

#include <algorithm>
#include <cmath>

namespace thermodem::coupling {

void ramp_shapes(dem::World& world, const dem::GrainShapes& target, long steps) {
    const dem::GrainShapes start = world.shapes();
    const int n = world.grains().size();
    dem::GrainShapes now = start;
    for (long s = 1; s <= steps; ++s) {
        const double f = static_cast<double>(s) / steps;
        for (int g = 0; g < n; ++g) {
            now.radius[g] = start.radius[g] + f * (target.radius[g] - start.radius[g]);
            now.scale[g] = start.scale[g] + f * (target.scale[g] - start.scale[g]);
        }
        world.set_shapes(now);
        world.step();
    }
    world.set_shapes(target);
}

double thermal_reference_force(const dem::World& world) {
    const dem::Grains& g = world.grains();
    const dem::Bonds& b = world.bonds();
    double sum = 0.0, floor = 0.0;
    int count = 0;
    for (int k = 0; k < b.size(); ++k) {
        if (b.broken[k]) continue;
        const int a = b.grain_a[k], c = b.grain_b[k];
        const double growth = thermal_face_growth(g, a) + thermal_face_growth(g, c);
        const double stiffness = world.bond_normal_modulus(k) * b.area[k] / b.length0[k];
        sum += stiffness * std::abs(growth);
        floor += stiffness * kRoundOffGrowth * (g.char_length[a] + g.char_length[c]);
        ++count;
    }
    return count ? std::max(sum, floor) / count : 0.0;
}

double equilibrium_ratio(const dem::World& world, double reference_force) {
    const measure::ForceBalance f = measure::force_balance(world);
    const double scale = std::max(f.mean_interaction, reference_force);
    return scale > 0.0 ? f.mean_unbalanced / scale : 0.0;
}

RelaxationResult relax(dem::World& world, const RelaxationSettings& settings,
                       std::optional<double> reference_force) {
    const double reference =
        std::max(reference_force ? *reference_force : thermal_reference_force(world),
                 settings.reference_force_floor);
    RelaxationResult r;
    const std::size_t cracks = world.cracks().size();
    while (r.steps < settings.max_steps) {
        const long n = std::min(settings.check_interval, settings.max_steps - r.steps);
        for (long i = 0; i < n; ++i)
            world.step();
        r.steps += n;
        r.ratio = equilibrium_ratio(world, reference);
        if (settings.stop_at_first_crack && world.cracks().size() > cracks) break;
        if (r.ratio < settings.tolerance) {
            r.converged = true;
            break;
        }
        if (settings.stop_requested && settings.stop_requested())
            break; // the run writes what it has and stops
    }
    return r;
}

} // namespace thermodem::coupling
