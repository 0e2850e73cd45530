#include "dem/broad_phase3.hpp"

#include "dem/index_csr.hpp"

#include "common/errors.hpp"

#include <fmt/format.h>

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace thermodem::dem {

void BroadPhase3::save(StateSink& sink) const {
    sink.put("broad_phase3/skin", std::vector<double>{skin_});
    sink.put("broad_phase3/counters", std::vector<std::int64_t>{rebuilds_, built_ ? 1 : 0});
}

void BroadPhase3::restore(StateSource& source) {
    const std::vector<double> skin = source.doubles("broad_phase3/skin", 1);
    const std::vector<std::int64_t> counters = source.integers("broad_phase3/counters", 2);
    if (skin.size() != 1 || counters.size() != 2 || !(skin[0] > 0.0) || !std::isfinite(skin[0]))
        throw InputError("3D broad phase: the saved state has no valid skin and counters");
    skin_ = skin[0];
    rebuilds_ = static_cast<int>(counters[0]);
    built_ = counters[1] != 0;
}

bool BroadPhase3::needs_rebuild(const Grains3& grains) const {
    if (!built_) return true;
    const int n = grains.size();
    const double limit = 0.5 * skin_;
    bool moved = false;
#pragma omp parallel for schedule(static) reduction(|| : moved)
    for (int g = 0; g < n; ++g)
        moved = moved || grains.travel[g] > limit;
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
    while (((extent / side).array().floor() + 1.0).prod() > 8.0 * n + 8.0)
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

void BroadPhase3::rebuild(Grains3& grains, int material_count,
                          const std::function<bool(int, int)>& listed_later,
                          ContactCandidates3& candidates) {
    const int n = grains.size();
    ++rebuilds_;
    built_ = true;
    std::fill(grains.travel.begin(), grains.travel.end(), 0.0);
    candidates.grain_a.clear();
    candidates.grain_b.clear();
    candidates.pair_params.clear();
    if (n == 0) return;
    for (int g = 0; g < n; ++g)
        if (!grains.position[g].allFinite())
            throw RunError(fmt::format("3D broad phase: grain {} has a non-finite position "
                                       "(the time step is too long for its contacts or bonds?)",
                                       g));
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
    list_features(grains, listed_later, candidates);
    candidates.wrench.assign(2 * candidates.grain_a.size(), Wrench3{});
}

// The candidate features of every pair, in contiguous chunks per thread joined in order (the
// same lists at any thread count); pairs without any are dropped; those listed later are kept
// with an empty range when they have some.
void BroadPhase3::list_features(const Grains3& grains,
                                const std::function<bool(int, int)>& listed_later,
                                ContactCandidates3& candidates) const {
    struct Chunk {
        FeatureCandidates3 features;
        std::vector<int> kept;
        std::vector<CandidateRange> range;
    };
    std::vector<Chunk> chunks(omp_get_max_threads());
    const long n = candidates.size();
#pragma omp parallel
    {
        const long t = omp_get_thread_num(), threads = omp_get_num_threads();
        Chunk& chunk = chunks[static_cast<std::size_t>(t)];
        for (long c = n * t / threads; c < n * (t + 1) / threads; ++c) {
            FeatureCandidates3& f = chunk.features;
            const CandidateRange before{static_cast<int>(f.queries.size()), 0,
                                        static_cast<int>(f.edge_pairs.size()), 0};
            const CoreView3 a = grains.core(candidates.grain_a[c]);
            const CoreView3 b = grains.core(candidates.grain_b[c]);
            if (listed_later(candidates.grain_a[c], candidates.grain_b[c])) {
                if (!has_candidate_features(a, b, skin_)) continue;
                chunk.kept.push_back(static_cast<int>(c));
                chunk.range.push_back(
                    {before.query_begin, before.query_begin, before.edge_begin, before.edge_begin});
                continue;
            }
            candidate_features(a, b, skin_, f);
            const CandidateRange range{before.query_begin, static_cast<int>(f.queries.size()),
                                       before.edge_begin, static_cast<int>(f.edge_pairs.size())};
            if (range.query_end == range.query_begin && range.edge_end == range.edge_begin)
                continue;
            chunk.kept.push_back(static_cast<int>(c));
            chunk.range.push_back(range);
        }
    }
    ContactCandidates3 kept;
    FeatureCandidates3& all = kept.features;
    for (const Chunk& chunk : chunks) {
        const int queries = static_cast<int>(all.queries.size());
        const int ids = static_cast<int>(all.ids.size());
        const int edges = static_cast<int>(all.edge_pairs.size());
        const FeatureCandidates3& part = chunk.features;
        for (FeatureCandidates3::Query q : part.queries) {
            q.begin += ids;
            all.queries.push_back(q);
        }
        all.query_distance.insert(all.query_distance.end(), part.query_distance.begin(),
                                  part.query_distance.end());
        all.ids.insert(all.ids.end(), part.ids.begin(), part.ids.end());
        all.edge_pairs.insert(all.edge_pairs.end(), part.edge_pairs.begin(), part.edge_pairs.end());
        all.edge_pair_distance.insert(all.edge_pair_distance.end(), part.edge_pair_distance.begin(),
                                      part.edge_pair_distance.end());
        for (std::size_t k = 0; k < chunk.kept.size(); ++k) {
            const int c = chunk.kept[k];
            const CandidateRange& r = chunk.range[k];
            kept.grain_a.push_back(candidates.grain_a[c]);
            kept.grain_b.push_back(candidates.grain_b[c]);
            kept.pair_params.push_back(candidates.pair_params[c]);
            kept.range.push_back({r.query_begin + queries, r.query_end + queries,
                                  r.edge_begin + edges, r.edge_end + edges});
        }
    }
    candidates = std::move(kept);
}

} // namespace thermodem::dem
