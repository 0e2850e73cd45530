// Allowed range of a number read from input (scenario keys, a law's parameters).
#pragma once

#include <cmath>
#include <fmt/format.h>
#include <string>

namespace thermodem {

/// lo <= x (or lo < x when lo_open), x <= hi (or x < hi when hi_open); x finite.
struct Bounds {
    double lo = -1e308;
    double hi = 1e308;
    bool lo_open = false;
    bool hi_open = false;

    static Bounds positive() { return {0.0, 1e308, true, false}; }
    static Bounds non_negative() { return {0.0, 1e308, false, false}; }
    static Bounds fraction() { return {0.0, 1.0, false, true}; } ///< [0, 1)
    static Bounds any() { return {}; }

    /// "in [0, 1)", "> 0", ... for messages.
    std::string describe() const {
        const bool has_lo = lo > -1e308, has_hi = hi < 1e308;
        if (has_lo && has_hi)
            return fmt::format("in {}{:g}, {:g}{}", lo_open ? "(" : "[", lo, hi,
                               hi_open ? ")" : "]");
        if (has_lo) return fmt::format("{} {:g}", lo_open ? ">" : ">=", lo);
        if (has_hi) return fmt::format("{} {:g}", hi_open ? "<" : "<=", hi);
        return "a finite number";
    }
    bool contains(double x) const {
        if (!std::isfinite(x)) return false;
        if (lo_open ? !(x > lo) : !(x >= lo)) return false;
        if (hi_open ? !(x < hi) : !(x <= hi)) return false;
        return true;
    }
};

} // namespace thermodem
