// Candidate feature pairs kept between broad-phase rebuilds, as flat arrays. A pair is a core
// vertex of one grain against the core of another grain: each step the vertex interacts with
// the closest core edge of the other grain (a tie at a corner counts once, so the force is a
// continuous function of the configuration). A pair is "touching" when that distance is below
// r_i + r_j; its tangential spring is kept per pair and carried across rebuilds by merging on
// the sorted pair key (vertex, other grain).
#pragma once

#include "common/vec.hpp"
#include "dem/wrench.hpp"

#include <cstdint>
#include <vector>

namespace thermodem::dem {

/// Core vertex `vertex` of grain `vertex_grain` against the core of grain `edge_grain`.
struct ContactList {
    std::vector<int> vertex_grain;
    std::vector<int> edge_grain;
    std::vector<int> vertex;      ///< global vertex index
    std::vector<int> edge;        ///< closest edge of edge_grain this step (global start vertex)
    std::vector<int> pair_params; ///< index into the contact parameter table
    std::vector<Vec2> spring;     ///< tangential spring displacement ξ (m), history
    /// The pair cannot touch while travel_i + travel_j + r_i + r_j stays below this (m): set
    /// when it was found apart, to the travels then plus the distance; −∞ (never skipped)
    /// after a rebuild. The contact kernel skips the pair meanwhile: evaluating it would give
    /// no force either, but would move `edge` on, so checkpoints keep this too.
    std::vector<double> apart_until;

    // per-step results (zero when not touching)
    std::vector<std::uint8_t> touching;
    std::vector<Vec2> point;    ///< contact point (m)
    std::vector<Wrench> wrench; ///< two per pair: [2c] on the vertex grain, [2c+1] on the
                                ///< edge grain (what the gather sums)

    int size() const { return static_cast<int>(vertex.size()); }
    /// Force of pair c on its vertex grain (N); the edge grain gets its negative.
    Vec2 force(int c) const { return wrench[2 * static_cast<std::size_t>(c)].force; }
    std::uint64_t key(int c) const {
        return (static_cast<std::uint64_t>(vertex[c]) << 32) |
               static_cast<std::uint32_t>(edge_grain[c]);
    }
    void resize(int n);
};

/// Core vertex of a grain against a rigid platen.
struct PlatenContactList {
    std::vector<int> grain;
    std::vector<int> vertex;
    std::vector<int> platen;
    std::vector<Vec2> spring;

    std::vector<std::uint8_t> touching;
    std::vector<Vec2> force; ///< force on the grain (N); the platen gets -force
    std::vector<Vec2> point;
    std::vector<double> torque;

    int size() const { return static_cast<int>(vertex.size()); }
    std::uint64_t key(int c) const {
        return (static_cast<std::uint64_t>(vertex[c]) << 32) |
               static_cast<std::uint32_t>(platen[c]);
    }
    void resize(int n);
};

} // namespace thermodem::dem
