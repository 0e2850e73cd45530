#include "run/thermal_run.hpp"

#include "common/errors.hpp"
#include "io/output.hpp"
#include "io/vti_writer.hpp"
#include "lbm/heat_lattice.hpp"
#include "run/driver.hpp"
#include "run/history_schema.hpp"
#include "run/lattice_setup.hpp"

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <omp.h>
#include <optional>
#include <set>

namespace thermodem::run {

namespace {

/// The heat-only lattice: the [thermal] material everywhere, then sides and regions.
template <class Desc>
std::unique_ptr<lbm::HeatLattice<Desc>> build_lattice(const io::Scenario& sc) {
    const io::ThermalSpec& t = *sc.thermal;
    ThermalRange range{t.conductivity, t.conductivity, t.density * t.heat_capacity};
    for (const auto& r : t.regions)
        if (r.role == io::RegionRole::material) {
            range.c0 = std::min(range.c0, r.density * r.heat_capacity);
            range.k_min = std::min(range.k_min, r.conductivity);
            range.k_max = std::max(range.k_max, r.conductivity);
        }
    std::array<int, 3> cells{1, 1, 1};
    for (int d = 0; d < Desc::D; ++d)
        cells[d] = static_cast<int>(std::lround(t.size[d] / t.spacing));
    auto lat = std::make_unique<lbm::HeatLattice<Desc>>(
        cells, t.spacing, t.origin, thermal_time_step<Desc>(sc, range, t.time_step),
        t.initial_temperature);
    const double cap = t.density * t.heat_capacity;
    lat->set_uniform_material(t.conductivity / cap, cap);
    apply_sides_and_regions(sc, *lat);
    try {
        lat->finalize();
    } catch (const InputError& e) {
        throw InputError(
            fmt::format("{}: [[thermal.region]]: {} (an empty mask)", sc.file, e.what()));
    }
    return lat;
}

/// A heat-only run ([thermal] without [specimen]): the lattice steps to the end time with
/// history rows (probes, fluxes, heat content) and VTK images at the output times.
template <class Desc> class ThermalRun final : public Driver {
  public:
    ThermalRun(io::Scenario scenario, RunOptions options)
        : Driver(std::move(options)), sc_(std::move(scenario)),
          lat_(build_lattice<Desc>(sc_)) { // bad input fails here, before any output
        if (options_.resume || options_.max_steps > 0)
            throw InputError(fmt::format("{}: --resume and --max-steps are for runs with "
                                         "grains; a heat-only run is short and restarts "
                                         "from the beginning",
                                         sc_.file));
        const io::ThermalSpec& t = *sc_.thermal;
        const double dt = lat_->time_step();
        steps_ = std::max(1L, std::lround(t.end_time / dt));
        history_every_ = std::max(1L, std::lround(t.history_interval / dt));
        for (double x : t.output_times)
            vtk_steps_.insert(std::lround(x / dt));
        if (t.output_times.empty()) vtk_steps_ = {0, steps_};
        diffusivity_ = t.conductivity / (t.density * t.heat_capacity);
        for (const std::string& side : t.report_flux)
            for (int s = 0; s < 6; ++s)
                if (side == kLatticeSideNames[s])
                    flux_ids_.push_back(lat_->side_condition(static_cast<lbm::Side>(s)));
    }

    RunKind kind() const override { return RunKind::thermal; }
    const io::Scenario& scenario() const override { return sc_; }
    std::string_view step_unit() const override { return "lattice steps"; }
    StopReason stop_reason() const override { return stop_reason_; }

    void start() override {
        if (started_) return;
        started_ = true;
        out_.emplace(options_.out_dir, false, options_.overwrite);
        out_->log(fmt::format("thermodem {} run {} -> {} (heat solver only)", THERMODEM_VERSION,
                              sc_.file, options_.out_dir));
        out_->log(describe_lattice(*lat_));
        history_ = history_schema();
        open_outputs(*out_, history_.names(), false,
                     [this](const SnapshotEvent&) { write_snapshot_files(); });
        record();
        if (vtk_steps_.count(0)) snapshot();
        restart_progress_clock();
    }

    long advance(long n) override {
        long done = 0;
        for (; done < n && stop_reason_ == StopReason::running; ++done) {
            const long s = lat_->steps() + 1;
            lat_->step();
            if (s % history_every_ == 0 || s == steps_) record();
            if (vtk_steps_.count(s)) snapshot();
            if (progress_due()) {
                const double elapsed = seconds_since(start_time_);
                const std::string line = fmt::format(
                    "step {}/{} ({:.0f}%), t = {:.4g} s, {:.0f} steps/s, {:.0f} s left", s, steps_,
                    100.0 * s / steps_, lat_->time(), s / elapsed, (steps_ - s) * elapsed / s);
                show_progress(line, static_cast<double>(s) / steps_);
                out_->log(line);
            }
            if (s >= steps_)
                stop_reason_ = StopReason::end_time;
            else if (stop_requested(0))
                stop_reason_ = StopReason::interrupted; // Ctrl-C
        }
        return done;
    }

    /// The results where the run stands. An interrupted heat-only run (a stop request, or
    /// finished before its end time) keeps its outputs so far with its last state recorded;
    /// it has no checkpoint: it is run again from the start.
    int finish() override {
        const bool interrupted =
            stop_reason_ == StopReason::running || stop_reason_ == StopReason::interrupted;
        if (finished_) return interrupted ? kExitInterrupted : 0;
        finished_ = true;
        if (interrupted) {
            stop_reason_ = StopReason::interrupted;
            const long s = lat_->steps();
            if (s % history_every_ != 0) record(); // the state it stopped in
        }
        const double wall = seconds_since(start_time_);
        out_->finish_files(summary(wall));
        outputs_finished(stop_reason_);
        out_->log(fmt::format("done: {} steps in {:.1f} s", lat_->steps(), wall));
        tell(fmt::format("done: {} steps, results in {}", lat_->steps(), options_.out_dir));
        if (interrupted) {
            tell(fmt::format("interrupted at lattice step {} of {}: the outputs so far are in {}",
                             lat_->steps(), steps_, options_.out_dir),
                 MessageLevel::stop);
            return kExitInterrupted;
        }
        results_written(sc_.figures);
        return 0;
    }

  private:
    /// history.csv of a heat-only run: the lattice's clock and heat, each probe, each side's
    /// mean flux (a row is read from the lattice itself: the sample is empty).
    HistorySchema<int> history_schema() const {
        const io::ThermalSpec& t = *sc_.thermal;
        HistorySchema<int> h;
        h.add("step", "1", "lattice step",
              [this](int) { return static_cast<double>(lat_->steps()); });
        h.add("time_s", "s", "time", [this](int) { return lat_->time(); });
        const double length = t.size[0];
        h.add("fourier_number", "1", "t κ / L² (L the lattice's x extent)",
              [this, length](int) { return lat_->time() * diffusivity_ / (length * length); });
        h.add("heat_content_J", "J", "Σ ρ c T V over the cells (per metre of thickness in 2D)",
              [this](int) { return lat_->heat_content(); });
        for (const auto& p : t.probes) {
            const std::array<double, 3> at = p.position;
            h.add(fmt::format("probe_{}_C", p.name), "°C", "temperature at the probe",
                  [this, at](int) { return lat_->temperature_at(at); });
        }
        for (std::size_t k = 0; k < t.report_flux.size(); ++k) {
            const int id = flux_ids_[k];
            h.add(fmt::format("flux_{}_W_m2", t.report_flux[k]), "W/m²",
                  "heat entering through the side per unit time and wall area, over the last step",
                  [this, id](int) { return lat_->mean_flux(id); });
        }
        return h;
    }

    void record() { write_history_row(history_.row(0), nullptr); }

    void snapshot() { write_snapshot(lat_->time(), nullptr); }

    /// temperature_NNNNNN.vti, listed in series.pvd.
    void write_snapshot_files() {
        const std::string name = fmt::format("temperature_{:06d}.vti", vtk_index_++);
        io::write_temperature_vti((std::filesystem::path(options_.out_dir) / name).string(),
                                  lat_->cells(), lat_->centre(0), lat_->spacing(),
                                  lat_->temperatures());
        pvd_.push_back({lat_->time(), 0, name});
        io::write_pvd((std::filesystem::path(options_.out_dir) / "series.pvd").string(), pvd_);
    }

    nlohmann::json summary(double wall) const {
        const io::ThermalSpec& t = *sc_.thermal;
        nlohmann::json sides = nlohmann::json::object();
        for (int s = 0; s < 2 * Desc::D; ++s)
            sides[kLatticeSideNames[s]] = thermal_condition_json(t.sides[s]);
        return {
            {"scenario", sc_.file},
            {"version", THERMODEM_VERSION},
            {"kind", "thermal"},
            {"lattice", Desc::name},
            {"cells", lat_->cell_count()},
            {"spacing_m", lat_->spacing()},
            {"time_step_s", lat_->time_step()},
            {"tau_min", lat_->min_tau()},
            {"tau_max", lat_->max_tau()},
            {"steps", lat_->steps()},
            {"stop_reason", to_string(stop_reason_)},
            {"simulated_time_s", lat_->time()},
            {"wall_time_s", wall},
            {"threads", omp_get_max_threads()},
            {"mlups", lat_->cell_count() * static_cast<double>(lat_->steps()) / wall / 1e6},
            {"history_columns", history_.description()},
            {"thermal",
             {{"size_m", std::vector<double>(t.size.begin(), t.size.begin() + Desc::D)},
              {"origin_m", std::vector<double>(t.origin.begin(), t.origin.begin() + Desc::D)},
              {"conductivity_W_mK", t.conductivity},
              {"diffusivity_m2_s", diffusivity_},
              {"initial_temperature_C", t.initial_temperature},
              {"sides", sides}}},
        };
    }

    io::Scenario sc_;
    std::unique_ptr<lbm::HeatLattice<Desc>> lat_;
    std::optional<io::RunOutput> out_;
    StopReason stop_reason_ = StopReason::running;
    long steps_ = 1, history_every_ = 1;
    std::set<long> vtk_steps_;
    double diffusivity_ = 0.0;
    std::vector<int> flux_ids_;
    std::vector<io::PvdEntry> pvd_;
    int vtk_index_ = 0;
    HistorySchema<int> history_;
};

} // namespace

std::string check_thermal(const io::Scenario& sc) {
    if (sc.thermal->dimension == 2) return describe_lattice(*build_lattice<lbm::D2Q5>(sc));
    return describe_lattice(*build_lattice<lbm::D3Q7>(sc));
}

std::unique_ptr<Driver> make_thermal_run(io::Scenario sc, RunOptions options) {
    if (sc.thermal->dimension == 2)
        return std::make_unique<ThermalRun<lbm::D2Q5>>(std::move(sc), std::move(options));
    return std::make_unique<ThermalRun<lbm::D3Q7>>(std::move(sc), std::move(options));
}

} // namespace thermodem::run
