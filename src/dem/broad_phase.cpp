#include "dem/broad_phase.hpp"
#include "common/state_io.hpp"
#include "dem/index_csr.hpp"

#include <cmath>
#include <limits>

namespace thermodem::dem {

void ContactList::resize(int n) {
    for (auto* v : {&vertex_grain, &edge_grain, &vertex, &edge, &pair_params})
        v->resize(n);
    spring.assign(n, Vec2::Zero());
    apart_until.assign(n, -std::numeric_limits<double>::infinity());
    touching.assign(n, 0);
    point.assign(n, Vec2::Zero());
    wrench.assign(2 * static_cast<std::size_t>(n), Wrench{});
}

void PlatenContactList::resize(int n) {
    grain.resize(n);
    vertex.resize(n);
    platen.resize(n);
    spring.assign(n, Vec2::Zero());
    touching.assign(n, 0);
    force.assign(n, Vec2::Zero());
    point.assign(n, Vec2::Zero());
    torque.assign(n, 0.0);
}

namespace {

/// Copies the spring (and touching flag) of every pair of `old_list` whose key is also in
/// `new_list` (both sorted by key).
template <class List> void merge_springs(const List& old_list, List& new_list) {
    int o = 0;
    for (int n = 0; n < new_list.size(); ++n) {
        const std::uint64_t key = new_list.key(n);
        while (o < old_list.size() && old_list.key(o) < key)
            ++o;
        if (o < old_list.size() && old_list.key(o) == key) {
            new_list.spring[n] = old_list.spring[o];
            new_list.touching[n] = old_list.touching[o];
        }
    }
}

} // namespace

void merge_history(const ContactList& old_list, ContactList& new_list) {
    merge_springs(old_list, new_list);
}
void merge_history(const PlatenContactList& old_list, PlatenContactList& new_list) {
    merge_springs(old_list, new_list);
}

bool BroadPhase::needs_rebuild(const Grains& grains, const std::vector<Platen>& platens) const {
    if (static_cast<int>(ref_position_.size()) != grains.size()) return true;
    double grain_max = 0.0; // a maximum: the same at any thread count
    const int n = grains.size();
#pragma omp parallel for schedule(static) reduction(max : grain_max)
    for (int g = 0; g < n; ++g) {
        const double moved =
            (grains.position[g] - ref_position_[g]).norm() +
            std::abs(grains.orientation[g] - ref_angle_[g]) * grains.bound_radius[g] +
            std::abs(grains.radius[g] - ref_radius_[g]) +
            std::abs(grains.bound_radius[g] - ref_bound_radius_[g]);
        grain_max = std::max(grain_max, moved);
    }
    double platen_max = 0.0;
    for (std::size_t p = 0; p < platens.size(); ++p)
        platen_max = std::max(platen_max, (platens[p].point - ref_platen_[p]).norm());
    return 2.0 * grain_max >= skin_ || grain_max + platen_max >= skin_;
}

void BroadPhase::remember(const Grains& grains, const std::vector<Platen>& platens) {
    ref_position_ = grains.position;
    ref_angle_ = grains.orientation;
    ref_radius_ = grains.radius;
    ref_bound_radius_ = grains.bound_radius;
    ref_platen_.clear();
    for (const Platen& p : platens)
        ref_platen_.push_back(p.point);
}

std::vector<std::pair<int, int>> BroadPhase::grain_pairs(const Grains& grains) const {
    const int n = grains.size();
    std::vector<std::pair<int, int>> pairs;
    if (n == 0) return pairs;
    std::vector<double> reach(n);
    double max_reach = 0.0;
    Vec2 lo = grains.position[0], hi = grains.position[0];
    for (int g = 0; g < n; ++g) {
        reach[g] = grains.bound_radius[g] + grains.radius[g];
        max_reach = std::max(max_reach, reach[g]);
        lo = lo.cwiseMin(grains.position[g]);
        hi = hi.cwiseMax(grains.position[g]);
    }
    double cell = 2.0 * max_reach + skin_;
    const Vec2 extent = hi - lo;
    // Keep the grid no larger than a few cells per grain, even for a scattered specimen.
    while ((std::floor(extent.x() / cell) + 1) * (std::floor(extent.y() / cell) + 1) > 4.0 * n + 16)
        cell *= 2.0;
    const int nx = static_cast<int>(extent.x() / cell) + 1;
    const int ny = static_cast<int>(extent.y() / cell) + 1;
    const auto cell_xy = [&](int g) {
        const Vec2 q = (grains.position[g] - lo) / cell;
        return std::pair{std::min(nx - 1, static_cast<int>(q.x())),
                         std::min(ny - 1, static_cast<int>(q.y()))};
    };
    std::vector<int> cell_of(n);
    for (int g = 0; g < n; ++g) {
        const auto [cx, cy] = cell_xy(g);
        cell_of[g] = cy * nx + cx;
    }
    IndexCsr grains_in_cell; // per cell, its grains in index order
    grains_in_cell.build(nx * ny, [&](auto&& put) {
        for (int g = 0; g < n; ++g)
            put(cell_of[g], g);
    });
    const std::vector<int>& start = grains_in_cell.begin;
    const std::vector<int>& sorted = grains_in_cell.index;

    for (int i = 0; i < n; ++i) {
        const auto [cx, cy] = cell_xy(i);
        for (int y = std::max(0, cy - 1); y <= std::min(ny - 1, cy + 1); ++y)
            for (int x = std::max(0, cx - 1); x <= std::min(nx - 1, cx + 1); ++x) {
                const int c = y * nx + x;
                for (int k = start[c]; k < start[c + 1]; ++k) {
                    const int j = sorted[k];
                    if (j <= i) continue;
                    const double limit = reach[i] + reach[j] + skin_;
                    if ((grains.position[i] - grains.position[j]).squaredNorm() < limit * limit)
                        pairs.emplace_back(i, j);
                }
            }
    }
    return pairs;
}

} // namespace thermodem::dem

namespace thermodem::dem {

void BroadPhase::save(StateSink& sink) const {
    sink.put("broad_phase/ref_position", flatten(ref_position_));
    sink.put("broad_phase/ref_angle", ref_angle_);
    sink.put("broad_phase/ref_radius", ref_radius_);
    sink.put("broad_phase/ref_bound_radius", ref_bound_radius_);
    sink.put("broad_phase/ref_platen", flatten(ref_platen_));
    sink.put("broad_phase/rebuilds", std::vector<std::int64_t>{rebuilds_});
}

void BroadPhase::restore(StateSource& source) {
    ref_position_ = unflatten(source.doubles("broad_phase/ref_position"));
    ref_angle_ = source.doubles("broad_phase/ref_angle");
    ref_radius_ = source.doubles("broad_phase/ref_radius");
    ref_bound_radius_ = source.doubles("broad_phase/ref_bound_radius");
    ref_platen_ = unflatten(source.doubles("broad_phase/ref_platen"));
    rebuilds_ = static_cast<int>(source.integers("broad_phase/rebuilds", 1)[0]);
}

} // namespace thermodem::dem
