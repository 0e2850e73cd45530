// Template part of BroadPhase::rebuild (the pair parameter lookup is a callable).
#pragma once

#include "geometry/convex_closest_point.hpp"
#include "geometry/distance.hpp"

#include <algorithm>

namespace thermodem::dem {

/// Distance from point p to the core of grain g, and the start vertex of the closest edge.
inline std::pair<double, int> distance_to_core(const Grains& grains, int g, const Vec2& p) {
    double best = 1e300;
    int best_edge = grains.vertex_begin[g];
    for (int e = grains.vertex_begin[g]; e < grains.vertex_begin[g + 1]; ++e) {
        const auto d = geometry::point_segment(p, grains.world_vertex[e],
                                               grains.world_vertex[grains.next_vertex(g, e)]);
        if (d.distance < best) {
            best = d.distance;
            best_edge = e;
        }
    }
    return {best, best_edge};
}

template <class PairParams>
void BroadPhase::rebuild(const Grains& grains, const std::vector<Platen>& platens,
                         ContactList& contacts, PlatenContactList& platen_contacts,
                         PairParams pair_params) {
    struct Candidate {
        std::uint64_t key;
        int vertex_grain, edge_grain, vertex, edge;
    };
    std::vector<Candidate> found;
    const auto add_vertices = [&](int vg, int eg) {
        const double reach = grains.radius[vg] + grains.radius[eg] + skin_;
        const int first = grains.vertex_begin[eg];
        for (int v = grains.vertex_begin[vg]; v < grains.vertex_begin[vg + 1]; ++v) {
            const Vec2& p = grains.world_vertex[v];
            const auto [dist, edge] = distance_to_core(grains, eg, p);
            // A vertex inside the core is a candidate at any depth, so that the guard sees it.
            if (dist < reach ||
                geometry::polygon_contains(&grains.world_vertex[first], grains.vertex_count(eg), p))
                found.push_back(
                    {(static_cast<std::uint64_t>(v) << 32) | static_cast<std::uint32_t>(eg), vg, eg,
                     v, edge});
        }
    };
    for (const auto& [i, j] : grain_pairs(grains)) {
        add_vertices(i, j);
        add_vertices(j, i);
    }
    std::sort(found.begin(), found.end(),
              [](const Candidate& a, const Candidate& b) { return a.key < b.key; });

    ContactList next;
    next.resize(static_cast<int>(found.size()));
    for (std::size_t c = 0; c < found.size(); ++c) {
        next.vertex_grain[c] = found[c].vertex_grain;
        next.edge_grain[c] = found[c].edge_grain;
        next.vertex[c] = found[c].vertex;
        next.edge[c] = found[c].edge;
        next.pair_params[c] = pair_params(found[c].vertex_grain, found[c].edge_grain);
    }
    merge_history(contacts, next);
    contacts = std::move(next);

    PlatenContactList next_platen;
    for (int g = 0; g < grains.size(); ++g)
        for (int v = grains.vertex_begin[g]; v < grains.vertex_begin[g + 1]; ++v)
            for (int p = 0; p < static_cast<int>(platens.size()); ++p)
                if (platens[p].distance(grains.world_vertex[v]) < grains.radius[g] + skin_) {
                    next_platen.grain.push_back(g);
                    next_platen.vertex.push_back(v);
                    next_platen.platen.push_back(p);
                }
    next_platen.resize(next_platen.size());
    merge_history(platen_contacts, next_platen);
    platen_contacts = std::move(next_platen);

    remember(grains, platens);
    ++rebuilds_;
}

} // namespace thermodem::dem
