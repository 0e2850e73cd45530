// Test helpers: write a scenario, run it through the real coupled runner, read the results;
// or build its world and heat it through the coupling API.
#pragma once

#include "coupling/relaxation.hpp"
#include "coupling/thermal_expansion.hpp"
#include "io/scenario.hpp"
#include "run/prepared_world.hpp"
#include "thermodem/simulation.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <gtest/gtest.h>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace thermodem::testing {

using Columns = std::map<std::string, std::vector<double>>;

/// A CSV file with a header row of names, as columns of numbers.
inline Columns read_columns(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    std::vector<std::string> names;
    std::stringstream header(line);
    for (std::string name; std::getline(header, name, ',');)
        names.push_back(name);
    Columns c;
    while (std::getline(in, line)) {
        std::stringstream row(line);
        std::size_t i = 0;
        for (std::string cell; std::getline(row, cell, ',') && i < names.size(); ++i)
            c[names[i]].push_back(std::stod(cell));
    }
    return c;
}

struct RunFolder {
    nlohmann::json summary;
    Columns history;
    Columns profiles;
};

/// Writes `scenario_text` to DIR/scenario.toml under the test temp folder, runs it with
/// figures off, reads summary.json, history.csv and profiles.csv and removes the folder.
inline RunFolder run_coupled_scenario(const std::string& name, const std::string& scenario_text) {
    namespace fs = std::filesystem;
    // one folder per process: two test runs (release, sanitizer) may run at the same time
    const fs::path dir =
        fs::temp_directory_path() / ("thermodem_" + name + "_" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path file = dir / "scenario.toml";
    std::ofstream(file) << scenario_text;
    const fs::path out = dir / "run";
    RunOptions options;
    options.out_dir = out.string();
    Simulation(io::load_scenario(file.string()), options).run();
    RunFolder r;
    std::ifstream(out / "summary.json") >> r.summary;
    r.history = read_columns((out / "history.csv").string());
    r.profiles = read_columns((out / "profiles.csv").string());
    fs::remove_all(dir);
    return r;
}

/// [[group]]s bottom_row and top_row (the grains within `band_width` m of the specimen's bottom
/// and top sides), held in y and free in x (the paper's §3.2), and the modulus probe by the top
/// row: a specimen whose thermal expansion is constrained along y.
inline std::string held_rows(double band_width) {
    return fmt::format(R"(
[[group]]
name = "bottom_row"
select = "band"
side = "bottom"
width_m = {h}
[[group]]
name = "top_row"
select = "band"
side = "top"
width_m = {h}
[[boundary]]
group = "bottom_row"
velocity_y_m_s = 0.0
[[boundary]]
group = "top_row"
velocity_y_m_s = 0.0
[modulus_probe]
moving_group = "top_row"
strain = 1e-5
)",
                       fmt::arg("h", band_width));
}

/// The world of a scenario given as text (written to a temp file, read, built, removed).
inline dem::World prepared_world(const std::string& name, const std::string& text) {
    const std::string path =
        (std::filesystem::temp_directory_path() / (name + "_" + std::to_string(getpid()) + ".toml"))
            .string();
    std::ofstream(path) << text;
    dem::World world = std::move(*run::prepare_world(io::load_scenario(path)).world);
    std::filesystem::remove(path);
    return world;
}

/// Heats a prepared world uniformly from 20 °C by dT in equal increments through the coupling
/// API (homothetic expansion applied at once), relaxing to `tolerance` after each.
inline void heat_uniformly(dem::World& w, double dT, int increments = 1, double tolerance = 1e-6,
                           long max_steps = 400000) {
    w.step();
    for (int k = 1; k <= increments; ++k) {
        w.grains().temperature.assign(w.grains().size(), 20.0 + dT * k / increments);
        coupling::apply_thermal_expansion(w, 20.0, coupling::ExpansionModel::homothetic);
        const coupling::RelaxationResult r = coupling::relax(w, {tolerance, max_steps, 50});
        ASSERT_TRUE(r.converged) << "ratio " << r.ratio;
    }
}

} // namespace thermodem::testing
