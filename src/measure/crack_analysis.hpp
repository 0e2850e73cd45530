// What the crack record says about a heated-borehole specimen (paper §4.3, Figs. 14–15):
// where and at what borehole temperature cracking starts, which connected cracks are
// macro-cracks, where each began and which way it ran.
//
// Definitions (docs/validation.md, "Thermal gradient cracking"):
//   edge fraction   e(p) = max(|x − x_c| / h_x, |y − y_c| / h_y), h the specimen's half-widths:
//                   0 at the borehole centre, 1 on the outer sides ("outer fifth": e ≥ 0.8);
//   cluster         cracks joined when their face midpoints lie within a link distance
//                   (2 mean grain diameters: neighbouring faces along one crack path);
//   macro-crack     a cluster whose largest distance between two of its cracks is at least
//                   a fifth of the half-width; it starts at its first crack (the DEM order of
//                   breakage is the order of propagation within a relaxation);
//   critical borehole temperature
//                   the borehole temperature T_k at the end of the first increment k whose
//                   crack rate over the last base increment, (N_k − N_j) / (T_k − T_j) with
//                   j the latest increment at least a base increment (the window) before k,
//                   reaches `critical_rate` × the number of bonds per °C (default 1e-4: one
//                   bond in ten thousand per degree), i.e. where the broken-bond curve of
//                   Fig. 15 takes off. With equal increments j = k − 1; with adaptive ones
//                   (halved where bonds break) the window keeps the rate that of a base
//                   increment, so one early crack in a small part does not count as take-off.
#pragma once

#include "common/vec.hpp"
#include "dem/world.hpp"

#include <optional>
#include <string>
#include <vector>

namespace thermodem::measure {

/// Connected groups of cracks: each lists indices into `cracks` in ascending (breakage) order.
/// Clusters are ordered by their first crack.
std::vector<std::vector<int>> cluster_cracks(const std::vector<dem::Crack>& cracks,
                                             double link_distance);

/// Largest distance between two cracks of a cluster (m).
double cluster_span(const std::vector<dem::Crack>& cracks, const std::vector<int>& cluster);

struct BoreholeGeometry {
    Vec2 centre;
    double radius = 0; ///< borehole radius (m)
    Vec2 half_width;   ///< specimen half-widths h_x, h_y from the borehole centre (m)
    double grain_size; ///< mean equivalent grain diameter (m)
    double edge_fraction(const Vec2& p) const;
};

struct MacroCrack {
    std::vector<int> cracks; ///< indices into the crack record, in breakage order
    Vec2 initiation;         ///< position of its first crack (m)
    double initiation_edge_fraction;
    double initiation_borehole_temperature;
    double span;                  ///< largest distance between two of its cracks (m)
    double nearest_borehole_gap;  ///< smallest distance of a crack from the borehole wall (m)
    double largest_edge_fraction; ///< of its cracks
    bool reaches_borehole;        ///< a crack within two grain sizes of the borehole wall
    bool reaches_outer_edge;      ///< a crack with e ≥ 1 − 2 grain sizes / half-width
    /// "inward" when its later cracks lie nearer the borehole than its first (the mean e of
    /// the second half of its cracks below the first crack's e), else "outward".
    std::string direction;
};

std::vector<MacroCrack> macro_cracks(const std::vector<dem::Crack>& cracks,
                                     const BoreholeGeometry& geometry);

/// The record of a heated borehole run, after each increment k (k = 0: the initial state).
struct CrackHistory {
    std::vector<double> time;        ///< thermal time (s)
    std::vector<double> temperature; ///< borehole wall temperature (°C)
    std::vector<long> cracks;        ///< cumulative broken bonds
};

/// The critical borehole temperature of the definition above, the rate measured over
/// `window` (s, a base increment; a time within `tolerance` s of it counts as in it);
/// nothing when the rate never reaches the threshold.
std::optional<double> critical_borehole_temperature(const CrackHistory& history, int bonds,
                                                    double critical_rate, double window,
                                                    double tolerance);

} // namespace thermodem::measure
