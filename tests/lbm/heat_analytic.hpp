// Analytic solutions of the paper's heat-conduction benchmarks (independent of the solver).
#pragma once

#include <cmath>
#include <numbers>

namespace thermodem::testing {

/// Eq. 21: Θ(X, Fo) for a slab with T = T1 at X = 0, T2 at X = 1, initially T2;
/// the series is summed until its terms are below 1e-17.
inline double slab_fixed_temperature(double X, double Fo) {
    double sum = 0.0;
    for (int n = 1; n < 100000; ++n) {
        const double decay = std::exp(-std::pow(n * std::numbers::pi, 2) * Fo);
        if (decay / n < 1e-17) break;
        sum += std::sin(n * std::numbers::pi * X) / n * decay;
    }
    return 1.0 - X - 2.0 / std::numbers::pi * sum;
}

/// Eq. 25: semi-infinite solid, flux q (W/m²) into x = 0, initially 0.
inline double semi_infinite_flux(double x, double t, double q, double k, double kappa) {
    return 2.0 * q / k *
           (std::sqrt(kappa * t / std::numbers::pi) * std::exp(-x * x / (4.0 * kappa * t)) -
            0.5 * x * std::erfc(x / (2.0 * std::sqrt(kappa * t))));
}

/// Cooling of [0, L] with T = 0 at both ends from a uniform T = 1:
/// Θ = (4/π) Σ_{n odd} sin(nπx/L)/n exp(−(nπ)² Fo).
inline double slab_cooling(double X, double Fo) {
    double sum = 0.0;
    for (int n = 1; n < 100000; n += 2) {
        const double decay = std::exp(-std::pow(n * std::numbers::pi, 2) * Fo);
        if (decay / n < 1e-17) break;
        sum += std::sin(n * std::numbers::pi * X) / n * decay;
    }
    return 4.0 / std::numbers::pi * sum;
}

} // namespace thermodem::testing
