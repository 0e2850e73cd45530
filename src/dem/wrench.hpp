// What one interaction applies to one grain in one step: the unit the gather sums.
#pragma once

#include "dem/space.hpp"

namespace thermodem::dem {

template <class S> struct WrenchIn {
    typename S::Vector force = S::Vector::Zero();   ///< force on the grain (N)
    typename S::Angular torque = S::zero_angular(); ///< torque about its mass centre (N m)
};
using Wrench = WrenchIn<Space2>;
using Wrench3 = WrenchIn<Space3>;

} // namespace thermodem::dem
