// What one interaction applies to one grain in one step: the unit the gather sums.
#pragma once

#include "common/vec.hpp"

namespace thermodem::dem {

struct Wrench {
    Vec2 force = Vec2::Zero(); ///< force on the grain (N)
    double torque = 0.0;       ///< torque about the grain's mass centre (N m)
};

} // namespace thermodem::dem
