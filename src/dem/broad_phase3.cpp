#include "dem/broad_phase3.hpp"

#include "dem/index_csr.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace thermodem::dem {

bool BroadPhase3::needs_rebuild(const Grains3& grains) const {
    const int n = grains.size();
    if (static_cast<int>(ref_position_.size()) != n) return true;
    const double limit2 = 0.25 * skin_ * skin_;
    bool moved = false;
#pragma omp parallel for schedule(static) reduction(|| : moved)
    for (int g = 0; g < n; ++g)
        moved = moved || (grains.position[g] - ref_position_[g]).squaredNorm() > limit2;
    return moved;
}

namespace {

/// A cell grid of side h over the mass centres, its cells in x-fastest order.
struct CellGrid3 {
    Vec3 origin;
    double inverse_side;
    std::array<int, 3> dims;
    IndexCsr cells;

    std::array<int, 3> cell_of(const Vec3& x) const {
        std::array<int, 3> c;
        for (int d = 0; d < 3; ++d)
            c[d] = std::clamp(static_cast<int>((x[d] - origin[d]) * inverse_side), 0, dims[d] - 1);
        return c;
    }
    int index(int i, int j, int k) const { return i + dims[0] * (j + dims[1] * k); }
};

CellGrid3 cell_grid(const Grains3& grains, double side) {
    const int n = grains.size();
    Vec3 lo = grains.position[0], hi = grains.position[0];
    for (const Vec3& x : grains.position) {
        lo = lo.cwiseMin(x);
        hi = hi.cwiseMax(x);
    }
    // A sparse specimen (a few grains far apart) must not make a grid of more cells than
    // about 8 per grain: the side grows until it does not.
    const Vec3 extent = hi - lo;
    while ((extent / side).array().floor().prod() > 8.0 * n + 8.0)
        side *= 2.0;
    CellGrid3 grid;
    grid.origin = lo;
    grid.inverse_side = 1.0 / side;
    for (int d = 0; d < 3; ++d)
        grid.dims[d] = std::max(1, static_cast<int>(extent[d] / side) + 1);
    grid.cells.build(grid.dims[0] * grid.dims[1] * grid.dims[2], [&](auto&& put) {
        for (int g = 0; g < n; ++g) {
            const auto c = grid.cell_of(grains.position[g]);
            put(grid.index(c[0], c[1], c[2]), g);
        }
    });
    return grid;
}

} // namespace

void BroadPhase3::rebuild(const Grains3& grains, int material_count,
                          ContactCandidates3& candidates) {
    const int n = grains.size();
    ++rebuilds_;
    ref_position_ = grains.position;
    candidates.grain_a.clear();
    candidates.grain_b.clear();
    candidates.pair_params.clear();
    if (n == 0) return;
    double largest = 0.0;
    for (double r : grains.bound_radius)
        largest = std::max(largest, r);
    const CellGrid3 grid = cell_grid(grains, 2.0 * largest + skin_);

    // Per thread, the pairs of a contiguous range of grains a, each a's partners sorted: joined
    // in thread order the list is sorted by (a, b) whatever the thread count.
    std::vector<std::vector<std::array<int, 2>>> found(omp_get_max_threads());
#pragma omp parallel
    {
        const long t = omp_get_thread_num(), threads = omp_get_num_threads();
        std::vector<std::array<int, 2>>& out = found[static_cast<std::size_t>(t)];
        out.clear();
        std::vector<int> partners;
        for (int a = static_cast<int>(n * t / threads); a < n * (t + 1) / threads; ++a) {
            partners.clear();
            const auto c = grid.cell_of(grains.position[a]);
            for (int k = std::max(0, c[2] - 1); k <= std::min(grid.dims[2] - 1, c[2] + 1); ++k)
                for (int j = std::max(0, c[1] - 1); j <= std::min(grid.dims[1] - 1, c[1] + 1); ++j)
                    for (int i = std::max(0, c[0] - 1); i <= std::min(grid.dims[0] - 1, c[0] + 1);
                         ++i) {
                        const int cell = grid.index(i, j, k);
                        for (int e = grid.cells.begin[cell]; e < grid.cells.begin[cell + 1]; ++e) {
                            const int b = grid.cells.index[e];
                            if (b <= a) continue;
                            const double reach =
                                grains.bound_radius[a] + grains.bound_radius[b] + skin_;
                            if ((grains.position[a] - grains.position[b]).squaredNorm() <
                                reach * reach)
                                partners.push_back(b);
                        }
                    }
            std::sort(partners.begin(), partners.end());
            for (int b : partners)
                out.push_back({a, b});
        }
    }
    for (const auto& list : found)
        for (const auto& [a, b] : list) {
            candidates.grain_a.push_back(a);
            candidates.grain_b.push_back(b);
            candidates.pair_params.push_back(grains.material[a] * material_count +
                                             grains.material[b]);
        }
    candidates.wrench.assign(2 * candidates.grain_a.size(), Wrench3{});
}

} // namespace thermodem::dem
