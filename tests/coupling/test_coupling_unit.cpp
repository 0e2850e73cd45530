// Coupling pieces alone: Eq. 8, grain–lattice projection, material draws, the best-fit
// strain and the equilibrium measure.
#include "common/errors.hpp"
#include "coupling/crack_conduction.hpp"
#include "coupling/grain_lattice_map.hpp"
#include "coupling/relaxation.hpp"
#include "coupling/thermal_expansion.hpp"
#include "dem/time_step.hpp"
#include "dem/world_builder.hpp"
#include "io/scenario.hpp"
#include "measure/measurements.hpp"
#include "run/prepared_world.hpp"
#include "specimen/material_assignment.hpp"
#include "specimen/square_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <unistd.h>

using namespace thermodem;

namespace {

/// One bonded square grid world of nx x ny cells of side h, sweep radius r.
dem::World grid_world(int nx, int ny, double h, double r, const dem::Material& m) {
    const specimen::Specimen s = specimen::build_specimen(specimen::square_grid(nx, ny, h), r);
    dem::WorldConfig config;
    config.thickness = 0.1;
    config.time_step = 1e-6;
    config.local_damping = 0.7;
    return dem::World(s, std::vector<int>(s.grains.size(), 0), {m}, config);
}

} // namespace

TEST(ThermalExpansion, SweepRadiusGrowsByAlphaTimesCharacteristicLength) {
    dem::Material m = thermodem::testing::test_material();
    m.thermal_expansion = 1e-5;
    dem::World w = grid_world(2, 1, 0.01, 5e-4, m);
    const std::vector<Vec2> vertices = w.grains().local_vertex;
    w.grains().temperature = {70.0, 20.0};
    coupling::apply_thermal_expansion(w, 20.0, coupling::ExpansionModel::sweep_radius);
    // square of side 0.01: L_c = 2A/P = 0.005 (half the side, paper Fig. 2)
    EXPECT_NEAR(w.grains().char_length[0], 0.005, 1e-15);
    EXPECT_NEAR(w.grains().radius[0], 5e-4 + 1e-5 * 0.005 * 50.0, 1e-16);
    EXPECT_EQ(w.grains().radius[1], 5e-4);
    EXPECT_EQ(w.grains().local_vertex, vertices); // Eq. 8: the core is rigid
    EXPECT_EQ(w.grains().scale, std::vector<double>(2, 1.0));
}

// Homothetic expansion: the whole sphero-polygon scaled by s = 1 + α ΔT about its mass centre.
TEST(ThermalExpansion, HomotheticScalesCoreRadiusInertiaAndAnchors) {
    dem::Material m = thermodem::testing::test_material();
    m.thermal_expansion = 1e-5;
    dem::World w = grid_world(2, 1, 0.01, 5e-4, m);
    const dem::Grains before = w.grains();
    const dem::Bonds bonds_before = w.bonds();
    w.grains().temperature = {70.0, 20.0};
    coupling::apply_thermal_expansion(w, 20.0, coupling::ExpansionModel::homothetic);
    const dem::Grains& g = w.grains();
    const double s = 1.0 + 1e-5 * 50.0;
    EXPECT_EQ(g.scale[0], s);
    EXPECT_EQ(g.scale[1], 1.0);
    EXPECT_NEAR(g.radius[0], s * 5e-4, 1e-18);
    EXPECT_EQ(g.radius[1], 5e-4);
    for (int v = g.vertex_begin[0]; v < g.vertex_begin[1]; ++v) {
        EXPECT_NEAR((g.local_vertex[v] - s * before.local_vertex[v]).norm(), 0.0, 1e-18);
        const Vec2 edge = g.local_vertex[g.next_vertex(0, v)] - g.local_vertex[v];
        EXPECT_NEAR(g.edge_inverse_length[v] * edge.norm(), 1.0, 1e-14);
    }
    for (int v = g.vertex_begin[1]; v < g.vertex_begin[2]; ++v)
        EXPECT_EQ(g.local_vertex[v], before.local_vertex[v]);
    EXPECT_EQ(g.mass[0], before.mass[0]); // mass kept, density follows
    EXPECT_NEAR(g.inertia[0], s * s * before.inertia[0], 1e-15 * before.inertia[0]);
    EXPECT_NEAR(g.bound_radius[0], s * before.bound_radius[0], 1e-18);
    // the bond's anchors: on grain 0 (side a) scaled by s, on grain 1 unchanged
    ASSERT_EQ(w.bonds().size(), 1);
    for (int q = 0; q < 2; ++q) {
        EXPECT_NEAR((w.bonds().anchor_a[0][q] - s * bonds_before.anchor_a[0][q]).norm(), 0.0,
                    1e-18);
        EXPECT_EQ(w.bonds().anchor_b[0][q], bonds_before.anchor_b[0][q]);
    }
    // back to the reference temperature: the reference shape, bit for bit
    w.grains().temperature = {20.0, 20.0};
    coupling::apply_thermal_expansion(w, 20.0, coupling::ExpansionModel::homothetic);
    EXPECT_EQ(w.grains().local_vertex, before.local_vertex);
    EXPECT_EQ(w.grains().inertia, before.inertia);
    EXPECT_EQ(w.grains().radius, before.radius);
}

TEST(ThermalExpansion, ContractionThatWouldEraseTheRimIsARunError) {
    dem::Material m = thermodem::testing::test_material();
    m.thermal_expansion = 1e-4;
    dem::World w = grid_world(1, 1, 0.01, 1e-5, m);
    w.grains().temperature = {-500.0};
    EXPECT_THROW(coupling::apply_thermal_expansion(w, 20.0, coupling::ExpansionModel::sweep_radius),
                 RunError);
    // a homothety shrinks the rim only with its scale, at α ΔT <= -1
    EXPECT_NO_THROW(
        coupling::apply_thermal_expansion(w, 20.0, coupling::ExpansionModel::homothetic));
    w.grains().temperature = {-1e4};
    EXPECT_THROW(coupling::apply_thermal_expansion(w, 20.0, coupling::ExpansionModel::homothetic),
                 RunError);
}

TEST(GrainLatticeMap, SurfaceDistanceOfASpheroSquare) {
    dem::World w = grid_world(1, 1, 0.01, 1e-3, thermodem::testing::test_material());
    const dem::Grains& g = w.grains(); // core [0.001, 0.009]², r = 0.001
    EXPECT_NEAR(coupling::grain_surface_distance(g, 0, {0.005, 0.005}), -1e-3, 1e-15);
    EXPECT_NEAR(coupling::grain_surface_distance(g, 0, {0.0095, 0.005}), -0.5e-3, 1e-15);
    EXPECT_NEAR(coupling::grain_surface_distance(g, 0, {0.012, 0.005}), 2e-3, 1e-15);
    // beyond a rounded corner: distance to the core vertex minus r
    EXPECT_NEAR(coupling::grain_surface_distance(g, 0, {0.0, 0.0}), std::sqrt(2.0) * 1e-3 - 1e-3,
                1e-15);
}

TEST(GrainLatticeMap, LinearFieldProjectsToTheCentreValueAndTinyGrainsInterpolate) {
    // 4 x 2 grains of 0.01 m on a lattice of 0.0025 m (4 x 4 nodes per grain).
    dem::World w = grid_world(4, 2, 0.01, 2e-4, thermodem::testing::test_material());
    coupling::Lattice2D lat({16, 8, 1}, 0.0025, {0, 0, 0}, 1.0, 0.0);
    lat.set_uniform_material(1e-6, 2e6);
    for (int c = 0; c < lat.cell_count(); ++c)
        lat.set_temperature(c, 100.0 + 2000.0 * lat.centre(c)[0] - 500.0 * lat.centre(c)[1]);
    lat.finalize();
    const std::vector<int> owner = coupling::cell_owners(w.grains(), lat, 0.5 * lat.spacing());
    for (int c = 0; c < lat.cell_count(); ++c)
        ASSERT_GE(owner[c], 0) << "every cell of a tiling specimen has a grain";
    EXPECT_EQ(coupling::project_temperatures(w.grains(), lat), 0);
    for (int g = 0; g < w.grains().size(); ++g) {
        const Vec2 p = w.grains().position[g];
        EXPECT_NEAR(w.grains().temperature[g], 100.0 + 2000.0 * p.x() - 500.0 * p.y(), 1e-9);
    }
    // A lattice of 0.02 m has no node inside the 0.01 m grains off the node grid: they take
    // the interpolated value at their centre, exact for a linear field.
    coupling::Lattice2D coarse({2, 1, 1}, 0.02, {0, 0, 0}, 1.0, 0.0);
    coarse.set_uniform_material(1e-6, 2e6);
    coarse.set_temperature(0, 10.0);
    coarse.set_temperature(1, 30.0);
    coarse.finalize();
    const int interpolated = coupling::project_temperatures(w.grains(), coarse);
    EXPECT_GT(interpolated, 0);
    for (int g = 0; g < w.grains().size(); ++g) {
        const double x = std::clamp(w.grains().position[g].x(), 0.01, 0.03);
        EXPECT_NEAR(w.grains().temperature[g], 10.0 + 20.0 * (x - 0.01) / 0.02, 1e-9);
    }
}

TEST(MaterialAssignment, SeededDrawsMeetTheFractionsWithinOneGrain) {
    const specimen::Specimen s =
        specimen::build_specimen(specimen::square_grid(30, 30, 0.01), 5e-4);
    const std::vector<std::pair<int, double>> target = {{0, 0.379}, {1, 0.558}, {2, 0.063}};
    const auto a = specimen::assign_by_fractions(s, target, 42);
    const auto b = specimen::assign_by_fractions(s, target, 42);
    const auto c = specimen::assign_by_fractions(s, target, 43);
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
    const auto realised = specimen::realised_fractions(s, a, 3);
    for (const auto& [m, x] : target)
        EXPECT_NEAR(realised[m], x, 1.0 / 900 + 1e-12); // one grain of 900
    // the same seed gives the same specimen everywhere (SplitMix64 + Fisher–Yates are fixed
    // by definition): the first grains of seed 42, recorded once
    const std::vector<int> first(a.begin(), a.begin() + 12);
    EXPECT_EQ(first, (std::vector<int>{1, 1, 0, 1, 1, 0, 1, 1, 1, 1, 1, 1}));
}

TEST(Measurements, AffineStrainOfAHomogeneousDeformationIsExact) {
    std::vector<Vec2> ref, cur;
    Mat2 F;
    F << 1.0003, 0.0002, -0.0001, 0.9995;
    for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 4; ++j) {
            ref.emplace_back(0.1 * i, 0.1 * j);
            cur.push_back(F * ref.back() + Vec2(0.5, -0.2));
        }
    const Mat2 e = measure::affine_strain(ref, cur);
    EXPECT_NEAR(e(0, 0), 3e-4, 1e-14);
    EXPECT_NEAR(e(1, 1), -5e-4, 1e-14);
    EXPECT_NEAR(e(0, 1), 0.5e-4, 1e-14);
}

TEST(Relaxation, ReferenceForceIsTheBondForceOfAFullyConstrainedGrowth) {
    dem::Material m = thermodem::testing::test_material();
    m.thermal_expansion = 1e-5;
    dem::World w = grid_world(2, 1, 0.01, 5e-4, m);
    // one bond: k_b = M_n A / L0 with A = 0.01 m x 0.1 m, L0 = 2 r0; each face moves out by
    // α ΔT L_c by either model (Eq. 8: r − r0; homothety: (s − 1) L_c)
    const double kb = m.bond_params<dem::StrainBond>().normal_modulus * 0.01 * 0.1 / 1e-3;
    // at the reference temperature: the round-off floor, k_b × 1e-9 × (L_c,a + L_c,b)
    EXPECT_NEAR(coupling::thermal_reference_force(w), kb * coupling::kRoundOffGrowth * 0.01,
                1e-6 * kb * coupling::kRoundOffGrowth);
    w.grains().temperature = {120.0, 120.0};
    coupling::apply_thermal_expansion(w, 20.0, coupling::ExpansionModel::sweep_radius);
    EXPECT_NEAR(coupling::thermal_reference_force(w), kb * 2 * 1e-5 * 0.005 * 100.0, 1e-9 * kb);
    coupling::apply_thermal_expansion(w, 20.0, coupling::ExpansionModel::homothetic);
    EXPECT_NEAR(coupling::thermal_reference_force(w), kb * 2 * 1e-5 * 0.005 * 100.0, 1e-9 * kb);
    // a free pair relaxes to equilibrium: the ratio drops below the tolerance
    w.step();
    const coupling::RelaxationResult r = coupling::relax(w, {1e-4, 200000, 20});
    EXPECT_TRUE(r.converged);
    EXPECT_LT(r.ratio, 1e-4);
}

TEST(MaterialAssignment, GroupMaterialOverridesTheDrawnMaterials) {
    const std::string path = (std::filesystem::temp_directory_path() /
                              ("thermodem_group_material_" + std::to_string(getpid()) + ".toml"))
                                 .string();
    std::ofstream(path) << R"(
[run]
steps = 1
thickness_m = 0.01
[specimen]
type = "square_grid"
nx = 6
ny = 6
cell_size_m = 0.01
sweep_radius_m = 5e-4
material_fractions = { a = 0.5, b = 0.5 }
[[material]]
name = "a"
density_kg_m3 = 2650
contact_normal_stiffness_N_m = 1e8
bond_normal_modulus_Pa = 2e9
bond_tangential_modulus_Pa = 4e9
bond_strain_threshold = 0.02
[[material]]
name = "b"
density_kg_m3 = 2650
contact_normal_stiffness_N_m = 1e8
bond_normal_modulus_Pa = 2e9
bond_tangential_modulus_Pa = 4e9
bond_strain_threshold = 0.02
[[material]]
name = "inclusion"
density_kg_m3 = 3000
contact_normal_stiffness_N_m = 1e8
bond_normal_modulus_Pa = 2e9
bond_tangential_modulus_Pa = 4e9
bond_strain_threshold = 0.02
[[group]]
name = "centre"
select = "circle"
center_m = [0.03, 0.03]
radius_m = 0.011
material = "inclusion"
)";
    const run::PreparedWorld p = run::prepare_world(io::load_scenario(path));
    const dem::Grains& g = p.world->grains();
    int inclusion = 0, a = 0;
    for (int i = 0; i < g.size(); ++i) {
        const bool inside = (g.position[i] - Vec2(0.03, 0.03)).norm() <= 0.011;
        EXPECT_EQ(g.material[i] == 2, inside) << "grain " << i;
        inclusion += g.material[i] == 2;
        a += g.material[i] == 0;
    }
    EXPECT_EQ(inclusion, 4); // the four cells around the centre
    EXPECT_NEAR(p.material_fractions[2], 4.0 / 36.0, 1e-12);
    EXPECT_NEAR(p.material_fractions[0], a / 36.0, 1e-12);
}

TEST(DensityScaling, RaisesTheCriticalStepToTheMedianAndKeepsTheEquilibrium) {
    dem::Material m = thermodem::testing::test_material();
    m.thermal_expansion = 1e-5;
    dem::World plain = grid_world(6, 6, 0.01, 5e-4, m);
    dem::World scaled = grid_world(6, 6, 0.01, 5e-4, m);
    const std::vector<double> k = dem::grain_stiffness_bound(plain);
    std::vector<double> steps;
    for (int i = 0; i < plain.grains().size(); ++i)
        steps.push_back(std::sqrt(plain.grains().mass[i] / k[i]));
    std::vector<double> sorted = steps;
    std::sort(sorted.begin(), sorted.end());
    const double median = sorted[sorted.size() / 2];

    const dem::DensityScaling s = dem::scale_density_to_median_step(scaled);
    EXPECT_DOUBLE_EQ(s.critical_before, dem::critical_time_step(plain).critical);
    EXPECT_GT(s.critical_after, 1.5 * s.critical_before); // a square's rotation limit was 0.58x
    EXPECT_NEAR(s.critical_after, median, 1e-12 * median);
    for (int i = 0; i < plain.grains().size(); ++i) {
        EXPECT_GE(scaled.grains().mass[i], plain.grains().mass[i]);
        if (steps[i] >= median) {
            EXPECT_EQ(scaled.grains().mass[i], plain.grains().mass[i]);
        }
    }
    // a hot centre in a free specimen: self-equilibrated stresses, the same with both masses
    // up to the path dependence of the contacts' tangential springs (measured 3e-4)
    for (dem::World* w : {&plain, &scaled}) {
        w->set_time_step(0.25 * dem::critical_time_step(*w).critical);
        dem::Grains& g = w->grains();
        for (int i = 0; i < g.size(); ++i)
            g.temperature.push_back((g.position[i] - Vec2(0.03, 0.03)).norm() < 0.015 ? 220.0
                                                                                      : 20.0);
        coupling::apply_thermal_expansion(*w, 20.0, coupling::ExpansionModel::homothetic);
        w->step();
        EXPECT_TRUE(coupling::relax(*w, {1e-8, 2'000'000, 50}).converged);
    }
    double largest = 0.0, difference = 0.0;
    for (int b = 0; b < plain.bonds().size(); ++b)
        for (int q = 0; q < 2; ++q) {
            largest = std::max(largest, std::abs(plain.bonds().normal_strain[b][q]));
            difference = std::max(difference, std::abs(plain.bonds().normal_strain[b][q] -
                                                       scaled.bonds().normal_strain[b][q]));
        }
    EXPECT_GT(largest, 1e-4); // the hot centre does strain the bonds
    EXPECT_LT(difference, 1e-3 * largest) << difference / largest;
}

namespace {

/// Steady conduction along x through a bonded square grid (20 × 3 squares of 5 mm) on a
/// lattice of `per_grain` cells per grain side, 100 °C at x = 0 and 20 °C at x = 0.1 m, with
/// the bonds between columns 9 and 10 broken and columns 10… moved by `aperture` along x.
struct CrackedGrid {
    static constexpr double h = 0.005, k = 3.5, rho_cp = 2650.0 * 1015.0;
    int n;
    coupling::Lattice2D lat;
    int hot;
    dem::Grains grains;
    dem::Bonds bonds;
    int broken = 0, faces = 0;

    CrackedGrid(int per_grain, double aperture, const coupling::CrackConductance& law)
        : n(20 * per_grain),
          lat({n, 3 * per_grain, 1}, h / per_grain, {0, 0, 0},
              lbm::time_step_for_tau<lbm::D2Q5>(1.0, k / rho_cp, h / per_grain), 20.0) {
        const dem::World w = grid_world(20, 3, h, 5e-5, thermodem::testing::test_material());
        lat.set_uniform_material(k / rho_cp, rho_cp);
        hot = lat.add_condition(
            {lbm::BoundaryKind::fixed_temperature, lbm::TimeFunction::constant(100.0), "hot"});
        lat.set_side(lbm::Side::left, hot);
        lat.set_side(lbm::Side::right,
                     lat.add_condition({lbm::BoundaryKind::fixed_temperature,
                                        lbm::TimeFunction::constant(20.0), "cold"}));
        lat.finalize();
        const std::vector<int> owner = coupling::cell_owners(w.grains(), lat, 0.5 * h / per_grain);
        const coupling::CrackFaces crack_faces(w.bonds(), owner, lat);
        grains = w.grains();
        bonds = w.bonds();
        for (int b = 0; b < bonds.size(); ++b) {
            const double xa = grains.position[bonds.grain_a[b]].x();
            const double xb = grains.position[bonds.grain_b[b]].x();
            if (std::min(xa, xb) < 10 * h && std::max(xa, xb) > 10 * h) {
                bonds.broken[b] = 1;
                ++broken;
                faces += crack_faces.faces_of(b);
            }
        }
        for (int g = 0; g < grains.size(); ++g)
            if (grains.position[g].x() > 10 * h) grains.position[g].x() += aperture;
        lat.set_interfaces(crack_faces.interfaces(grains, bonds, law));
        for (long s = 0; s < 10000L * per_grain * per_grain; ++s) // 4 L²/κ
            lat.step();
    }
    double temperature(int i) const { return lat.temperature(lat.cell(i, lat.cells()[1] / 2)); }
    double jump() const {
        const int m = n / 2;
        return temperature(m - 1) + 0.5 * (temperature(m - 1) - temperature(m - 2)) -
               (temperature(m) - 0.5 * (temperature(m + 1) - temperature(m)));
    }
};

} // namespace

// A crack opened by moving the grains: its aperture measured from them, the lattice faces
// between the two columns found from the cell owners, the jump q w / k_gap (2%).
TEST(CrackConduction, OpenCrackBetweenGrainsGivesTheGapJump) {
    const coupling::CrackConductance air;
    for (int per_grain : {2, 4}) {
        const double w = 40e-6;
        const CrackedGrid grid(per_grain, w, air);
        EXPECT_EQ(grid.broken, 3);
        EXPECT_EQ(grid.faces, 3 * per_grain); // a face per lattice row
        EXPECT_EQ(grid.lat.interface_count(), 3 * per_grain);
        const double expected = grid.lat.mean_flux(grid.hot) * w / air.gap_conductivity;
        std::printf("[ measured ] %d cells per grain: jump %.5f K, q w/k_gap %.5f K\n", per_grain,
                    grid.jump(), expected);
        EXPECT_NEAR(grid.jump(), expected, 0.02 * expected);
        EXPECT_GT(expected, 3.0);
    }
}

TEST(CrackConduction, ClosedCrackConductsAsIntactRockOrByItsContactConductance) {
    const coupling::CrackConductance air;
    // the faces where the bonds left them (w = 3e-18 m, rounding): an interface of h ~ 1e16
    // W/m²K, which changes nothing a kelvin can tell
    const CrackedGrid intact(2, 0.0, air);
    const CrackedGrid pressed(2, -2e-6, air); // faces pressed 2 µm into each other: no interface
    EXPECT_EQ(pressed.lat.interface_count(), 0);
    for (int i = 0; i < intact.n; ++i)
        EXPECT_NEAR(pressed.temperature(i), intact.temperature(i), 1e-9);
    EXPECT_NEAR(intact.jump(), 0.0, 1e-9);
    coupling::CrackConductance contact = air;
    contact.contact_conductance = 2e4; // W/m²K
    const CrackedGrid closed(2, -2e-6, contact);
    const double expected = closed.lat.mean_flux(closed.hot) / 2e4;
    EXPECT_NEAR(closed.jump(), expected, 0.02 * expected);
    // an open crack's k_gap/w is capped by h_c: w = 0.1 µm gives 2.6e5 > 2e4
    const CrackedGrid narrow(2, 1e-7, contact);
    EXPECT_NEAR(narrow.jump(), narrow.lat.mean_flux(narrow.hot) / 2e4, 0.02 * expected);
}

// A crack opened as a wedge: the right grain of two bonded squares turned by θ about the lower
// end of their shared face. Each lattice face across it sees the aperture at its height,
// w(y) = y sin θ (linear between the bond's Gauss points, computed from the grains' angles,
// not from Grains::rotation, left stale here), and the factor |n·c_x| = cos(θ/2) of the
// turned normal: h = cos(θ/2) k_gap / (y θ) to O(θ).
TEST(CrackConduction, WedgeOpeningGivesEachFaceItsAperture) {
    const double h = 0.005, theta = 1e-3;
    const dem::World w = grid_world(2, 1, h, 5e-5, thermodem::testing::test_material());
    coupling::Lattice2D lat({16, 8, 1}, h / 8, {0, 0, 0}, 1.0, 20.0);
    lat.set_uniform_material(1e-6, 2e6);
    lat.finalize();
    const std::vector<int> owner = coupling::cell_owners(w.grains(), lat, 0.5 * h / 8);
    const coupling::CrackFaces faces(w.bonds(), owner, lat);
    ASSERT_EQ(w.bonds().size(), 1);
    EXPECT_EQ(faces.faces_of(0), 8);
    dem::Grains g = w.grains();
    dem::Bonds b = w.bonds();
    b.broken[0] = 1;
    const int right = g.position[0].x() > h ? 0 : 1;
    const Vec2 hinge(h, 0.0);
    g.orientation[right] = -theta; // clockwise: the top of the face opens
    g.position[right] =
        hinge + rotate(g.position[right] - hinge, std::cos(theta), -std::sin(theta));
    const coupling::CrackConductance air;
    const std::vector<lbm::InterfaceLink> links = faces.interfaces(g, b, air);
    ASSERT_EQ(links.size(), 8u);
    for (const lbm::InterfaceLink& link : links) {
        const double y = lat.centre(link.cell)[1];
        const double expected =
            std::cos(0.5 * theta) * air.gap_conductivity / (y * std::sin(theta));
        EXPECT_EQ(link.q, 1);
        EXPECT_NEAR(link.conductance, expected, 3e-3 * expected) << "face at y = " << y;
    }
}
