// The library's run API: output observers see exactly the rows history.csv gets; run_until
// stops where its rule says and leaves the run resumable.
#include "thermodem/simulation.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <unistd.h>

using namespace thermodem;
namespace fs = std::filesystem;

namespace {

/// 16 bonded squares squeezed by a platen: 200 steps, a history row every 20.
const char* kGridScenario = R"(
[run]
steps = 200
output_interval_steps = 20
vtk_interval_steps = 50
thickness_m = 0.1
[specimen]
type = "square_grid"
nx = 4
ny = 4
cell_size_m = 0.01
sweep_radius_m = 2e-4
[[material]]
name = "rock"
density_kg_m3 = 2650
contact_normal_stiffness_N_m = 1e8
bond_normal_modulus_Pa = 2e9
bond_tangential_modulus_Pa = 1e9
bond_strain_threshold = 0.01
[[platen]]
name = "bottom"
side = "bottom"
speed_m_s = 0.0
[[platen]]
name = "top"
side = "top"
speed_m_s = 0.05
[output]
figures = false
)";

/// A folder of this process, removed at the end of the test.
struct TempFolder {
    explicit TempFolder(const std::string& name)
        : path(fs::temp_directory_path() /
               fmt::format("thermodem_api_{}_{}", name, static_cast<long>(getpid()))) {
        fs::remove_all(path);
    }
    ~TempFolder() { fs::remove_all(path); }
    fs::path path;
};

/// Everything an observer is given, kept.
class Recorder final : public OutputObserver {
  public:
    void history_opened(const std::string& out_dir, const std::vector<std::string>& cols) override {
        opened_in = out_dir;
        columns = cols;
    }
    void history_row(const HistoryRow& row) override {
        rows.push_back(row.values);
        steps.push_back(row["step"]);
        had_world = had_world && row.world != nullptr;
        if (row.world) world_steps.push_back(row.world->step_count());
    }
    void snapshot(const SnapshotEvent& e) override {
        snapshot_times.push_back(e.time);
        snapshot_files.push_back(fs::exists(
            fs::path(e.out_dir) / fmt::format("grains_{:06d}.vtu", snapshot_files.size())));
    }
    void run_finished(const std::string&, StopReason reason) override {
        finished = true;
        stop = reason;
    }
    std::string opened_in;
    std::vector<std::string> columns;
    std::vector<std::vector<double>> rows;
    std::vector<double> steps;
    std::vector<long> world_steps;
    std::vector<double> snapshot_times;
    std::vector<bool> snapshot_files; ///< the run's own VTK file of it was there
    bool had_world = true;
    bool finished = false;
    StopReason stop = StopReason::running;
};

std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> out;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');)
        out.push_back(cell);
    return out;
}

} // namespace

TEST(OutputObserver, SeesEveryHistoryRowWithTheWorld) {
    TempFolder dir("rows");
    RunOptions options;
    options.out_dir = (dir.path / "out").string();
    Recorder recorder;
    Simulation sim =
        Simulation::from_toml(kGridScenario, (dir.path / "grid.toml").string(), options);
    sim.add_output(recorder);
    EXPECT_EQ(sim.run(), 0);

    std::ifstream csv(dir.path / "out" / "history.csv");
    std::string line;
    std::getline(csv, line);
    EXPECT_EQ(split(line), recorder.columns);
    EXPECT_EQ(recorder.opened_in, options.out_dir);
    std::size_t n = 0;
    for (; std::getline(csv, line); ++n) {
        ASSERT_LT(n, recorder.rows.size());
        const std::vector<std::string> cells = split(line);
        ASSERT_EQ(cells.size(), recorder.rows[n].size());
        for (std::size_t c = 0; c < cells.size(); ++c) // the file round-trips the doubles
            EXPECT_EQ(std::stod(cells[c]), recorder.rows[n][c])
                << recorder.columns[c] << " row " << n;
    }
    EXPECT_EQ(n, recorder.rows.size());
    // the first step's state, then every 20 steps to the last
    ASSERT_EQ(recorder.steps.size(), 11u);
    for (std::size_t k = 0; k < recorder.steps.size(); ++k)
        EXPECT_EQ(recorder.steps[k], k == 0 ? 1.0 : 20.0 * k);
    EXPECT_TRUE(recorder.had_world);
    for (std::size_t k = 0; k < recorder.steps.size(); ++k)
        EXPECT_EQ(recorder.world_steps[k], static_cast<long>(recorder.steps[k]));
    EXPECT_TRUE(recorder.finished);
    EXPECT_EQ(recorder.stop, StopReason::steps);
    // one snapshot per VTK file of the series, at its time, after the file was written
    std::ifstream pvd(dir.path / "out" / "series.pvd");
    std::vector<double> pvd_times;
    for (std::string l; std::getline(pvd, l);)
        if (const auto at = l.find("timestep=\"");
            at != std::string::npos && l.find("grains_") != std::string::npos)
            pvd_times.push_back(std::stod(l.substr(at + 10)));
    EXPECT_EQ(pvd_times.size(), 5u); // steps 1, 50, 100, 150, 200
    ASSERT_EQ(recorder.snapshot_times.size(), pvd_times.size());
    for (std::size_t k = 0; k < pvd_times.size(); ++k)
        EXPECT_NEAR(recorder.snapshot_times[k], pvd_times[k], 1e-9 * pvd_times.back());
    EXPECT_EQ(recorder.snapshot_files, std::vector<bool>(pvd_times.size(), true));
}

namespace {
/// A checkpoint every 30 DEM steps, whatever the scenario says.
class Every30Steps final : public CheckpointPolicy {
  public:
    bool due(long steps_since, double) override { return steps_since >= 30; }
};
} // namespace

TEST(CheckpointPolicy, ReplacesTheScenariosCadence) {
    TempFolder dir("policy");
    RunOptions options;
    options.out_dir = (dir.path / "out").string();
    Every30Steps policy;
    options.checkpoint_policy = &policy;
    Simulation sim =
        Simulation::from_toml(kGridScenario, (dir.path / "grid.toml").string(), options);
    EXPECT_EQ(sim.run(), 0);
    std::ifstream log(dir.path / "out" / "run.log");
    std::vector<long> at;
    for (std::string l; std::getline(log, l);)
        if (const auto k = l.find("checkpoint at step "); k != std::string::npos)
            at.push_back(std::stol(l.substr(k + 19)));
    EXPECT_EQ(at, (std::vector<long>{30, 60, 90, 120, 150, 180, 200})); // and the final one
}

TEST(OutputObserver, UnknownColumnNamesTheColumns) {
    const std::string dir = "out", name = "a";
    const std::vector<std::string> columns = {"step", "time_s"};
    const std::vector<double> values = {1.0, 2.0};
    const HistoryRow row{dir, columns, values, nullptr};
    EXPECT_EQ(row["time_s"], 2.0);
    try {
        (void)row["stress"];
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("no column 'stress'; its columns: step, time_s"),
                  std::string::npos)
            << e.what();
    }
}

TEST(Simulation, AddOutputAfterStartIsRefused) {
    TempFolder dir("late");
    RunOptions options;
    options.out_dir = (dir.path / "out").string();
    Simulation sim =
        Simulation::from_toml(kGridScenario, (dir.path / "grid.toml").string(), options);
    sim.step(1);
    Recorder recorder;
    EXPECT_THROW(sim.add_output(recorder), RunError);
    sim.finish();
}

TEST(Simulation, RunUntilStopsWhereItsRuleSaysAndStaysResumable) {
    TempFolder dir("until");
    RunOptions options;
    options.out_dir = (dir.path / "out").string();
    Simulation sim =
        Simulation::from_toml(kGridScenario, (dir.path / "grid.toml").string(), options);
    int asked = 0;
    const long done = sim.run_until(
        [&](const Simulation& s) {
            ++asked;
            return s.world().step_count() >= 75;
        },
        25);
    // start() makes the first step; then 3 checks at steps 26, 51, 76
    EXPECT_EQ(done, 75);
    EXPECT_EQ(asked, 3);
    EXPECT_EQ(sim.world().step_count(), 76);
    EXPECT_FALSE(sim.finished());
    sim.finish();
    EXPECT_EQ(sim.stop_reason(), StopReason::interrupted);
    EXPECT_TRUE(fs::exists(dir.path / "out" / "checkpoint.h5"));
    EXPECT_THROW(sim.run_until([](const Simulation&) { return false; }, 0), InputError);
}
