#include "measure/crack_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>

namespace thermodem::measure {

namespace {

/// Union–find over crack indices; the root of a set is its smallest index.
class DisjointSets {
  public:
    explicit DisjointSets(int n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
    int find(int i) {
        while (parent_[i] != i)
            i = parent_[i] = parent_[parent_[i]];
        return i;
    }
    void join(int a, int b) {
        a = find(a), b = find(b);
        if (a != b) parent_[std::max(a, b)] = std::min(a, b);
    }

  private:
    std::vector<int> parent_;
};

std::int64_t cell_key(std::int64_t i, std::int64_t j) {
    return (i << 32) ^ (j & 0xffffffff);
}

} // namespace

std::vector<std::vector<int>> cluster_cracks(const std::vector<dem::Crack>& cracks,
                                             double link_distance) {
    const int n = static_cast<int>(cracks.size());
    DisjointSets sets(n);
    // Cracks bucketed on a grid of cell size = link distance: partners lie in the 3x3 cells.
    std::unordered_map<std::int64_t, std::vector<int>> buckets;
    const auto cell = [&](const Vec2& p) {
        return std::pair<std::int64_t, std::int64_t>(
            static_cast<std::int64_t>(std::floor(p.x() / link_distance)),
            static_cast<std::int64_t>(std::floor(p.y() / link_distance)));
    };
    for (int k = 0; k < n; ++k) {
        const auto [ci, cj] = cell(cracks[k].position);
        for (std::int64_t di = -1; di <= 1; ++di)
            for (std::int64_t dj = -1; dj <= 1; ++dj) {
                const auto it = buckets.find(cell_key(ci + di, cj + dj));
                if (it == buckets.end()) continue;
                for (int other : it->second)
                    if ((cracks[other].position - cracks[k].position).norm() <= link_distance)
                        sets.join(k, other);
            }
        buckets[cell_key(ci, cj)].push_back(k);
    }
    std::vector<std::vector<int>> clusters;
    std::vector<int> cluster_of_root(n, -1);
    for (int k = 0; k < n; ++k) { // ascending k: clusters ordered by first crack
        const int root = sets.find(k);
        if (cluster_of_root[root] < 0) {
            cluster_of_root[root] = static_cast<int>(clusters.size());
            clusters.emplace_back();
        }
        clusters[cluster_of_root[root]].push_back(k);
    }
    return clusters;
}

double cluster_span(const std::vector<dem::Crack>& cracks, const std::vector<int>& cluster) {
    double span = 0.0;
    for (std::size_t a = 0; a < cluster.size(); ++a)
        for (std::size_t b = a + 1; b < cluster.size(); ++b)
            span =
                std::max(span, (cracks[cluster[a]].position - cracks[cluster[b]].position).norm());
    return span;
}

double BoreholeGeometry::edge_fraction(const Vec2& p) const {
    const Vec2 d = p - centre;
    return std::max(std::abs(d.x()) / half_width.x(), std::abs(d.y()) / half_width.y());
}

std::vector<MacroCrack> macro_cracks(const std::vector<dem::Crack>& cracks,
                                     const BoreholeGeometry& geometry) {
    const double half = std::min(geometry.half_width.x(), geometry.half_width.y());
    const double min_span = 0.2 * half;
    const double edge_reach = 1.0 - 2.0 * geometry.grain_size / half;
    std::vector<MacroCrack> result;
    for (std::vector<int>& cluster : cluster_cracks(cracks, 2.0 * geometry.grain_size)) {
        const double span = cluster_span(cracks, cluster);
        if (span < min_span) continue;
        MacroCrack m;
        const dem::Crack& first = cracks[cluster.front()];
        m.initiation = first.position;
        m.initiation_edge_fraction = geometry.edge_fraction(first.position);
        m.initiation_borehole_temperature = first.borehole_temperature;
        m.span = span;
        m.nearest_borehole_gap = 1e300;
        m.largest_edge_fraction = 0.0;
        double later_fraction = 0.0;
        const std::size_t half_index = cluster.size() / 2;
        for (std::size_t i = 0; i < cluster.size(); ++i) {
            const Vec2& p = cracks[cluster[i]].position;
            m.nearest_borehole_gap =
                std::min(m.nearest_borehole_gap, (p - geometry.centre).norm() - geometry.radius);
            m.largest_edge_fraction = std::max(m.largest_edge_fraction, geometry.edge_fraction(p));
            if (i >= half_index)
                later_fraction += geometry.edge_fraction(p) / (cluster.size() - half_index);
        }
        m.reaches_borehole = m.nearest_borehole_gap <= 2.0 * geometry.grain_size;
        m.reaches_outer_edge = m.largest_edge_fraction >= edge_reach;
        m.direction = later_fraction < m.initiation_edge_fraction ? "inward" : "outward";
        m.cracks = std::move(cluster);
        result.push_back(std::move(m));
    }
    return result;
}

std::optional<double> critical_borehole_temperature(const CrackHistory& h, int bonds,
                                                    double critical_rate, double window,
                                                    double tolerance) {
    const double threshold = critical_rate * bonds; // broken bonds per °C
    const std::size_t n = std::min({h.time.size(), h.temperature.size(), h.cracks.size()});
    for (std::size_t k = 1; k < n; ++k) {
        if (h.cracks[k] == h.cracks[k - 1]) continue;
        std::size_t j = k - 1; // the window's start: at least a base increment back
        while (j > 0 && h.time[j] > h.time[k] - window + tolerance)
            --j;
        const double rise = h.temperature[k] - h.temperature[j];
        if (rise > 0.0 && (h.cracks[k] - h.cracks[j]) / rise >= threshold) return h.temperature[k];
    }
    return std::nullopt;
}

} // namespace thermodem::measure
