// Heat across cracks on the lattice (HeatLattice::set_interfaces): the temperature jump of
// steady conduction through a slab cut by a planar crack against q w / k_gap, the intact
// profile back when the crack closes, and exact heat conservation while cracks open and close.
#include "lbm/heat_lattice.hpp"
#include "random_box.hpp"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <limits>
#include <random>

using namespace thermodem;
using namespace thermodem::lbm;

namespace {

// Granite (docs/validation.md): k = 3.5 W/mK, ρ c_p = 2650 × 1015 J/m³K; air in the gap.
constexpr double k_rock = 3.5, rho_cp = 2650.0 * 1015.0, kappa = k_rock / rho_cp;
constexpr double k_gap = 0.026;
constexpr double slab = 0.1; // L (m)
constexpr double t_hot = 100.0, t_cold = 20.0;

/// A slab [0, L] along x with T = 100 °C at x = 0 and 20 °C at x = L, insulated elsewhere,
/// n cells along x (3 across, in 2D and 3D), a crack across the whole section at x = L/2.
template <class Desc> struct CrackedSlab {
    int n;
    HeatLattice<Desc> lat;
    int hot_side;

    /// `other_k`, `other_rho_cp`: a second material in the right half (x > L/2), e.g. mica
    /// behind quartz: another τ and ρ c_p on the far side of the crack.
    explicit CrackedSlab(int cells, double tau = 1.0, double other_k = k_rock,
                         double other_rho_cp = rho_cp)
        : n(cells), lat({cells, 3, 3}, slab / cells, {0, 0, 0},
                        time_step_for_tau<Desc>(tau, kappa, slab / cells), t_cold) {
        lat.set_uniform_material(kappa, rho_cp);
        for (int c = 0; c < lat.cell_count(); ++c)
            if (c % cells >= cells / 2)
                lat.set_cell_material(c, other_k / other_rho_cp, other_rho_cp);
        hot_side = lat.add_condition(
            {BoundaryKind::fixed_temperature, TimeFunction::constant(t_hot), "hot"});
        lat.set_side(Side::left, hot_side);
        lat.set_side(Side::right, lat.add_condition({BoundaryKind::fixed_temperature,
                                                     TimeFunction::constant(t_cold), "cold"}));
        lat.finalize();
    }
    int rows() const { return Desc::D == 3 ? 9 : 3; }
    int cell_at(int i, int row) const {
        return Desc::D == 3 ? lat.cell(i, row % 3, row / 3) : lat.cell(i, row);
    }
    /// Crack faces between cells n/2 − 1 and n/2 of every row, conductance h; half the faces
    /// given from the right-hand side (direction −x) to check both ways of naming a face.
    void crack(double h) {
        std::vector<InterfaceLink> links;
        for (int row = 0; row < rows(); ++row)
            links.push_back(row % 2 ? InterfaceLink{cell_at(n / 2, row), 2, h}
                                    : InterfaceLink{cell_at(n / 2 - 1, row), 1, h});
        lat.set_interfaces(links);
    }
    /// Steps until no temperature changes by more than 1e-12 °C over 100 steps.
    void run_to_steady() {
        std::vector<double> before = lat.temperatures();
        for (int chunk = 0; chunk < 100000; ++chunk) {
            for (int s = 0; s < 100; ++s)
                lat.step();
            const std::vector<double> now = lat.temperatures();
            double change = 0.0;
            for (std::size_t c = 0; c < now.size(); ++c)
                change = std::max(change, std::abs(now[c] - before[c]));
            if (change < 1e-12) return;
            before = now;
        }
        FAIL() << "no steady state";
    }
    double temperature(int i) const { return lat.temperature(cell_at(i, 1)); }
    /// The jump at x = L/2: the two sides' linear profiles (their two cells nearest the
    /// crack) extrapolated to the crack plane.
    double jump() const {
        const int m = n / 2;
        const double left = temperature(m - 1) + 0.5 * (temperature(m - 1) - temperature(m - 2));
        const double right = temperature(m) - 0.5 * (temperature(m + 1) - temperature(m));
        return left - right;
    }
    /// The heat flux through the slab (W/m²), measured at the hot wall.
    double flux() const { return lat.mean_flux(hot_side); }
};

template <class Desc> void check_jump_against_gap_law(int cells, double aperture) {
    CrackedSlab<Desc> s(cells);
    s.crack(k_gap / aperture);
    s.run_to_steady();
    const double expected = s.flux() * aperture / k_gap; // ΔT = q w / k_gap
    std::printf("[ measured ] %s, %d cells, w = %g m: jump %.6f K, q w/k_gap %.6f K (%.2e)\n",
                Desc::name, cells, aperture, s.jump(), expected, s.jump() / expected - 1.0);
    EXPECT_NEAR(s.jump(), expected, 0.02 * expected); // the tolerance
    // and the flux is that of the resistances in series: L/k + w/k_gap
    const double series = (t_hot - t_cold) / (slab / k_rock + aperture / k_gap);
    EXPECT_NEAR(s.flux(), series, 0.02 * series);
}

} // namespace

TEST(CrackInterfaces, JumpIsFluxTimesApertureOverGapConductivityD2Q5) {
    for (int cells : {20, 40}) // two lattice spacings: 5 mm and 2.5 mm
        check_jump_against_gap_law<D2Q5>(cells, 50e-6);
}

TEST(CrackInterfaces, JumpIsFluxTimesApertureOverGapConductivityD3Q7) {
    for (int cells : {20, 40})
        check_jump_against_gap_law<D3Q7>(cells, 50e-6);
}

TEST(CrackInterfaces, JumpDoesNotDependOnTau) {
    for (double tau : {0.6, 2.0}) {
        CrackedSlab<D2Q5> s(20, tau);
        s.crack(k_gap / 20e-6);
        s.run_to_steady();
        const double expected = s.flux() * 20e-6 / k_gap;
        std::printf("[ measured ] tau %g: jump / (q w/k_gap) - 1 = %.2e\n", tau,
                    s.jump() / expected - 1.0);
        EXPECT_NEAR(s.jump(), expected, 0.02 * expected) << "tau " << tau;
    }
}

// Another material behind the crack (k = 1.5 W/mK, ρ c_p = 1.2e6 J/m³K: another τ and
// C0/C on that side): the jump is still q w / k_gap, the flux that of the three resistances.
template <class Desc> void check_two_materials() {
    const double k2 = 1.5, c2 = 1.2e6, w = 30e-6;
    CrackedSlab<Desc> s(20, 1.0, k2, c2);
    s.crack(k_gap / w);
    s.run_to_steady();
    const double expected = s.flux() * w / k_gap;
    std::printf("[ measured ] %s, two materials: jump %.6f K, q w/k_gap %.6f K (%.2e)\n",
                Desc::name, s.jump(), expected, s.jump() / expected - 1.0);
    EXPECT_NEAR(s.jump(), expected, 0.02 * expected);
    const double series = (t_hot - t_cold) / (0.5 * slab / k_rock + 0.5 * slab / k2 + w / k_gap);
    EXPECT_NEAR(s.flux(), series, 0.02 * series);
}

TEST(CrackInterfaces, JumpHoldsBetweenTwoMaterials) {
    check_two_materials<D2Q5>();
    check_two_materials<D3Q7>();
}

TEST(CrackInterfaces, ClosedCrackRestoresTheIntactProfile) {
    CrackedSlab<D2Q5> intact(20);
    intact.run_to_steady();
    CrackedSlab<D2Q5> s(20);
    s.crack(k_gap / 100e-6);
    s.run_to_steady();
    EXPECT_GT(s.jump(), 5.0);                         // open: a jump of several kelvin
    s.crack(std::numeric_limits<double>::infinity()); // closed: no interface
    EXPECT_EQ(s.lat.interface_count(), 0);
    s.run_to_steady();
    for (int i = 0; i < 20; ++i)
        EXPECT_NEAR(s.temperature(i), intact.temperature(i), 1e-9) << "cell " << i;
    EXPECT_NEAR(s.jump(), 0.0, 1e-9);
}

TEST(CrackInterfaces, InsulatingCrackCarriesNoHeat) {
    CrackedSlab<D2Q5> s(20);
    s.crack(0.0);
    s.run_to_steady();
    EXPECT_NEAR(s.flux(), 0.0, 1e-6); // W/m², against 2800 W/m² through the intact slab
    EXPECT_NEAR(s.temperature(0), t_hot, 1e-9);
    EXPECT_NEAR(s.temperature(19), t_cold, 1e-9);
}

template <class Desc> void check_conservation(std::array<int, 3> cells) {
    HeatLattice<Desc> lat(cells, 0.01, {0, 0, 0}, 1.0, 20.0);
    thermodem::testing::randomise(lat, 11);
    lat.finalize();
    const double before = lat.heat_content();
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int round = 0; round < 30; ++round) { // cracks open, change and close
        std::vector<InterfaceLink> links;
        for (int c = 0; c < lat.cell_count(); ++c)
            for (int q = 1; q < Desc::Q; q += 2) { // each face once, from its −side
                const int i = c % cells[0], j = (c / cells[0]) % cells[1],
                          kk = c / (cells[0] * cells[1]);
                const int idx[3] = {i + Desc::c[q][0], j + Desc::c[q][1], kk + Desc::c[q][2]};
                bool inside = true;
                for (int d = 0; d < Desc::D; ++d)
                    inside = inside && idx[d] < cells[d];
                if (inside && u(rng) < 0.3)
                    links.push_back({c, q, round % 3 == 2 ? 0.0 : 1e3 * u(rng)});
            }
        if (round % 5 == 4) links.clear(); // all closed
        lat.set_interfaces(links);
        for (int s = 0; s < 10; ++s)
            lat.step();
    }
    std::printf("[ measured ] %s: heat content relative change %.2e\n", Desc::name,
                lat.heat_content() / before - 1.0);
    EXPECT_NEAR(lat.heat_content(), before, 1e-13 * before);
}

TEST(CrackInterfaces, HeatIsConservedWhileCracksOpenAndClose) {
    check_conservation<D2Q5>({12, 10, 1});
    check_conservation<D3Q7>({8, 7, 6});
}

TEST(CrackInterfaces, BadFacesAreRefused) {
    HeatLattice<D2Q5> lat({4, 4, 1}, 0.01, {0, 0, 0}, 1.0, 20.0);
    lat.set_uniform_material(1e-6, 2e6);
    lat.set_void(lat.cell(2, 2), 0);
    lat.finalize();
    EXPECT_THROW(lat.set_interfaces({{lat.cell(3, 0), 1, 1.0}}), std::invalid_argument);
    EXPECT_THROW(lat.set_interfaces({{lat.cell(1, 2), 1, 1.0}}), std::invalid_argument);
    EXPECT_THROW(lat.set_interfaces({{lat.cell(0, 0), 1, -1.0}}), std::invalid_argument);
    EXPECT_THROW(lat.set_interfaces({{lat.cell(0, 0), 0, 1.0}}), std::invalid_argument);
    EXPECT_THROW(lat.set_interfaces({{lat.cell(0, 0), 1, 1.0}, {lat.cell(1, 0), 2, 2.0}}),
                 std::invalid_argument);
    const double intact = std::numeric_limits<double>::infinity();
    EXPECT_THROW(lat.set_interfaces({{lat.cell(0, 0), 1, intact}, {lat.cell(1, 0), 2, 2.0}}),
                 std::invalid_argument);
    EXPECT_THROW(lat.set_interfaces({{lat.cell(0, 0), 1, std::nan("")}}), std::invalid_argument);
    lat.set_interfaces(
        {{lat.cell(0, 0), 1, 1.0}, {lat.cell(0, 0), 3, 2.0}, {lat.cell(1, 0), 3, intact}});
    EXPECT_EQ(lat.interface_count(), 2);
}
