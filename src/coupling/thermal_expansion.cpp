#include "coupling/thermal_expansion.hpp"

#include "common/errors.hpp"

#include <fmt/format.h>

namespace thermodem::coupling {

std::vector<double> thermal_sweep_radii(const dem::Grains& grains,
                                        const std::vector<dem::Material>& materials,
                                        double reference_temperature) {
    const int n = grains.size();
    std::vector<double> radius(n);
    int collapsed = -1;
#pragma omp parallel for schedule(static) reduction(max : collapsed)
    for (int g = 0; g < n; ++g) {
        radius[g] = expanded_sweep_radius(
            grains.radius0[g], materials[grains.material[g]].thermal_expansion,
            grains.char_length[g], grains.temperature[g] - reference_temperature);
        if (!(radius[g] > 0.0)) collapsed = std::max(collapsed, g);
    }
    if (collapsed >= 0)
        throw RunError(fmt::format(
            "grain {} at {:.4g} °C: thermal contraction shrinks its sweep radius r0 = {:.4g} m to "
            "{:.4g} m <= 0; use a larger sweep radius or a smaller temperature drop",
            collapsed, grains.temperature[collapsed], grains.radius0[collapsed],
            radius[collapsed]));
    return radius;
}

void apply_thermal_expansion(dem::Grains& grains, const std::vector<dem::Material>& materials,
                             double reference_temperature) {
    grains.radius = thermal_sweep_radii(grains, materials, reference_temperature);
}

} // namespace thermodem::coupling
