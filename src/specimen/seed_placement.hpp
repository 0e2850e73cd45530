// Seed placement of the Voronoi specimens in 2D (voronoi.cpp) and 3D (voronoi3d.cpp), one
// template over the dimension: random sequential addition of seeds with a seeded SplitMix64,
// the hash grid of points it (and the 2D node welding) searches, and the Z-order (Morton)
// numbering of seeds. Internal to src/specimen, header-only.
#pragma once

#include "common/errors.hpp"
#include "common/random.hpp"
#include "common/vec.hpp"
#include "specimen/voronoi.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>
#include <string>
#include <unordered_map>
#include <vector>

namespace thermodem::specimen::detail {

/// Points hashed into square (cubic) buckets of side `cell`, so that those within `cell` of a
/// query point lie in its bucket or the 3^D − 1 around it.
template <int D> class PointBuckets {
    static_assert(D == 2 || D == 3);

  public:
    PointBuckets(const Vec<D>& origin, double cell) : origin_(origin), cell_(cell) {}

    /// The first stored index, in bucket then insertion order (the buckets with the first
    /// axis slowest), for which `near(index)` holds among the buckets around p; -1 when none
    /// does.
    template <class Near> int find(const Vec<D>& p, Near near) const {
        const Cell c = cell_of(p);
        for (int n = 0; n < kAround; ++n) {
            Cell q;
            for (int k = D - 1, rest = n; k >= 0; --k, rest /= 3)
                q[k] = c[k] + rest % 3 - 1;
            const auto it = buckets_.find(key(q));
            if (it == buckets_.end()) continue;
            for (int index : it->second)
                if (near(index)) return index;
        }
        return -1;
    }

    void insert(const Vec<D>& p, int index) { buckets_[key(cell_of(p))].push_back(index); }

  private:
    using Cell = std::array<std::int64_t, D>;
    static constexpr int kAround = D == 2 ? 9 : 27; // 3^D buckets

    Cell cell_of(const Vec<D>& p) const {
        Cell c;
        for (int k = 0; k < D; ++k)
            c[k] = static_cast<std::int64_t>(std::floor((p[k] - origin_[k]) / cell_));
        return c;
    }
    static std::int64_t key(const Cell& c) {
        std::int64_t key = c[0];
        for (int k = 1; k < D; ++k)
            key = key * 2000003 + c[k];
        return key;
    }

    Vec<D> origin_;
    double cell_;
    std::unordered_map<std::int64_t, std::vector<int>> buckets_;
};

/// A uniform point of the box [lo, hi]: one number of the generator per axis.
template <int D> Vec<D> uniform_point(SplitMix64& rng, const Vec<D>& lo, const Vec<D>& hi) {
    if constexpr (D == 2) {
        // y is drawn before x: the order GCC gave the 2D specimens' original expression
        // Vec2(lo.x() + u() …, lo.y() + u() …), whose argument order C++ leaves unspecified
        // (clang drew x first, so its builds made other specimens from the same seed).
        const double y = lo.y() + rng.uniform() * (hi.y() - lo.y());
        const double x = lo.x() + rng.uniform() * (hi.x() - lo.x());
        return Vec2(x, y);
    } else {
        Vec<D> p;
        for (int k = 0; k < D; ++k)
            p[k] = lo[k] + rng.uniform() * (hi[k] - lo[k]);
        return p;
    }
}

/// Seeds by random sequential addition: uniform candidates in the box [lo, hi] (with s.seed),
/// each with a weight w in [1 − spread, 1 + spread], kept when they are at least
/// spacing × (w_i + w_j)/2 from every kept seed and `too_near_wall(p, margin)` is false for
/// margin = spacing × w/2 (the candidate lies at least that deep inside the domain). At most
/// 2000 candidates per seed; InputError naming `name` when fewer than `count` seeds fit.
template <int D, class TooNearWall>
std::vector<Vec<D>> throw_seeds(const Vec<D>& lo, const Vec<D>& hi, double spacing, int count,
                                const VoronoiSettings& s, TooNearWall too_near_wall,
                                const std::string& name) {
    SplitMix64 rng{s.seed};
    std::vector<Vec<D>> seeds;
    std::vector<double> weight;
    PointBuckets<D> grid(lo, spacing * (1.0 + s.size_spread)); // the largest exclusion distance
    const long max_attempts = 2000L * count;
    for (long attempt = 0; attempt < max_attempts && static_cast<int>(seeds.size()) < count;
         ++attempt) {
        const Vec<D> p = uniform_point<D>(rng, lo, hi);
        const double w = 1.0 + s.size_spread * (2.0 * rng.uniform() - 1.0);
        if (too_near_wall(p, 0.5 * spacing * w)) continue;
        const auto too_close = [&](int j) {
            return (seeds[j] - p).norm() < 0.5 * spacing * (w + weight[j]);
        };
        if (grid.find(p, too_close) >= 0) continue;
        grid.insert(p, static_cast<int>(seeds.size()));
        seeds.push_back(p);
        weight.push_back(w);
    }
    if (static_cast<int>(seeds.size()) < count)
        throw InputError(fmt::format("{}: placed only {} of {} Voronoi seeds; lower size_spread "
                                     "or the grain size",
                                     name, seeds.size(), count));
    return seeds;
}

} // namespace thermodem::specimen::detail
