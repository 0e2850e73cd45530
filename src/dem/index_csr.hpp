// Compressed lists of integers per owner (CSR): owner g holds index[begin[g] .. begin[g+1]).
// Used for the gather lists (per grain, the interaction results it receives, in fill order)
// and the broad phase's cell grid (per cell, its grains).
#pragma once

#include <vector>

namespace thermodem::dem {

struct IndexCsr {
    std::vector<int> begin{0}; ///< size owners + 1
    std::vector<int> index;

    /// Rebuilds from `fill(put)`, which calls put(owner, value) for every entry; entries keep
    /// the order of the calls within each owner. `fill` runs twice (count, then place).
    template <class Fill> void build(int owners, Fill fill) {
        begin.assign(owners + 1, 0);
        fill([&](int owner, int) { ++begin[owner + 1]; });
        for (int g = 0; g < owners; ++g)
            begin[g + 1] += begin[g];
        index.assign(begin[owners], 0);
        std::vector<int> next(begin.begin(), begin.end() - 1);
        fill([&](int owner, int value) { index[next[owner]++] = value; });
    }
};

} // namespace thermodem::dem
