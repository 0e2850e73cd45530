// thermodem::Simulation: picks the driver of the scenario's kind and forwards to it.
#include "thermodem/simulation.hpp"

#include "io/output.hpp"
#include "io/scenario_reader.hpp"
#include "io/vtk_writer.hpp"
#include "run/coupled_run.hpp"
#include "run/driver.hpp"
#include "run/mechanical_run.hpp"
#include "run/prepared_world.hpp"
#include "run/prepared_world3.hpp"
#include "run/staged_run.hpp"
#include "run/thermal_run.hpp"

#include <array>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <omp.h>
#include <utility>

namespace thermodem {

namespace {

constexpr std::array<std::pair<StopReason, std::string_view>, 7> kStopReasons = {{
    {StopReason::running, "running"},
    {StopReason::steps, "steps"},
    {StopReason::end_time, "end_time"},
    {StopReason::after_peak_stress_fraction, "after_peak_stress_fraction"},
    {StopReason::axial_strain, "axial_strain"},
    {StopReason::crushed_after_peak, "crushed_after_peak"},
    {StopReason::interrupted, "interrupted"},
}};

std::unique_ptr<run::Driver> make_driver(io::Scenario sc, RunOptions options) {
    if (!sc.has_mechanics) return run::make_thermal_run(std::move(sc), std::move(options));
    if (io::is_coupled(sc)) return run::make_coupled_run(std::move(sc), std::move(options));
    if (sc.specimen.dimension == 3)
        return run::make_mechanical_run3(std::move(sc), std::move(options));
    return run::make_mechanical_run(std::move(sc), std::move(options));
}

std::unique_ptr<run::Driver> make_driver(std::vector<io::Scenario> scenarios, RunOptions options) {
    if (scenarios.size() == 1 && scenarios.front().stage_index < 0)
        return make_driver(std::move(scenarios.front()), std::move(options));
    return run::make_staged_run(std::move(scenarios), std::move(options));
}

} // namespace

std::string_view to_string(StopReason reason) {
    for (const auto& [r, name] : kStopReasons)
        if (r == reason) return name;
    return "running";
}

StopReason parse_stop_reason(std::string_view text) {
    for (const auto& [r, name] : kStopReasons)
        if (name == text) return r;
    throw InputError(fmt::format("unknown stop reason '{}'", text));
}

std::string_view to_string(RunKind kind) {
    switch (kind) {
    case RunKind::mechanical:
        return "mechanical";
    case RunKind::coupled:
        return "coupled";
    case RunKind::thermal:
        return "thermal";
    case RunKind::staged:
        return "staged";
    }
    return "mechanical";
}

void RunObserver::progress(const std::string&, double) {}
void RunObserver::message(MessageLevel, const std::string&) {}
bool RunObserver::stop_requested() {
    return false;
}
void RunObserver::results_written(const std::string&, bool) {}

void OutputObserver::history_opened(const std::string&, const std::vector<std::string>&) {}
void OutputObserver::history_row(const HistoryRow&) {}
void OutputObserver::snapshot(const SnapshotEvent&) {}
void OutputObserver::run_finished(const std::string&, StopReason) {}

double HistoryRow::operator[](std::string_view column) const {
    for (std::size_t i = 0; i < columns.size(); ++i)
        if (columns[i] == column) return values.at(i);
    std::string known;
    for (const std::string& c : columns)
        known += (known.empty() ? "" : ", ") + c;
    throw InputError(
        fmt::format("{}: history has no column '{}'; its columns: {}", out_dir, column, known));
}

Simulation Simulation::from_file(const std::string& path, RunOptions options) {
    std::vector<io::Scenario> stages = io::load_stages(path);
    if (!stages.empty()) return Simulation(make_driver(std::move(stages), std::move(options)));
    return Simulation(make_driver(io::load_scenario(path), std::move(options)));
}

Simulation Simulation::from_toml(const std::string& text, const std::string& origin,
                                 RunOptions options) {
    options.scenario_text = text;
    return Simulation(make_driver(io::scenarios_from_toml(text, origin), std::move(options)));
}

Simulation::Simulation(io::Scenario scenario, RunOptions options)
    : driver_(make_driver(std::move(scenario), std::move(options))) {}

Simulation::Simulation(std::vector<io::Scenario> stages, RunOptions options)
    : driver_(make_driver(std::move(stages), std::move(options))) {}

Simulation::Simulation(std::unique_ptr<run::Driver> driver) : driver_(std::move(driver)) {}
Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

RunKind Simulation::kind() const {
    return driver_->kind();
}
const io::Scenario& Simulation::scenario() const {
    return driver_->scenario();
}
std::string_view Simulation::step_unit() const {
    return driver_->step_unit();
}
StopReason Simulation::stop_reason() const {
    return driver_->stop_reason();
}
bool Simulation::finished() const {
    return driver_->stop_reason() != StopReason::running;
}
const RunOptions& Simulation::options() const {
    return driver_->options();
}

template <class F> auto Simulation::guarded(F f) {
    if (!failure_.empty())
        throw RunError(fmt::format("{}: this run stopped with an error ({}); a new Simulation "
                                   "with resume continues from its last checkpoint",
                                   scenario().file, failure_));
    try {
        return f();
    } catch (const std::exception& e) {
        failure_ = e.what();
        throw;
    }
}

void Simulation::start() {
    if (driver_->started()) return;
    guarded([&] {
        driver_->start();
        return 0;
    });
    const RunOptions& o = driver_->options();
    if (!o.scenario_text.empty() && !o.resume) // the run folder says what it ran
        io::write_file_atomic((std::filesystem::path(o.out_dir) / "scenario.toml").string(),
                              o.scenario_text);
}

long Simulation::step(long n) {
    start();
    if (driver_->finished_writing() || n <= 0) return 0L;
    return guarded([&] { return driver_->advance(n); });
}

int Simulation::run() {
    start();
    while (!finished() && !driver_->finished_writing())
        guarded([&] { return driver_->advance(std::numeric_limits<long>::max()); });
    return finish();
}

long Simulation::run_until(const std::function<bool(const Simulation&)>& stop, long check_every) {
    if (check_every <= 0)
        throw InputError(fmt::format("run_until: check_every is {}; it must be >= 1", check_every));
    start();
    long done = 0;
    while (!finished() && !driver_->finished_writing()) {
        done += step(check_every);
        if (stop(*this)) break;
    }
    return done;
}

void Simulation::add_output(OutputObserver& output) {
    if (driver_->started())
        throw RunError("add_output: the run has started; add output observers before start()");
    driver_->add_output(output);
}

int Simulation::finish() {
    start();
    return guarded([&] { return driver_->finish(); });
}

dem::World& Simulation::world() {
    if (dem::World* w = driver_->world()) return *w;
    if (driver_->world3())
        throw InputError(
            fmt::format("{}: not available for a 3D scenario ([specimen] dimension = 3; C++: "
                        "Simulation::world3(); Python: positions, velocities, forces and the "
                        "counts)",
                        scenario().file));
    throw InputError(fmt::format("{}: a heat-only scenario has no grains", scenario().file));
}

dem::World3& Simulation::world3() {
    if (dem::World3* w = driver_->world3()) return *w;
    throw InputError(
        fmt::format("{}: not a 3D scenario ([specimen] dimension = 3)", scenario().file));
}

const dem::World& Simulation::world() const {
    return const_cast<Simulation*>(this)->world();
}

double Simulation::thermal_time() const {
    return driver_->thermal_time();
}

const std::vector<int>& Simulation::group(const std::string& name) const {
    const auto* groups = driver_->groups();
    if (groups)
        if (auto it = groups->find(name); it != groups->end()) return it->second;
    throw InputError(fmt::format("{}: no [[group]] is named '{}'", scenario().file, name));
}

std::string check_scenario_file(const std::string& path) {
    if (std::vector<io::Scenario> stages = io::load_stages(path); !stages.empty())
        return run::check_staged(stages);
    const io::Scenario sc = io::load_scenario(path);
    if (!sc.has_mechanics) return run::check_thermal(sc);
    if (io::is_coupled(sc)) return run::check_coupled(sc);
    if (sc.specimen.dimension == 3) {
        const run::PreparedWorld3 p = run::prepare_world3(sc);
        const Vec3 size = p.upper - p.lower;
        return fmt::format("3D specimen {} ({:g} x {:g} x {:g} m): {} grains, {} bonds; {}\n  "
                           "time step {:.4g} s (critical {:.4g} s), {} steps",
                           p.specimen_source, size.x(), size.y(), size.z(),
                           p.world->grains().size(), p.world->bonds().size(),
                           run::describe(p.grain_sizes, run::kGrainSize3),
                           p.world->config().time_step, p.critical_time_step, sc.steps);
    }
    const run::PreparedWorld p = run::prepare_world(sc);
    return fmt::format("{}\n  time step {:.4g} s (critical {:.4g} s), {} steps",
                       run::describe_specimen(p), p.world->config().time_step, p.critical_time_step,
                       sc.steps);
}

namespace run {

Driver::Driver(RunOptions options) : options_(std::move(options)) {
    if (options_.threads > 0) omp_set_num_threads(options_.threads);
}

namespace {

/// history.csv: the first output of every run's rows.
class HistoryFile final : public OutputObserver {
  public:
    HistoryFile(io::RunOutput& out, bool resuming) : out_(out), resuming_(resuming) {}
    void history_opened(const std::string&, const std::vector<std::string>& columns) override {
        if (!resuming_) out_.history_header(columns); // a resumed file has its header
    }
    void history_row(const HistoryRow& row) override { out_.history_row(row.values); }

  private:
    io::RunOutput& out_;
    bool resuming_;
};

/// The run's own snapshot files (VTK series; a coupled run's profiles and lattice images).
class SnapshotFiles final : public OutputObserver {
  public:
    explicit SnapshotFiles(std::function<void(const SnapshotEvent&)> write)
        : write_(std::move(write)) {}
    void snapshot(const SnapshotEvent& event) override { write_(event); }

  private:
    std::function<void(const SnapshotEvent&)> write_;
};

} // namespace

void Driver::open_outputs(io::RunOutput& out, std::vector<std::string> columns, bool resuming,
                          std::function<void(const SnapshotEvent&)> write_snapshot) {
    run_files_.clear();
    run_files_.push_back(std::make_unique<HistoryFile>(out, resuming));
    run_files_.push_back(std::make_unique<SnapshotFiles>(std::move(write_snapshot)));
    outputs_.clear();
    for (const auto& f : run_files_)
        outputs_.push_back(f.get());
    outputs_.insert(outputs_.end(), options_.outputs.begin(), options_.outputs.end());
    history_columns_ = std::move(columns);
    for (OutputObserver* o : outputs_)
        o->history_opened(options_.out_dir, history_columns_);
}

void Driver::write_history_row(const std::vector<double>& values, const dem::World* world) {
    const HistoryRow row{options_.out_dir, history_columns_, values, world};
    for (OutputObserver* o : outputs_)
        o->history_row(row);
}

void Driver::write_snapshot(double time, const dem::World* world) {
    const SnapshotEvent event{options_.out_dir, time, world};
    for (OutputObserver* o : outputs_)
        o->snapshot(event);
}

void Driver::outputs_finished(StopReason reason) const {
    for (OutputObserver* o : outputs_)
        o->run_finished(options_.out_dir, reason);
}

double seconds_since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

std::string format_duration(double seconds) {
    if (seconds < 120) return fmt::format("{:.0f} s", seconds);
    if (seconds < 7200) return fmt::format("{:.1f} min", seconds / 60);
    return fmt::format("{:.1f} h", seconds / 3600);
}

} // namespace run

} // namespace thermodem
