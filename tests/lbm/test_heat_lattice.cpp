// Lattice Boltzmann heat conduction against analytic solutions and conservation laws.
#include "heat_analytic.hpp"
#include "lbm/heat_lattice.hpp"
#include "random_box.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <random>

using namespace thermodem;
using namespace thermodem::lbm;
using thermodem::testing::semi_infinite_flux;
using thermodem::testing::slab_cooling;
using thermodem::testing::slab_fixed_temperature;

namespace {

// Paper §3.3: k = 3.5 W/mK, ρ = 2600 kg/m³, c_p = 1015 J/kgK.
constexpr double k = 3.5, rho_cp = 2600.0 * 1015.0, kappa = k / rho_cp;

/// §3.3.1 slab (L = 8.4 m, H = 2.1 m) at spacing dx with τ = 1; returns max |Θ − Θ_exact|
/// along the mid-height row at each Fourier number.
std::vector<double> slab_errors(double dx, const std::vector<double>& fourier) {
    const double L = 8.4, H = 2.1;
    const int nx = static_cast<int>(std::lround(L / dx)),
              ny = static_cast<int>(std::lround(H / dx));
    const double dt = time_step_for_tau<D2Q5>(1.0, kappa, dx);
    HeatLattice<D2Q5> lat({nx, ny, 1}, dx, {0, 0, 0}, dt, 100.0);
    lat.set_uniform_material(kappa, rho_cp);
    lat.set_side(Side::left, lat.add_condition({BoundaryKind::fixed_temperature,
                                                TimeFunction::constant(400.0), "T1"}));
    lat.set_side(Side::right, lat.add_condition({BoundaryKind::fixed_temperature,
                                                 TimeFunction::constant(100.0), "T2"}));
    std::vector<double> errors;
    for (double fo : fourier) {
        const long target = std::lround(fo * L * L / kappa / dt);
        while (lat.steps() < target)
            lat.step();
        const double fo_now = lat.time() * kappa / (L * L);
        double err = 0.0;
        for (int i = 0; i < nx; ++i) {
            const int c = lat.cell(i, ny / 2);
            const double theta = (lat.temperature(c) - 100.0) / 300.0;
            err = std::max(err,
                           std::abs(theta - slab_fixed_temperature(lat.centre(c)[0] / L, fo_now)));
        }
        errors.push_back(err);
    }
    return errors;
}

} // namespace

TEST(HeatLattice, FixedTemperatureSlabMatchesEq21) {
    const std::vector<double> fo = {0.005, 0.02, 0.05, 0.1, 0.2, 2.0};
    const std::vector<double> err = slab_errors(0.1, fo); // the example's resolution
    for (std::size_t i = 0; i < fo.size(); ++i) {
        std::printf("[ measured ] Fo = %g: max |Theta - Theta_exact| = %.2e\n", fo[i], err[i]);
        EXPECT_LT(err[i], 0.005) << "Fo = " << fo[i];
    }
}

TEST(HeatLattice, SecondOrderInSpace) {
    // Diffusive scaling: τ fixed, so δt ∝ δx². Halving δx must divide the error by >= 3.5.
    const double coarse = slab_errors(0.2, {0.05})[0];
    const double fine = slab_errors(0.1, {0.05})[0];
    const double finer = slab_errors(0.05, {0.05})[0];
    std::printf("[ measured ] errors at dx = 0.2, 0.1, 0.05 m: %.3e %.3e %.3e (ratios %.2f %.2f)\n",
                coarse, fine, finer, coarse / fine, fine / finer);
    EXPECT_GT(coarse / fine, 3.5) << coarse << " " << fine;
    EXPECT_GT(fine / finer, 3.5) << fine << " " << finer;
}

TEST(HeatLattice, FixedFluxMatchesSemiInfiniteSolution) {
    // §3.3.2: 12.6 m × 2.1 m, T0 = 0, q = 100 W/m² into the left side.
    const double L = 12.6, dx = 0.1, q = 100.0;
    const int nx = 126, ny = 21;
    const double dt = time_step_for_tau<D2Q5>(1.0, kappa, dx);
    HeatLattice<D2Q5> lat({nx, ny, 1}, dx, {0, 0, 0}, dt, 0.0);
    lat.set_uniform_material(kappa, rho_cp);
    const int flux = lat.add_condition({BoundaryKind::fixed_flux, TimeFunction::constant(q), "q"});
    lat.set_side(Side::left, flux);
    for (double fo : {0.005, 0.01, 0.02}) {
        const long target = std::lround(fo * L * L / kappa / dt);
        while (lat.steps() < target)
            lat.step();
        const double peak = semi_infinite_flux(0.0, lat.time(), q, k, kappa);
        double err = 0.0;
        for (int i = 0; i < nx; ++i) {
            const int c = lat.cell(i, ny / 2);
            err = std::max(err,
                           std::abs(lat.temperature(c) -
                                    semi_infinite_flux(lat.centre(c)[0], lat.time(), q, k, kappa)));
        }
        std::printf("[ measured ] Fo = %g: max error %.3e C = %.3f%% of the peak rise %.3f C\n", fo,
                    err, 100 * err / peak, peak);
        EXPECT_LT(err, 0.01 * peak) << "Fo = " << fo;
        EXPECT_LT(lat.temperature(lat.cell(nx - 1, ny / 2)), 1e-3 * peak); // far end still cold
        EXPECT_NEAR(lat.mean_flux(flux), q, 1e-9 * q);
    }
}

TEST(HeatLattice, InsulatedBoxConservesHeatAndUniformStaysUniform) {
    HeatLattice<D2Q5> lat({40, 30, 1}, 0.01, {0, 0, 0}, 1.0, 20.0);
    thermodem::testing::randomise(lat, 3);
    const double before = lat.heat_content();
    for (int s = 0; s < 10000; ++s)
        lat.step();
    std::printf("[ measured ] relative heat change over 1e4 steps: %.2e\n",
                (lat.heat_content() - before) / before);
    EXPECT_NEAR(lat.heat_content(), before, 1e-12 * before);

    std::mt19937 rng(4);
    std::uniform_real_distribution<double> u(0.5, 2.0);
    HeatLattice<D2Q5> uniform({40, 30, 1}, 0.01, {0, 0, 0}, 1.0, 37.0);
    for (int c = 0; c < uniform.cell_count(); ++c)
        uniform.set_cell_material(c, 1e-5 * u(rng), 2e6);
    for (int s = 0; s < 1000; ++s)
        uniform.step();
    for (int c = 0; c < uniform.cell_count(); ++c)
        EXPECT_NEAR(uniform.temperature(c), 37.0, 1e-10); // round-off only
}

TEST(HeatLattice, TwoLayerWallConductsInSeries) {
    // Steady conduction through layers of k1 and k2 (same ρ c_p): q = ΔT / (L1/k1 + L2/k2).
    const double dx = 0.01, k1 = 1.0, k2 = 4.0, cap = 2e6;
    const int nx = 40, ny = 4;
    const double dt = time_step_for_tau<D2Q5>(1.5, k2 / cap, dx);
    HeatLattice<D2Q5> lat({nx, ny, 1}, dx, {0, 0, 0}, dt, 0.0);
    for (int c = 0; c < lat.cell_count(); ++c)
        lat.set_cell_material(c, (c % nx < nx / 2 ? k1 : k2) / cap, cap);
    const int hot =
        lat.add_condition({BoundaryKind::fixed_temperature, TimeFunction::constant(100.0), "hot"});
    lat.set_side(Side::left, hot);
    lat.set_side(Side::right, lat.add_condition({BoundaryKind::fixed_temperature,
                                                 TimeFunction::constant(0.0), "cold"}));
    for (int s = 0; s < 200000; ++s)
        lat.step();
    const double expected = 100.0 / (0.2 / k1 + 0.2 / k2);
    std::printf("[ measured ] two-layer flux %.6g W/m2, series law %.6g W/m2\n", lat.mean_flux(hot),
                expected);
    EXPECT_NEAR(lat.mean_flux(hot), expected, 0.01 * expected);
}

TEST(HeatLattice, D3Q7CubeCoolingMatchesProductOfSeries) {
    // A cube with T = 0 on all faces, initially T = 1: Θ = Π_d slab_cooling(x_d/L, Fo).
    const int n = 24;
    const double L = 1.0, dx = L / n, kap = 1e-4;
    const double dt = time_step_for_tau<D3Q7>(1.0, kap, dx);
    HeatLattice<D3Q7> lat({n, n, n}, dx, {0, 0, 0}, dt, 1.0);
    lat.set_uniform_material(kap, 1e6);
    const int cold =
        lat.add_condition({BoundaryKind::fixed_temperature, TimeFunction::constant(0.0), "cold"});
    for (Side s : {Side::left, Side::right, Side::bottom, Side::top, Side::back, Side::front})
        lat.set_side(s, cold);
    for (double fo : {0.02, 0.05}) {
        const long target = std::lround(fo * L * L / kap / dt);
        while (lat.steps() < target)
            lat.step();
        const double fo_now = lat.time() * kap / (L * L);
        double err = 0.0;
        for (int c = 0; c < lat.cell_count(); ++c) {
            const auto x = lat.centre(c);
            const double exact = slab_cooling(x[0], fo_now) * slab_cooling(x[1], fo_now) *
                                 slab_cooling(x[2], fo_now);
            err = std::max(err, std::abs(lat.temperature(c) - exact));
        }
        std::printf("[ measured ] D3Q7 Fo = %g: max |T - T_exact| = %.2e\n", fo, err);
        EXPECT_LT(err, 0.005) << "Fo = " << fo;
    }
}
