// Which material each grain is made of: one material for all, random draws by volume
// fraction with an explicit seed (mineral heterogeneity, e.g. granite's quartz, feldspar and
// mica), then group overrides (a physical group of the mesh, a box, ...).
#pragma once

#include "specimen/specimen_builder.hpp"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace thermodem::specimen {

/// Shuffles the grains with a seeded generator (the same seed gives the same specimen on
/// every platform: SplitMix64 and Fisher–Yates, no library distribution) and walks the
/// shuffled list, giving each material grains until its share of the total grain area first
/// reaches its target fraction. `fractions` are (material index, fraction) summing to 1.
/// The realised fractions differ from the targets by at most one grain's area.
std::vector<int> assign_by_fractions(const Specimen& spec,
                                     const std::vector<std::pair<int, double>>& fractions,
                                     std::uint64_t seed);

/// Area fraction of each material index in [0, materials).
std::vector<double> realised_fractions(const Specimen& spec, const std::vector<int>& material,
                                       int materials);

} // namespace thermodem::specimen
