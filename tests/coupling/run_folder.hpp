// Test helper: write a scenario, run it through the real coupled runner, read the results.
#pragma once

#include "app/coupled_run.hpp"
#include "io/scenario.hpp"

#include <filesystem>
#include <fstream>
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
    app::run_coupled(io::load_scenario(file.string()), {out.string(), 0, false, false});
    RunFolder r;
    std::ifstream(out / "summary.json") >> r.summary;
    r.history = read_columns((out / "history.csv").string());
    r.profiles = read_columns((out / "profiles.csv").string());
    fs::remove_all(dir);
    return r;
}

} // namespace thermodem::testing
