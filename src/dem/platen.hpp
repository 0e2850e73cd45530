// A rigid, flat platen (half-plane) that moves at a set velocity and contacts grain vertices.
#pragma once

#include "common/vec.hpp"
#include "dem/laws/law_parameters.hpp"

#include <optional>
#include <string>

namespace thermodem::dem {

/// What a [[platen]] says about its surface; the contact law makes its parameters from it and
/// the grain material (its `platen` function).
struct PlatenSurface {
    std::optional<double> normal_stiffness;     ///< (N/m); absent: the material's
    std::optional<double> tangential_stiffness; ///< (N/m); absent: the material's
    double friction = 0.0;                      ///< μ of the platen surface
};

struct Platen {
    std::string name;
    Vec2 normal{0, -1};  ///< unit normal from the platen surface into the specimen
    Vec2 point{0, 0};    ///< a point of the platen surface (m); moves with `velocity`
    Vec2 velocity{0, 0}; ///< (m/s)
    PlatenSurface surface;
    LawParameters contact;      ///< the contact law's Params against it (set by World::add_platen)
    double loaded_length = 0.0; ///< specimen length the platen loads (m), for its stress
    Vec2 start_point{0, 0};
    Vec2 reaction{0, 0}; ///< force exerted by the grains on the platen this step (N)

    /// Signed distance of point p from the platen surface, positive on the specimen side.
    double distance(const Vec2& p) const { return (p - point).dot(normal); }
};

} // namespace thermodem::dem
