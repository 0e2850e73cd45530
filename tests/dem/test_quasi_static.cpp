// Quasi-static compression of a bonded square grid between platens: a linear elastic response
// whose modulus matches the lattice's closed form and does not depend on the loading rate.
#include "io/scenario.hpp"
#include "run/prepared_world.hpp"
#include "thermodem/simulation.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

using namespace thermodem;
namespace fs = std::filesystem;

namespace {

constexpr int nx = 6, ny = 12;
constexpr double h = 0.01, r = 2e-4, t = 0.1, kn = 1e8, kp = 1e11, mn = 2e9;

nlohmann::json compress(double speed, const std::string& name) {
    const double strain = 2e-4;
    const double dt = 5e-8;
    const long steps = static_cast<long>(strain * ny * h / (speed * dt));
    const std::string text =
        fmt::format(R"(
[run]
time_step_s = {dt}
steps = {steps}
output_interval_steps = {interval}
thickness_m = {t}
[specimen]
type = "square_grid"
nx = {nx}
ny = {ny}
cell_size_m = {h}
sweep_radius_m = {r}
[[material]]
name = "rock"
density_kg_m3 = 2650
contact_normal_stiffness_N_m = {kn}
friction_coefficient = 0.0
bond_normal_modulus_Pa = {mn}
bond_tangential_modulus_Pa = 1e9
bond_strain_threshold = 1.0
[mechanics]
local_damping = 0.7
[[platen]]
name = "bottom"
side = "bottom"
speed_m_s = 0.0
normal_stiffness_N_m = {kp}
[[platen]]
name = "top"
side = "top"
speed_m_s = {speed}
normal_stiffness_N_m = {kp}
[output]
figures = false
)",
                    fmt::arg("dt", dt), fmt::arg("steps", steps), fmt::arg("interval", steps / 50),
                    fmt::arg("t", t), fmt::arg("nx", nx), fmt::arg("ny", ny), fmt::arg("h", h),
                    fmt::arg("r", r), fmt::arg("kn", kn), fmt::arg("mn", mn), fmt::arg("kp", kp),
                    fmt::arg("speed", speed));
    // one folder per process (a release and a sanitizer test run may overlap), removed after
    const fs::path dir =
        fs::temp_directory_path() / ("thermodem_qs_" + name + "_" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path file = dir / "scenario.toml";
    std::ofstream(file) << text;
    const io::Scenario sc = io::load_scenario(file.string());
    RunOptions options;
    options.out_dir = (dir / "out").string();
    EXPECT_EQ(Simulation(sc, options).run(), 0);
    nlohmann::json summary = nlohmann::json::parse(std::ifstream(dir / "out" / "summary.json"));
    fs::remove_all(dir);
    return summary;
}

} // namespace

TEST(QuasiStaticCompression, ModulusMatchesTheLatticeAndIsRateIndependent) {
    // Each face: bond stiffness M_n h t / (2r) in parallel with four vertex–core contacts;
    // each column: ny − 1 faces and two platen contacts (two vertices each) in series.
    const double face = mn * h * t / (2 * r) + 4 * kn;
    const double column = 1.0 / ((ny - 1) / face + 2.0 / (2 * kp));
    const double expected = column * nx * (ny * h) / (nx * h * t);
    // 0.005 m/s loads the 12 cm column over ~45 wave transits; halving it must not matter.
    const nlohmann::json fast = compress(0.005, "fast");
    const nlohmann::json slow = compress(0.0025, "slow");
    const double e_fast = fast["youngs_modulus_Pa"], e_slow = slow["youngs_modulus_Pa"];
    EXPECT_NEAR(e_slow, expected, 0.02 * expected);
    EXPECT_NEAR(e_fast, e_slow, 0.02 * e_slow);
    EXPECT_EQ(slow["bonds_broken"], 0);
}
