// The Z-order (Morton) numbering of a specimen's cells, shared by the 2D and 3D specimen
// builders: cells near each other in space get numbers near each other, so that the DEM step's
// reads of neighbouring grains (their vertices, faces, bonds) mostly hit the caches whatever
// the specimen's size.
#pragma once

#include "common/vec.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
#include <vector>

namespace thermodem::specimen {

/// The Morton key of p in the box [lo, hi]: each coordinate scaled to [0, 1] (clamped; 0 along
/// an axis of zero extent) and quantised to 21 bits, the bits interleaved from the most
/// significant with the last axis above the others (z, y, x in 3D; y, x in 2D).
template <int D> std::uint64_t morton_key(const Vec<D>& p, const Vec<D>& lo, const Vec<D>& hi) {
    static_assert(D == 2 || D == 3);
    constexpr int bits = 21;
    constexpr double top = (1 << bits) - 1;
    std::array<std::uint64_t, D> q{};
    for (int k = 0; k < D; ++k) {
        const double t = hi[k] > lo[k] ? (p[k] - lo[k]) / (hi[k] - lo[k]) : 0.0;
        q[k] = static_cast<std::uint64_t>(std::clamp(t, 0.0, 1.0) * top);
    }
    std::uint64_t key = 0;
    for (int b = bits - 1; b >= 0; --b)
        for (int k = D - 1; k >= 0; --k)
            key = (key << 1) | ((q[k] >> b) & 1u);
    return key;
}

/// The cells in the order of their centres' Morton keys in [lo, hi] (equal keys keep their
/// order): order[g] is the cell that becomes grain g.
template <int D>
std::vector<int> z_order(const std::vector<Vec<D>>& centres, const Vec<D>& lo, const Vec<D>& hi) {
    std::vector<std::uint64_t> key(centres.size());
    for (std::size_t c = 0; c < centres.size(); ++c)
        key[c] = morton_key<D>(centres[c], lo, hi);
    std::vector<int> order(centres.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[a] < key[b]; });
    return order;
}

/// Sorts bond seeds (with grain_a, grain_b) by their pair of grains, lower grain first (equal
/// pairs keep their order): with the grains in Z-order, the bond kernel and the gather then
/// visit neighbouring grains one after another.
template <class Bond> void sort_bonds_by_grains(std::vector<Bond>& bonds) {
    std::stable_sort(bonds.begin(), bonds.end(), [](const Bond& x, const Bond& y) {
        return std::minmax(x.grain_a, x.grain_b) < std::minmax(y.grain_a, y.grain_b);
    });
}

} // namespace thermodem::specimen
