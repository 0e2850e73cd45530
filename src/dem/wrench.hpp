// What one interaction applies to one grain in one step: the unit the gather sums.
#pragma once

#include "dem/index_csr.hpp"
#include "dem/space.hpp"

namespace thermodem::dem {

template <class S> struct WrenchIn {
    typename S::Vector force = S::Vector::Zero();   ///< force on the grain (N)
    typename S::Angular torque = S::zero_angular(); ///< torque about its mass centre (N m)
};
using Wrench = WrenchIn<Space2>;
using Wrench3 = WrenchIn<Space3>;

/// `sum` plus the wrenches that the gather list assigns to grain g, added in list order. The
/// sum is a local value (not a reference that could alias `wrench`), so that it stays in
/// registers through the loop.
template <class S>
WrenchIn<S> plus_listed_wrenches(WrenchIn<S> sum, const IndexCsr& list, int g,
                                 const WrenchIn<S>* wrench) {
    for (int e = list.begin[g]; e < list.begin[g + 1]; ++e) {
        const WrenchIn<S>& w = wrench[list.index[e]];
        sum.force += w.force;
        sum.torque += w.torque;
    }
    return sum;
}

} // namespace thermodem::dem
