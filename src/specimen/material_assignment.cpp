#include "specimen/material_assignment.hpp"

#include "common/random.hpp"

#include <numeric>

namespace thermodem::specimen {

std::vector<int> assign_by_fractions(const Specimen& spec,
                                     const std::vector<std::pair<int, double>>& fractions,
                                     std::uint64_t seed) {
    const int n = static_cast<int>(spec.grains.size());
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    SplitMix64 rng{seed};
    for (int i = n - 1; i > 0; --i)
        std::swap(order[i], order[rng.below(static_cast<std::uint64_t>(i) + 1)]);

    double total = 0.0;
    for (const GrainShape& g : spec.grains)
        total += g.area;
    std::vector<int> material(n, fractions.back().first);
    std::size_t m = 0;
    double target = fractions[0].second * total, filled = 0.0;
    for (int g : order) {
        while (m + 1 < fractions.size() && filled >= target) {
            ++m;
            target += fractions[m].second * total;
        }
        material[g] = fractions[m].first;
        filled += spec.grains[g].area;
    }
    return material;
}

std::vector<double> realised_fractions(const Specimen& spec, const std::vector<int>& material,
                                       int materials) {
    std::vector<double> area(materials, 0.0);
    double total = 0.0;
    for (std::size_t g = 0; g < spec.grains.size(); ++g) {
        area[material[g]] += spec.grains[g].area;
        total += spec.grains[g].area;
    }
    for (double& a : area)
        a /= total;
    return area;
}

} // namespace thermodem::specimen
