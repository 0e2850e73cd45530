// The paper's validation benchmarks of the thermo-mechanical coupling (§3), run through the
// real coupled runner (scenario file in, run folder out) and through the coupling API:
// free expansion (Eq. 17), constrained expansion (Eq. 18), thermal stress with heat
// conduction under fixed temperatures (Eqs. 21, 22) and fixed flux (Eqs. 25, 22), and the
// breakage threshold of a two-mineral specimen under uniform heating.
#include "coupling/relaxation.hpp"
#include "coupling/run_folder.hpp"
#include "coupling/thermal_expansion.hpp"
#include "lbm/heat_analytic.hpp"
#include "measure/measurements.hpp"
#include "run/prepared_world.hpp"
#include "specimen/gmsh_mesher.hpp"
#include "specimen/material_assignment.hpp"
#include "specimen/square_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

using namespace thermodem;
using thermodem::testing::heat_uniformly;
using thermodem::testing::prepared_world;
using thermodem::testing::run_coupled_scenario;

namespace {

constexpr double kAlpha = 3e-6; // 1/K, paper §3.1

enum class Grid { squares, triangles };

/// The [specimen] of an nx x ny box of cells: a square grid, or a triangle mesh of the same
/// box with elements of the cell size.
std::string cells(Grid grid, int nx, int ny, double cell) {
    if (grid == Grid::squares)
        return fmt::format("type = \"square_grid\"\nnx = {}\nny = {}\ncell_size_m = {}", nx, ny,
                           cell);
    return fmt::format("type = \"triangle_mesh\"\nshape = \"rectangle\"\nwidth_m = {}\n"
                       "height_m = {}\nelement_size_m = {}",
                       nx * cell, ny * cell, cell);
}

/// A bonded specimen of Table 2 micro-parameters (squares: s / r0 = 13.3 gives E ≈ 13.7 GPa,
/// close to the paper's 13.3 GPa), α = 3e-6 /K, the paper's k, ρ, c_p.
std::string rock(int nx, int ny, double cell, Grid grid = Grid::squares) {
    return fmt::format(R"(
[run]
thickness_m = 1.0
[specimen]
{}
sweep_radius_m = {}
[[material]]
name = "rock"
density_kg_m3 = 2600
contact_normal_stiffness_N_m = 1e8
contact_tangential_stiffness_N_m = 1e8
friction_coefficient = 0.5
bond_normal_modulus_Pa = 2.0e9
bond_tangential_modulus_Pa = 4.17e9
bond_strain_threshold = 0.024
thermal_expansion_per_K = {}
conductivity_W_mK = 3.5
heat_capacity_J_kgK = 1015
)",
                       cells(grid, nx, ny, cell), 0.075 * cell, kAlpha);
}

/// Bottom and top rows (half a cell wide) fixed in y, free in x (paper §3.2), and the probe.
std::string constrained_rows(double cell) {
    return thermodem::testing::held_rows(0.5 * cell);
}

const std::string kUniformHeating = R"(
[heating]
initial_temperature_C = 20
final_temperature_C = 120
[coupling]
increments = 2
)";

/// Largest bond force (N) of a world.
double largest_bond_force(const dem::World& w) {
    double f = 0.0;
    for (int b = 0; b < w.bonds().size(); ++b)
        f = std::max(f, (w.bonds().force[b][0] + w.bonds().force[b][1]).norm());
    return f;
}

} // namespace

// §3.1, Table 1: 441 sphero-squares heated by 100 °C without support.
TEST(FreeExpansion, StrainIsAlphaDeltaTAndTheSpecimenIsStressFree) {
    const auto run = run_coupled_scenario("free", rock(21, 21, 0.1) + kUniformHeating);
    const double exx = run.history.at("strain_xx").back(), eyy = run.history.at("strain_yy").back();
    std::printf("[ measured ] strain x %.6e, y %.6e (alpha dT = %.6e)\n", exx, eyy, kAlpha * 100);
    EXPECT_NEAR(exx, kAlpha * 100, 1e-3 * kAlpha * 100); // within 0.1 % (paper: 0.67 %)
    EXPECT_NEAR(eyy, kAlpha * 100, 1e-3 * kAlpha * 100);

    // Equilibrium bond forces: free expansion vs the same heating with the rows held.
    dem::World free = prepared_world("free_api", rock(21, 21, 0.1) + kUniformHeating);
    dem::World held =
        prepared_world("held_api", rock(21, 21, 0.1) + kUniformHeating + constrained_rows(0.1));
    double mass_before = 0.0;
    Vec2 centre_before = Vec2::Zero();
    for (int g = 0; g < free.grains().size(); ++g) {
        mass_before += free.grains().mass[g];
        centre_before += free.grains().mass[g] * free.grains().position[g];
    }
    heat_uniformly(free, 100.0);
    heat_uniformly(held, 100.0);
    const double f_free = largest_bond_force(free), f_held = largest_bond_force(held);
    std::printf("[ measured ] largest bond force: free %.4g N, constrained %.4g N, ratio %.3g\n",
                f_free, f_held, f_free / f_held);
    EXPECT_LT(f_free, 1e-4 * f_held);

    double mass_after = 0.0;
    Vec2 centre_after = Vec2::Zero();
    for (int g = 0; g < free.grains().size(); ++g) {
        mass_after += free.grains().mass[g];
        centre_after += free.grains().mass[g] * free.grains().position[g];
    }
    EXPECT_EQ(mass_after, mass_before); // heating changes r, never the mass
    const Vec2 shift = centre_after / mass_after - centre_before / mass_before;
    std::printf("[ measured ] centre of mass moved by %.3g m (specimen 2.1 m)\n", shift.norm());
    // A symmetric free specimen expands about its centre. The bound is 0.5 % of the expansion
    // displacement of its sides (α ΔT × 1.05 m): local damping is not momentum-conserving
    // and the measured drift is 2e-7 m (see docs/model.md).
    EXPECT_LT(shift.norm(), 5e-3 * kAlpha * 100 * 1.05);
}

// §3.2, Fig. 5: the same specimen held in y: σ_y = α ΔT E with E measured on it, σ_x = 0.
TEST(ConstrainedExpansion, StressIsAlphaDeltaTTimesTheMeasuredModulus) {
    const auto run = run_coupled_scenario("constrained", rock(21, 21, 0.1) + kUniformHeating +
                                                             constrained_rows(0.1));
    const double E = run.summary.at("youngs_modulus_Pa");
    const double expected = kAlpha * 100 * E;
    const double sigma_y = -run.history.at("stress_yy_Pa").back();
    const double sigma_x = -run.history.at("stress_xx_Pa").back();
    const double reaction = run.history.at("boundary_top_row_force_y_N").back() / (2.1 * 1.0);
    std::printf("[ measured ] E = %.5g GPa; sigma_y %.6g Pa (Love-Weber), %.6g Pa (top-row "
                "reaction), alpha dT E = %.6g Pa; sigma_x %.3g Pa\n",
                E / 1e9, sigma_y, reaction, expected, sigma_x);
    EXPECT_GT(E, 10e9); // the lattice of Table 2 parameters is ≈ 13.7 GPa
    EXPECT_LT(E, 16e9);
    EXPECT_NEAR(sigma_y, expected, 1e-4 * expected); // measured 1e-5 (docs/validation.md)
    EXPECT_NEAR(reaction, expected, 1e-4 * expected);
    EXPECT_LT(std::abs(sigma_x), 1e-3 * expected);
}

namespace {

/// The error of the thermal stress at one output time, ÷ the peak analytic stress.
struct StressError {
    double largest; ///< over the interior bins
    double rms;     ///< over the interior bins, weighted by their grain counts
};

/// σ_y along x against E α (T_exact(x, t) − T0) at each output time, over the interior bins
/// (first and last column excluded).
template <class Exact>
std::vector<StressError> thermal_stress_errors(const thermodem::testing::RunFolder& run, double t0,
                                               Exact exact) {
    const double E = run.summary.at("youngs_modulus_Pa");
    const auto& p = run.profiles;
    std::vector<double> times;
    for (double t : p.at("time_s"))
        if (t > 0 && std::find(times.begin(), times.end(), t) == times.end()) times.push_back(t);
    std::vector<StressError> errors;
    for (double t : times) {
        std::vector<std::size_t> rows;
        for (std::size_t i = 0; i < p.at("time_s").size(); ++i)
            if (p.at("time_s")[i] == t) rows.push_back(i);
        double peak = 0.0, worst = 0.0, square_sum = 0.0, grains = 0.0;
        for (std::size_t i : rows)
            peak = std::max(peak, E * kAlpha * std::abs(exact(p.at("x_m")[i], t) - t0));
        for (std::size_t k = 1; k + 1 < rows.size(); ++k) {
            const std::size_t i = rows[k];
            const double analytic = E * kAlpha * (exact(p.at("x_m")[i], t) - t0);
            const double error = std::abs(-p.at("stress_yy_Pa")[i] - analytic);
            worst = std::max(worst, error);
            square_sum += p.at("grains")[i] * error * error;
            grains += p.at("grains")[i];
        }
        errors.push_back({worst / peak, std::sqrt(square_sum / grains) / peak});
        std::printf("[ measured ] Fo %.4g: |sigma_y - E alpha dT| largest %.3g, rms %.3g of the "
                    "peak %.4g Pa\n",
                    p.at("fourier_number")[rows[0]], worst / peak, errors.back().rms, peak);
    }
    return errors;
}

/// Squares: every bin (a column of 2 free grains) within 1% of the peak (measured 0.11–0.35%).
/// Triangles: a bin holds 3–5 free grains of irregular shapes whose stresses scatter by a few
/// per cent about the mean, so the rms over the bins within 2% (measured 0.7–1.0%) and every bin
/// within 10% (measured 4–7%).
void expect_thermal_stress(const std::vector<StressError>& errors, Grid grid) {
    ASSERT_EQ(errors.size(), 2u);
    for (const StressError& e : errors)
        if (grid == Grid::squares) {
            EXPECT_LT(e.largest, 0.01);
        } else {
            EXPECT_LT(e.rms, 0.02);
            EXPECT_LT(e.largest, 0.10);
        }
}

constexpr double kKappa = 3.5 / (2600.0 * 1015.0);

} // namespace

namespace {

// §3.3.1, Figs. 7–8, sized down for CI: 8.4 m x 0.8 m of 0.2 m grains, 2 x 2 lattice nodes
// per square grain; outputs at Fo = 0.01 and 0.05.
/// 2 x 2 lattice nodes per square grain; 0.05 m for the triangles (half a square's area each),
/// so that a triangle's temperature is the mean of about 7 nodes rather than 1 or 2.
double lattice_spacing(Grid grid) {
    return grid == Grid::squares ? 0.1 : 0.05;
}

void fixed_temperature_slab(Grid grid, const char* name) {
    const double L = 8.4, t1 = 0.01 * L * L / kKappa, t2 = 0.05 * L * L / kKappa;
    const std::string thermal =
        fmt::format(R"(
[thermal]
spacing_m = {dx}
initial_temperature_C = 100
end_time_s = {t2}
output_times_s = [{t1}, {t2}]
[thermal.boundary.left]
type = "fixed_temperature"
temperature_C = 400
[thermal.boundary.right]
type = "fixed_temperature"
temperature_C = 100
[coupling]
increments = 4
)",
                    fmt::arg("t1", t1), fmt::arg("t2", t2), fmt::arg("dx", lattice_spacing(grid)));
    const auto run =
        run_coupled_scenario(name, rock(42, 4, 0.2, grid) + thermal + constrained_rows(0.2));
    const auto errors = thermal_stress_errors(run, 100.0, [&](double x, double t) {
        return 100.0 +
               300.0 * thermodem::testing::slab_fixed_temperature(x / L, t * kKappa / (L * L));
    });
    expect_thermal_stress(errors, grid);
    EXPECT_EQ(run.summary.at("increments_not_in_equilibrium"), 0);
}

// §3.3.2, Figs. 10a–b, sized down: 12.6 m x 0.8 m of 0.2 m grains; Fo = 0.005 and 0.02.
void fixed_flux_slab(Grid grid, const char* name) {
    const double L = 12.6, q = 100.0, t1 = 0.005 * L * L / kKappa, t2 = 0.02 * L * L / kKappa;
    const std::string thermal =
        fmt::format(R"(
[thermal]
spacing_m = {dx}
initial_temperature_C = 0
end_time_s = {t2}
output_times_s = [{t1}, {t2}]
[thermal.boundary.left]
type = "fixed_flux"
flux_W_m2 = {q}
[coupling]
increments = 4
)",
                    fmt::arg("t1", t1), fmt::arg("t2", t2), fmt::arg("q", q),
                    fmt::arg("dx", lattice_spacing(grid)));
    const auto run =
        run_coupled_scenario(name, rock(63, 4, 0.2, grid) + thermal + constrained_rows(0.2));
    const auto errors = thermal_stress_errors(run, 0.0, [&](double x, double t) {
        return thermodem::testing::semi_infinite_flux(x, t, q, 3.5, kKappa);
    });
    expect_thermal_stress(errors, grid);
}

} // namespace

TEST(ThermalStress, FixedTemperatureFollowsEq22WithEq21) {
    fixed_temperature_slab(Grid::squares, "fixed_temperature");
}
TEST(ThermalStress, FixedTemperatureFollowsEq22WithEq21OnTriangles) {
    fixed_temperature_slab(Grid::triangles, "fixed_temperature_triangles");
}
TEST(ThermalStress, FixedFluxFollowsEq22WithEq25) {
    fixed_flux_slab(Grid::squares, "fixed_flux");
}
TEST(ThermalStress, FixedFluxFollowsEq22WithEq25OnTriangles) {
    fixed_flux_slab(Grid::triangles, "fixed_flux_triangles");
}

namespace {

/// A free 10 x 10 specimen of two minerals (half the area each, seed 7) with
/// α = 8e-6 ± contrast/2 (1/K), heated uniformly by dT in 20 relaxed increments (small
/// increments keep the dynamic overshoot of each relaxation below the 5 % margins).
dem::World two_minerals(double contrast, double dT, Grid grid = Grid::squares) {
    const specimen::Specimen spec =
        specimen::build_specimen(grid == Grid::squares ? specimen::square_grid(10, 10, 0.01)
                                                       : specimen::mesh_rectangle(0.1, 0.1, 0.01),
                                 7.5e-4);
    dem::Material a;
    a.name = "quartz-like";
    a.density = 2650;
    a.contact = dem::LinearSpringContact::Params{1e8, 1e8, 0.5, 0.0};
    a.bond = dem::StrainBond::Params{2e9, 4.17e9, 2e-3};
    dem::Material b = a;
    b.name = "mica-like";
    a.thermal_expansion = 8e-6 + 0.5 * contrast;
    b.thermal_expansion = 8e-6 - 0.5 * contrast;
    const std::vector<int> material = specimen::assign_by_fractions(spec, {{0, 0.5}, {1, 0.5}}, 7);
    dem::WorldConfig config;
    config.thickness = 0.01;
    config.local_damping = 0.7;
    dem::World w(spec, material, {a, b}, config);
    w.set_time_step(1e-7);
    heat_uniformly(w, dT, 20);
    return w;
}

/// Largest breakage criterion (|ε_n| + |ε_t|)/ε_th over the intact bonds' Gauss points.
double largest_criterion(const dem::World& w) {
    double c = 0.0;
    for (int b = 0; b < w.bonds().size(); ++b)
        for (int q = 0; q < 2; ++q)
            c = std::max(c, (std::abs(w.bonds().normal_strain[b][q]) +
                             std::abs(w.bonds().tangential_strain[b][q])) /
                                w.bond_pair_params<dem::StrainBond>()[w.bonds().pair_params[b]]
                                    .strain_threshold);
    return c;
}

// Mismatch cracking (paper §4): with free boundaries only the α contrast stresses the bonds.
// The elastic response is positively homogeneous in Δα ΔT, so the threshold ΔT_c (found from
// the criterion at a small ΔT) scales as 1/Δα; below it nothing breaks, above it bonds do.
void check_mismatch_threshold(Grid grid) {
    std::vector<double> thresholds;
    for (double contrast : {4e-6, 8e-6}) {
        const dem::World probe = two_minerals(contrast, 10.0, grid);
        ASSERT_EQ(probe.bonds_intact(), probe.bonds().size());
        const double threshold = 10.0 / largest_criterion(probe);
        thresholds.push_back(threshold);
        const dem::World below = two_minerals(contrast, 0.95 * threshold, grid);
        const dem::World above = two_minerals(contrast, 1.05 * threshold, grid);
        std::printf("[ measured ] %s, contrast %.1e /K: threshold dT %.4g K; broken bonds at "
                    "0.95x: %d, at 1.05x: %d\n",
                    grid == Grid::squares ? "squares" : "triangles", contrast, threshold,
                    below.bonds().size() - below.bonds_intact(),
                    above.bonds().size() - above.bonds_intact());
        EXPECT_EQ(below.bonds_intact(), below.bonds().size());
        EXPECT_LT(above.bonds_intact(), above.bonds().size());
    }
    EXPECT_LT(thresholds[1], thresholds[0]);
    EXPECT_NEAR(thresholds[0] / thresholds[1], 2.0, 0.02); // doubling Δα halves ΔT_c
}

} // namespace

TEST(TwoMinerals, BreakageThresholdFallsInverselyWithTheExpansionContrast) {
    check_mismatch_threshold(Grid::squares);
}

TEST(TwoMinerals, BreakageThresholdFallsInverselyWithTheExpansionContrastOnTriangles) {
    check_mismatch_threshold(Grid::triangles);
}

namespace {

// Dynamic mode (one clock): a slow uniform heating ramp of a free, damped specimen ends at
// the strain α ΔT of the quasi-static run (within 2 %: the dynamic response lags the ramp).
void check_dynamic_ramp(Grid grid, const char* name) {
    const std::string text = rock(6, 6, 0.1, grid) + R"(
[heating]
initial_temperature_C = 20
final_temperature_C = 120
duration_s = 0.05
[coupling]
mode = "dynamic"
)";
    // squares: Δt ≈ 5.7e-6 s (a quarter of the critical step), the 0.05 s ramp ≈ 8800 steps
    const std::string with_end = text.substr(0, text.find("[specimen]")) +
                                 "steps = 100000\noutput_interval_steps = 500\n" +
                                 text.substr(text.find("[specimen]"));
    const auto run = run_coupled_scenario(name, with_end);
    const auto& t = run.history.at("time_s");
    const double exx = run.history.at("strain_xx").back();
    std::printf("[ measured ] %s: t_end %.4g s, strain x %.6e (alpha dT %.6e), %zu rows\n", name,
                t.back(), exx, kAlpha * 100, t.size());
    EXPECT_NEAR(t.back(), 0.05, 1e-5);
    EXPECT_NEAR(exx, kAlpha * 100, 0.02 * kAlpha * 100);
    EXPECT_EQ(run.summary.at("mode"), "dynamic");
}

} // namespace

TEST(DynamicCoupling, SlowHeatingRampReachesTheFreeExpansionStrain) {
    check_dynamic_ramp(Grid::squares, "dynamic");
}

TEST(DynamicCoupling, SlowHeatingRampReachesTheFreeExpansionStrainOnTriangles) {
    check_dynamic_ramp(Grid::triangles, "dynamic_triangles");
}
