// Thermal expansion on irregular grains (homothetic expansion, coupling/thermal_expansion.hpp),
// checked against truth on every kind of tessellation thermodem builds:
// - free uniform heating of one material is stress-free, with strain α ΔT (Eq. 17);
// - constrained heating gives σ = α ΔT E, E measured on the same specimen (Eq. 18);
// - a bimetal strip bends with Timoshenko's curvature (1925);
// - a circular inclusion of another α carries the plane-stress Eshelby stress.
// The paper's Eq. 8 (sweep radius only) fails the first two on triangles and Voronoi cells
// (docs/validation.md, "Thermal expansion on irregular grains").
#include "coupling/run_folder.hpp"
#include "measure/measurements.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <gtest/gtest.h>

using namespace thermodem;
using thermodem::testing::heat_uniformly;
using thermodem::testing::prepared_world;
using thermodem::testing::run_coupled_scenario;

namespace {

constexpr double kAlpha = 7.7e-6; // 1/K, the granite examples

/// A [[material]] of the calibrated granite (examples/granite_ucs_triangles.toml) with
/// expansion α. `contact_stiffness` K_n = K_t (N/m); `breakable` false: thresholds of 1e3.
std::string granite(const std::string& name, double alpha, double contact_stiffness = 1e9,
                    bool breakable = true) {
    return fmt::format(R"(
[[material]]
name = "{}"
density_kg_m3 = 2650
contact_normal_stiffness_N_m = {k}
contact_tangential_stiffness_N_m = {k}
friction_coefficient = 0.5
bond_normal_modulus_Pa = 1.587e9
bond_tangential_modulus_Pa = 1.587e9
bond_strain_threshold = {}
bond_shear_strain_threshold = {}
thermal_expansion_per_K = {}
)",
                       name, breakable ? 0.01153 : 1e3, breakable ? 0.05316 : 1e3, alpha,
                       fmt::arg("k", contact_stiffness));
}

const std::string kMechanics = R"(
[mechanics]
bond_law = "tension_shear"
local_damping = 0.7
)";

/// [run] and [specimen] of a 12 cm x 18 cm specimen (1 cm grains, r0 = 1% of the grain size).
struct Tessellation {
    const char* name;
    std::string specimen; ///< the [specimen] keys but sweep radius and material
    bool hole = false;    ///< a hole: the mean stress over the grains is not the section's
};

std::string specimen_toml(const Tessellation& t, const std::string& material = "granite") {
    return fmt::format("[run]\nthickness_m = 0.1\n[specimen]\n{}\nsweep_radius_m = 1e-4\n"
                       "material = \"{}\"\n",
                       t.specimen, material);
}

std::vector<Tessellation> tessellations() {
    const std::string rectangle = "shape = \"rectangle\"\nwidth_m = 0.12\nheight_m = 0.18\n";
    return {
        {"triangles", "type = \"triangle_mesh\"\n" + rectangle + "element_size_m = 0.01"},
        {"voronoi", "type = \"voronoi\"\n" + rectangle + "grain_size_m = 0.01"},
        {"voronoi_lloyd3",
         "type = \"voronoi\"\n" + rectangle + "grain_size_m = 0.01\nlloyd_iterations = 3"},
        // the borehole examples' mesh, on a 12 cm square (refined toward the hole)
        {"borehole_mesh",
         "type = \"triangle_mesh\"\nshape = \"square_with_hole\"\nside_m = 0.12\n"
         "hole_radius_m = 0.01575\nelement_size_m = 0.01",
         true},
        // unstructured quadrangles (tests/data/quads_12x18cm.geo)
        {"quad_msh", fmt::format("type = \"mesh_file\"\npath = \"{}/quads_12x18cm.msh\"",
                                 THERMODEM_TEST_DATA_DIR)},
    };
}

/// Uniform heating from 20 °C: `increments` of `step` °C each, relaxed to 1e-6.
std::string heating(double step, int increments) {
    return fmt::format(R"(
[heating]
initial_temperature_C = 20
final_temperature_C = {}
[coupling]
increments = {}
expansion_ramp_steps = 1000
relax_tolerance = 1e-6
relax_max_steps = 400000
)",
                       20.0 + step * increments, increments);
}

/// Bottom and top rows held in y (free in x), and the modulus probe by the top row.
const std::string kHeldRows = thermodem::testing::held_rows(0.004);

struct Constrained {
    double modulus, sigma_love_weber, sigma_reaction, sigma_lateral;
};

/// Constrained heating by 200 °C: E of the probe and the stresses after heating. The granite's
/// contacts are made soft (K_n = 1e7 N/m) and its bonds unbreakable, so that the specimen is
/// linear elastic: contacts between bonded grains only push, and with the calibrated K_n = 1e9
/// N/m more vertex pairs press as the compression grows (the secant modulus at α ΔT = 1.54e-3 is
/// 5% above the probe's at 1e-5 on the triangles), and at σ ≈ 160 MPa Voronoi cells start to fail
/// in shear.
Constrained heat_held_rows(const Tessellation& t) {
    const auto run = run_coupled_scenario(
        std::string("held_") + t.name, specimen_toml(t) + granite("granite", kAlpha, 1e7, false) +
                                           kMechanics + heating(100.0, 2) + kHeldRows);
    EXPECT_EQ(run.summary.at("bonds_broken"), 0);
    const double width = 0.12, thickness = 0.1;
    return {run.summary.at("youngs_modulus_Pa"), -run.history.at("stress_yy_Pa").back(),
            run.history.at("boundary_top_row_force_y_N").back() / (width * thickness),
            -run.history.at("stress_xx_Pa").back()};
}

class ExpansionOn : public ::testing::TestWithParam<Tessellation> {};

} // namespace

// The specimen held in y and heated by 200 °C: σ_y = α ΔT E within 2% (Love–Weber and boundary
// reaction), σ_x = 0, E measured by the probe on the same specimen. Then the calibrated granite
// free, heated by 200 °C and by 1000 °C: the largest grain stress is below 1e-4 of α ΔT E, no
// bond breaks, and the strain of the grain centres (affine fit) is α ΔT within 0.1%.
TEST_P(ExpansionOn, FreeHeatingIsStressFreeAndConstrainedHeatingGivesAlphaDeltaTE) {
    const Tessellation& t = GetParam();
    const Constrained held = heat_held_rows(t);
    const double E = held.modulus, expected = kAlpha * 200.0 * E;
    std::printf("[ measured ] %s held: E = %.4g GPa; sigma_y %.5g Pa (Love-Weber) %.5g Pa "
                "(reaction), alpha dT E = %.5g Pa; sigma_x %.3g Pa\n",
                t.name, E / 1e9, held.sigma_love_weber, held.sigma_reaction, expected,
                held.sigma_lateral);
    EXPECT_GT(E, 20e9); // 46 GPa on 1 cm triangles (the calibrated contacts add 27%)
    EXPECT_LT(E, 120e9);
    // around a hole each section carries the reaction over less material
    if (!t.hole) {
        EXPECT_NEAR(held.sigma_love_weber, expected, 0.02 * expected);
    }
    EXPECT_NEAR(held.sigma_reaction, expected, 0.02 * expected);
    EXPECT_LT(std::abs(held.sigma_lateral), 0.02 * expected);

    // 10 increments of 100 °C: rows 2 and 10 are ΔT = 200 and 1000 °C
    const auto run = run_coupled_scenario(std::string("free_") + t.name,
                                          specimen_toml(t) + granite("granite", kAlpha) +
                                              kMechanics + heating(100.0, 10));
    EXPECT_EQ(run.summary.at("bonds_broken"), 0);
    EXPECT_EQ(run.summary.at("increments_not_in_equilibrium"), 0);
    for (std::size_t row : {2u, 10u}) {
        const double dT = run.history.at("temperature_mean_C")[row] - 20.0;
        const double strain = kAlpha * dT;
        const double sigma = run.history.at("grain_stress_max_Pa")[row];
        const double exx = run.history.at("strain_xx")[row];
        const double eyy = run.history.at("strain_yy")[row];
        const double exy = run.history.at("strain_xy")[row];
        std::printf("[ measured ] %s free, dT %.0f: largest grain stress %.3g Pa = %.2e of "
                    "alpha dT E; strain x %.7e y %.7e xy %.1e (alpha dT %.7e)\n",
                    t.name, dT, sigma, sigma / (strain * E), exx, eyy, exy, strain);
        EXPECT_NEAR(dT, 100.0 * row, 1e-9);
        EXPECT_LT(sigma, 1e-4 * strain * E);
        EXPECT_NEAR(exx, strain, 1e-3 * strain);
        EXPECT_NEAR(eyy, strain, 1e-3 * strain);
        EXPECT_LT(std::abs(exy), 1e-3 * strain);
    }
}

INSTANTIATE_TEST_SUITE_P(Tessellations, ExpansionOn, ::testing::ValuesIn(tessellations()),
                         [](const auto& info) { return std::string(info.param.name); });

// The paper's Eq. 8 (sweep radius only) on the same free specimens, heated by 200 °C: the
// stress it leaves is what homothetic expansion removes (and the test above can fail).
class SweepRadiusExpansionOn : public ::testing::TestWithParam<Tessellation> {};

TEST_P(SweepRadiusExpansionOn, LeavesStressInAFreeSpecimen) {
    const Tessellation& t = GetParam();
    std::string heat = heating(100.0, 2);
    heat.replace(heat.find("[coupling]"), 10, "[coupling]\nexpansion = \"sweep_radius\"");
    const auto run =
        run_coupled_scenario(std::string("free_eq8_") + t.name,
                             specimen_toml(t) + granite("granite", kAlpha) + kMechanics + heat);
    const double sigma = run.history.at("grain_stress_max_Pa").back();
    const double bonds = run.summary.at("bonds");
    const double strain = kAlpha * 200.0;
    std::printf("[ measured ] Eq. 8, %s free, dT 200: largest grain stress %.3g Pa; %d of %.0f "
                "bonds broken; strain x %+.2e y %+.2e relative to alpha dT\n",
                t.name, sigma, static_cast<int>(run.summary.at("bonds_broken")), bonds,
                run.history.at("strain_xx").back() / strain - 1.0,
                run.history.at("strain_yy").back() / strain - 1.0);
    EXPECT_GT(sigma, 1e6); // 6.7 to 14 MPa measured (the tensile strength is 9.3 MPa)
}

INSTANTIATE_TEST_SUITE_P(Tessellations, SweepRadiusExpansionOn,
                         ::testing::ValuesIn(tessellations()),
                         [](const auto& info) { return std::string(info.param.name); });

namespace {

/// Least-squares fit of f(X, Y) = Σ c_k φ_k(X, Y) over the given points; returns c.
Eigen::VectorXd fit(const std::vector<Eigen::VectorXd>& basis, const std::vector<double>& value) {
    const Eigen::Index n = static_cast<Eigen::Index>(value.size());
    Eigen::MatrixXd A(n, basis.front().size());
    Eigen::VectorXd b(n);
    for (Eigen::Index i = 0; i < n; ++i) {
        A.row(i) = basis[i].transpose();
        b(i) = value[i];
    }
    return A.colPivHouseholderQr().solve(b);
}

/// A strip of length L and height h, lower half α, upper half 2α (equal moduli). Contacts are
/// soft (K_n = 1e7 N/m, 1/800 of a face's bond stiffness) so that the strip is linear elastic:
/// contacts only push, which would make its compressed fibres stiffer than its stretched ones.
std::string bimetal(const std::string& specimen, double h) {
    return "[run]\nthickness_m = 0.1\n[specimen]\n" + specimen +
           "\nsweep_radius_m = 5e-5\nmaterial = \"low\"\n" + granite("low", kAlpha, 1e7, false) +
           granite("high", 2.0 * kAlpha, 1e7, false) + kMechanics + heating(200.0, 1) +
           fmt::format(R"(
[[group]]
name = "upper_layer"
select = "box"
min_m = [-1.0, {}]
max_m = [1.0, 1.0]
material = "high"
)",
                       0.5 * h);
}

/// Curvature of the strip's middle half from the grain displacements: u_y fitted by
/// c0 + c1 X + c2 X² + c3 Y + c4 Y² + c5 X Y over the grains with |X − L/2| < L/4, κ = 2 c2.
double strip_curvature(const dem::World& w, const std::vector<Vec2>& reference, double length) {
    std::vector<Eigen::VectorXd> basis;
    std::vector<double> uy;
    for (int g = 0; g < w.grains().size(); ++g) {
        const double X = reference[g].x() - 0.5 * length, Y = reference[g].y();
        if (std::abs(X) > 0.25 * length) continue;
        Eigen::VectorXd phi(6);
        phi << 1.0, X, X * X, Y, Y * Y, X * Y;
        basis.push_back(phi);
        uy.push_back(w.grains().position[g].y() - reference[g].y());
    }
    return 2.0 * fit(basis, uy)(2);
}

void check_bimetal(const std::string& name, const std::string& specimen) {
    const double length = 0.4, h = 0.04, dT = 200.0;
    dem::World w = prepared_world(name, bimetal(specimen, h));
    const std::vector<Vec2> reference = w.grains().position;
    heat_uniformly(w, dT, 1, 1e-7, 2'000'000);
    // Timoshenko (1925), equal thicknesses and moduli: κ = 6 Δα ΔT (1+m)² / (h (3 (1+m)² +
    // (1+mn)(m² + 1/(mn)))) with m = n = 1, i.e. 1.5 Δα ΔT / h, bending toward the layer that
    // expands less (u_y'' < 0 with the hotter-expanding layer on top).
    const double expected = 1.5 * kAlpha * dT / h;
    const double kappa = -strip_curvature(w, reference, length);
    std::printf("[ measured ] bimetal %s (%d grains): curvature %.5g 1/m, Timoshenko %.5g 1/m "
                "(%.2f%%)\n",
                name.c_str(), w.grains().size(), kappa, expected, 100.0 * (kappa / expected - 1.0));
    EXPECT_EQ(w.bonds_intact(), w.bonds().size());
    EXPECT_NEAR(kappa, expected, 0.03 * expected);
}

} // namespace

// A 40 cm x 4 cm strip of two bonded layers (α and 2α), heated by 200 °C, on squares and on
// triangles: the curvature of its middle half is Timoshenko's within 3%.
TEST(Bimetal, StripOfSquaresBendsWithTimoshenkosCurvature) {
    check_bimetal("squares", "type = \"square_grid\"\nnx = 80\nny = 8\ncell_size_m = 0.005");
}

TEST(Bimetal, StripOfTrianglesBendsWithTimoshenkosCurvature) {
    check_bimetal("triangles", "type = \"triangle_mesh\"\nshape = \"rectangle\"\nwidth_m = 0.4\n"
                               "height_m = 0.04\nelement_size_m = 0.005");
}

namespace {

const std::string kVoronoiDisc = "type = \"voronoi\"\nshape = \"disc\"\nradius_m = 0.2\n"
                                 "grain_size_m = 0.01\nlloyd_iterations = 3";

} // namespace

// A circular inclusion (radius a = 5 cm, 5 grain sizes, expansion 2α) in a free Voronoi disc
// (radius b = 20 cm, α), heated uniformly by 200 °C, equal moduli. Plane stress, Eshelby's
// inclusion in a free disc: the inclusion's stress is uniform and hydrostatic,
//   σ = −E ε* (1 − a²/b²) / 2,   ε* = Δα ΔT,
// whatever ν. E is measured by the held-rows probe on a 12 x 18 cm rectangle of the same
// Voronoi cells and material. Checked: the mean stress of the grains within 0.7 a, within 5%.
TEST(CircularInclusion, CarriesTheEshelbyStressOfAFreeDisc) {
    const Tessellation rectangle{"voronoi_lloyd3_soft", tessellations()[2].specimen};
    const auto probe =
        run_coupled_scenario("inclusion_modulus", specimen_toml(rectangle, "matrix") +
                                                      granite("matrix", kAlpha, 1e7, false) +
                                                      kMechanics + heating(100.0, 1) + kHeldRows);
    const double E = probe.summary.at("youngs_modulus_Pa");

    const double a = 0.05, dT = 200.0;
    dem::World w = prepared_world(
        "inclusion", "[run]\nthickness_m = 0.1\n[specimen]\n" + kVoronoiDisc +
                         "\nsweep_radius_m = 1e-4\nmaterial = \"matrix\"\n" +
                         granite("matrix", kAlpha, 1e7, false) +
                         granite("inclusion", 2.0 * kAlpha, 1e7, false) + kMechanics +
                         heating(200.0, 1) +
                         fmt::format("[[group]]\nname = \"inclusion\"\nselect = \"circle\"\n"
                                     "center_m = [0.0, 0.0]\nradius_m = {}\nmaterial = "
                                     "\"inclusion\"\n",
                                     a));
    // the inclusion's and the disc's radii as their areas give them
    const dem::Grains& g = w.grains();
    double inclusion_area = 0.0, disc_area = 0.0;
    for (int i = 0; i < g.size(); ++i) {
        disc_area += g.cell_area[i];
        if (g.material[i] == 1) inclusion_area += g.cell_area[i];
    }
    const double a_eff = std::sqrt(inclusion_area / M_PI), b_eff = std::sqrt(disc_area / M_PI);
    heat_uniformly(w, dT, 1, 1e-7, 2'000'000);

    const std::vector<Mat2> sigma = measure::grain_stresses(w);
    Mat2 mean = Mat2::Zero();
    double area = 0.0;
    for (int i = 0; i < g.size(); ++i)
        if (g.position[i].norm() < 0.7 * a) {
            mean += g.cell_area[i] * sigma[i];
            area += g.cell_area[i];
        }
    mean /= area;
    const double expected = -0.5 * E * kAlpha * dT * (1.0 - a_eff * a_eff / (b_eff * b_eff));
    std::printf("[ measured ] inclusion a = %.4g m in b = %.4g m (%d grains), E = %.4g GPa: "
                "sigma_xx %.5g, sigma_yy %.5g, sigma_xy %.3g Pa; Eshelby %.5g Pa\n",
                a_eff, b_eff, g.size(), E / 1e9, mean(0, 0), mean(1, 1), mean(0, 1), expected);
    EXPECT_EQ(w.bonds_intact(), w.bonds().size());
    EXPECT_NEAR(mean(0, 0), expected, 0.05 * std::abs(expected));
    EXPECT_NEAR(mean(1, 1), expected, 0.05 * std::abs(expected));
    EXPECT_LT(std::abs(mean(0, 1)), 0.05 * std::abs(expected));
}
