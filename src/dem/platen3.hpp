// A rigid, flat 3D platen (half-space) that moves at a set velocity and contacts the core
// vertices of sphero-polyhedra: the 3D form of dem/platen.hpp.
#pragma once

#include "common/vec.hpp"
#include "dem/laws/law_parameters.hpp"
#include "dem/platen.hpp"

#include <string>

namespace thermodem::dem {

struct Platen3 {
    std::string name;
    Vec3 normal{0, 0, -1};  ///< unit normal from the platen surface into the specimen
    Vec3 point{0, 0, 0};    ///< a point of the platen surface (m); moves with `velocity`
    Vec3 velocity{0, 0, 0}; ///< (m/s)
    PlatenSurface surface;
    LawParameters contact;    ///< the contact law's Params against it (set by World3::add_platen)
    double loaded_area = 0.0; ///< specimen cross-section the platen loads (m²), for its stress
    Vec3 start_point{0, 0, 0};
    Vec3 reaction{0, 0, 0}; ///< force exerted by the grains on the platen this step (N)

    /// Signed distance of point p from the platen surface, positive on the specimen side.
    double distance(const Vec3& p) const { return (p - point).dot(normal); }
};

} // namespace thermodem::dem
