// Scenario reading: values, defaults, and the error for each class of bad input.
#include "common/errors.hpp"
#include "io/plausibility.hpp"
#include "io/scenario.hpp"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>

using namespace thermodem;

namespace {
/// A file named after the running test (ctest runs tests in parallel processes).
std::string write(const std::string& name, const std::string& text) {
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    const auto path = std::filesystem::temp_directory_path() / (test + "_" + name);
    std::ofstream(path) << text;
    return path.string();
}
const char* kMinimal = R"(
[run]
steps = 10
thickness_m = 0.1
[specimen]
type = "square_grid"
nx = 2
ny = 3
cell_size_m = 0.01
sweep_radius_m = 1e-4
[[material]]
name = "rock"
density_kg_m3 = 2650
contact_normal_stiffness_N_m = 1e8
bond_normal_modulus_Pa = 2e9
bond_tangential_modulus_Pa = 1e9
bond_strain_threshold = 0.02
)";
std::string error_of(const std::string& text) {
    try {
        io::load_scenario(write("thermodem_bad.toml", text));
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}
} // namespace

TEST(Scenario, ReadsValuesAndDefaults) {
    const io::Scenario sc = io::load_scenario(write("thermodem_ok.toml", kMinimal));
    EXPECT_EQ(sc.steps, 10);
    EXPECT_EQ(sc.specimen.nx, 2);
    EXPECT_EQ(sc.specimen.material, "rock");
    EXPECT_DOUBLE_EQ(
        sc.materials[0].contact_params<dem::LinearSpringContact>().tangential_stiffness,
        1e8); // defaults to K_n
    EXPECT_DOUBLE_EQ(sc.local_damping, 0.7);
    EXPECT_FALSE(sc.time_step.has_value());
}

TEST(Scenario, UnknownKeyNamesTheTableAndTheAllowedKeys) {
    const std::string e = error_of(std::string(kMinimal) + "[mechanics]\nlocal_dampng = 0.5\n");
    EXPECT_NE(e.find("[mechanics] local_dampng: unknown key; allowed here:"), std::string::npos)
        << e;
    EXPECT_NE(e.find("local_damping"), std::string::npos) << e;
}

TEST(Scenario, WrongTypeAndOutOfRange) {
    std::string text = kMinimal;
    text.replace(text.find("steps = 10"), 10, "steps = \"ten\"");
    EXPECT_NE(error_of(text).find("[run] steps: expected an integer, got a string"),
              std::string::npos);
    text = kMinimal;
    text.replace(text.find("density_kg_m3 = 2650"), 20, "density_kg_m3 = -1");
    EXPECT_NE(error_of(text).find("density_kg_m3: must be > 0, got -1"), std::string::npos)
        << error_of(text);
}

TEST(Scenario, SyntaxErrorGivesLineAndColumn) {
    const std::string e = error_of("[run\nsteps = 1\n");
    EXPECT_NE(e.find("thermodem_bad.toml:1:"), std::string::npos) << e;
    EXPECT_NE(e.find("TOML syntax error"), std::string::npos) << e;
}

TEST(Scenario, CoupledKeysAndTheirDefaults) {
    const std::string text = std::string(kMinimal) + R"(
thermal_expansion_per_K = 7.7e-6
[[material]]
name = "mica"
density_kg_m3 = 2800
contact_normal_stiffness_N_m = 1e8
bond_normal_modulus_Pa = 2e9
bond_tangential_modulus_Pa = 1e9
bond_strain_threshold = 0.02
thermal_expansion_per_K = 3e-6
[heating]
initial_temperature_C = 20
final_temperature_C = 220
[coupling]
increments = 7
[[group]]
name = "top"
select = "band"
side = "top"
width_m = 0.005
material = "mica"
[[boundary]]
group = "top"
velocity_y_m_s = 0.0
[modulus_probe]
moving_group = "top"
)";
    const io::Scenario sc = io::load_scenario(write("coupled.toml", text));
    ASSERT_TRUE(io::is_coupled(sc));
    EXPECT_EQ(sc.materials[0].thermal_expansion, 7.7e-6);
    EXPECT_EQ(sc.materials[0].conductivity, 0.0); // not needed without [thermal]
    EXPECT_EQ(sc.heating->final_temperature, 220.0);
    EXPECT_EQ(sc.heating->duration, 1.0);
    EXPECT_EQ(sc.coupling->mode, io::CouplingMode::quasi_static);
    EXPECT_EQ(sc.coupling->increments, 7);
    EXPECT_EQ(sc.coupling->relax_tolerance, 1e-5);
    EXPECT_EQ(sc.coupling->expansion_ramp_steps, 200);
    EXPECT_EQ(sc.steps, 10); // in a coupled run `steps` only caps the DEM steps
    ASSERT_EQ(sc.group_materials.size(), 1u);
    EXPECT_EQ(sc.group_materials[0].second, "mica");
    EXPECT_EQ(sc.modulus_probe->axis, 1);
    EXPECT_EQ(sc.modulus_probe->strain, 1e-5);
}

TEST(Scenario, MaterialFractionsAreReadInFileOrder) {
    std::string text = kMinimal;
    text.replace(text.find("sweep_radius_m = 1e-4"), 21,
                 "sweep_radius_m = 1e-4\nmaterial_fractions = { rock = 0.25, other = 0.75 }");
    text += R"(
[[material]]
name = "other"
density_kg_m3 = 2650
contact_normal_stiffness_N_m = 1e8
bond_normal_modulus_Pa = 2e9
bond_tangential_modulus_Pa = 1e9
bond_strain_threshold = 0.02
)";
    const io::Scenario sc = io::load_scenario(write("fractions.toml", text));
    ASSERT_EQ(sc.specimen.material_fractions.size(), 2u);
    double sum = 0.0;
    for (const auto& [name, x] : sc.specimen.material_fractions) {
        sum += x;
        EXPECT_EQ(x, name == "rock" ? 0.25 : 0.75);
    }
    EXPECT_EQ(sum, 1.0);
    EXPECT_FALSE(io::is_coupled(sc));
}

// Plausibility warnings (io/plausibility.hpp): unit slips are named, silenced key by key.
TEST(Plausibility, NamesUnitSlipsAndSilencesThemByKey) {
    io::Scenario sc = io::load_scenario(write("plausible.toml", kMinimal));
    const Vec2 lower(0, 0), upper(0.02, 0.03);
    EXPECT_TRUE(io::plausibility_warnings(sc, lower, upper).empty());
    // a 20 x 30 km "specimen" (sizes in mm read as m, squared), a density in g/cm³
    sc.materials[0].density = 2.65;
    const std::vector<std::string> w = io::plausibility_warnings(sc, lower, 1e6 * upper);
    ASSERT_EQ(w.size(), 2u);
    EXPECT_NE(w[0].find("specimen.cell_size_m: the specimen spans 20000 x 30000 m"),
              std::string::npos)
        << w[0];
    EXPECT_NE(w[1].find("material.density_kg_m3: material 'rock': 2.65 kg/m3"), std::string::npos)
        << w[1];
    // room temperature in kelvin, and a furnace beyond 1500 °C
    sc.heating = io::HeatingSpec{293.15, 1800.0, 1.0};
    sc.silenced_warnings = {"material.density_kg_m3", "specimen.cell_size_m"};
    const std::vector<std::string> t = io::plausibility_warnings(sc, lower, 1e6 * upper);
    ASSERT_EQ(t.size(), 2u);
    EXPECT_NE(t[0].find("heating.initial_temperature_C: 293.15 C: room temperature in kelvin?"),
              std::string::npos)
        << t[0];
    EXPECT_NE(t[1].find("heating.final_temperature_C: 1800 C is outside -100 to 1500 C"),
              std::string::npos)
        << t[1];
}

TEST(Plausibility, UnknownSilencedKeyIsAnError) {
    std::string text = kMinimal;
    text.replace(text.find("steps = 10"), 10, "steps = 10\nsilence_warnings = [\"density\"]");
    const std::string e = error_of(text);
    EXPECT_NE(e.find("[run] silence_warnings: 'density' names no warning (allowed: "),
              std::string::npos)
        << e;
}
