#include "run/coupled_run.hpp"

#include "common/errors.hpp"
#include "coupling/crack_conduction.hpp"
#include "coupling/grain_lattice_map.hpp"
#include "coupling/increment_halving.hpp"
#include "coupling/relaxation.hpp"
#include "coupling/thermal_expansion.hpp"
#include "dem/time_step.hpp"
#include "io/checkpoint.hpp"
#include "io/output.hpp"
#include "measure/measurements.hpp"
#include "run/borehole_monitor.hpp"
#include "run/driver.hpp"
#include "run/grain_run.hpp"
#include "run/history_schema.hpp"
#include "run/lattice_setup.hpp"
#include "run/prepared_world.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <limits>
#include <omp.h>
#include <sstream>

namespace thermodem::run {

namespace {

using coupling::Lattice2D;
using clock_type = Clock;

const dem::Material& specimen_material(const io::Scenario& sc) {
    for (const auto& m : sc.materials)
        if (m.name == sc.specimen.material) return m;
    return sc.materials.front();
}

/// The lattice box: [thermal] size_m/origin_m, or the specimen's bounding box.
void lattice_box(const io::Scenario& sc, const PreparedWorld& p, std::array<double, 3>& origin,
                 std::array<int, 3>& cells) {
    const io::ThermalSpec& t = *sc.thermal;
    std::array<double, 3> size = t.size;
    origin = t.origin;
    if (size[0] == 0.0) {
        origin = {p.lower.x(), p.lower.y(), 0.0};
        size = {p.upper.x() - p.lower.x(), p.upper.y() - p.lower.y(), 0.0};
        for (int d = 0; d < 2; ++d) {
            const double n = size[d] / t.spacing;
            if (std::abs(n - std::round(n)) > 1e-6 * n || std::round(n) < 2)
                throw InputError(fmt::format(
                    "{}: [thermal] spacing_m: the specimen's box is {:g} x {:g} m, not a whole "
                    "number (>= 2) of spacings {:g} m in each direction; choose a spacing that "
                    "divides both, or give size_m and origin_m",
                    sc.file, size[0], size[1], t.spacing));
        }
    }
    cells = {1, 1, 1};
    for (int d = 0; d < 2; ++d)
        cells[d] = static_cast<int>(std::lround(size[d] / t.spacing));
}

/// The coupled lattice: each cell takes the material of the grain it lies in (cells outside
/// the specimen are void, insulated), then the [thermal] sides and regions. With
/// `dem_time_step` (dynamic mode) the thermal step is rounded to a whole number of DEM steps.
/// `owners`, when given, receives the grain of each cell (coupling::cell_owners).
std::unique_ptr<Lattice2D> build_coupled_lattice(const io::Scenario& sc, const PreparedWorld& p,
                                                 std::optional<double> dem_time_step,
                                                 std::vector<int>* owners = nullptr) {
    const io::ThermalSpec& t = *sc.thermal;
    std::array<double, 3> origin;
    std::array<int, 3> cells;
    lattice_box(sc, p, origin, cells);
    ThermalRange range{1e300, 0.0, 1e300};
    for (const auto& m : sc.materials) {
        range.k_min = std::min(range.k_min, m.conductivity);
        range.k_max = std::max(range.k_max, m.conductivity);
        range.c0 = std::min(range.c0, m.density * m.heat_capacity);
    }
    double dt = thermal_time_step<lbm::D2Q5>(sc, range, t.time_step);
    if (dem_time_step) {
        dt = std::max(1.0, std::round(dt / *dem_time_step)) * *dem_time_step;
        dt = thermal_time_step<lbm::D2Q5>(sc, range, dt);
    }
    auto lat = std::make_unique<Lattice2D>(cells, t.spacing, origin, dt, t.initial_temperature);
    const dem::Material& first = specimen_material(sc);
    lat->set_uniform_material(first.conductivity / (first.density * first.heat_capacity),
                              first.density * first.heat_capacity);
    const dem::Grains& g = p.world->grains();
    const std::vector<int> owner = coupling::cell_owners(g, *lat, 0.5 * t.spacing);
    lbm::BoundaryCondition surface;
    surface.name = "specimen surface";
    const int surface_id = lat->add_condition(surface);
    for (int c = 0; c < lat->cell_count(); ++c) {
        if (owner[c] < 0) {
            lat->set_void(c, surface_id);
            continue;
        }
        const dem::Material& m = sc.materials[g.material[owner[c]]];
        const double capacity = m.density * m.heat_capacity;
        lat->set_cell_material(c, m.conductivity / capacity, capacity);
    }
    apply_sides_and_regions(sc, *lat);
    lat->finalize();
    if (owners) *owners = owner;
    return lat;
}

/// What drives the grains' temperatures: the heat lattice or the prescribed uniform heating.
class TemperatureDriver {
  public:
    TemperatureDriver(const io::Scenario& sc, const PreparedWorld& p,
                      std::optional<double> dem_time_step)
        : sc_(sc), reference_(p.reference_temperature.value_or(initial_temperature())) {
        if (!sc.thermal) return;
        std::vector<int> owners;
        lattice_ = build_coupled_lattice(sc, p, dem_time_step, &owners);
        const io::CrackConductionSpec& cracks = sc.thermal->cracks;
        if (cracks.gap) {
            crack_faces_.emplace(p.world->bonds(), owners, *lattice_);
            crack_law_.gap_conductivity = cracks.gap_conductivity;
            if (cracks.contact_conductance)
                crack_law_.contact_conductance = *cracks.contact_conductance;
        }
    }

    Lattice2D* lattice() const { return lattice_.get(); }
    /// The temperature at which the specimen is stress-free: the initial one, or that of the
    /// run the specimen was inherited from.
    double reference_temperature() const { return reference_; }
    double initial_temperature() const {
        return sc_.thermal ? sc_.thermal->initial_temperature : sc_.heating->initial_temperature;
    }
    double end_time() const { return sc_.thermal ? sc_.thermal->end_time : sc_.heating->duration; }
    double time() const { return time_; }
    /// After a checkpoint restore (the lattice restores its own clock).
    void restore_time(double t) { time_ = lattice_ ? lattice_->time() : t; }
    /// Time step of the temperature field (s): the lattice's, or 0 (continuous) for heating.
    double time_step() const { return lattice_ ? lattice_->time_step() : 0.0; }

    /// The field's state, to go back to (an adaptive increment redone in halves).
    struct State {
        std::optional<Lattice2D> lattice;
        double time;
    };
    State state() const {
        return {lattice_ ? std::optional<Lattice2D>(*lattice_) : std::nullopt, time_};
    }
    void restore(const State& s) {
        if (lattice_) *lattice_ = *s.lattice;
        time_ = s.time;
    }

    /// Advances the field to time t (the lattice by whole steps, to the step nearest t, its
    /// faces across the broken bonds resisting as the cracks are open now) and writes every
    /// grain's temperature.
    void advance_to(double t, dem::World& world) {
        dem::Grains& grains = world.grains();
        if (lattice_) {
            if (crack_faces_)
                lattice_->set_interfaces(
                    crack_faces_->interfaces(grains, world.bonds(), crack_law_));
            const long target = std::lround(t / lattice_->time_step());
            while (lattice_->steps() < target)
                lattice_->step();
            time_ = lattice_->time();
            coupling::project_temperatures(grains, *lattice_);
            return;
        }
        time_ = t;
        const io::HeatingSpec& h = *sc_.heating;
        const double s = std::clamp(t / h.duration, 0.0, 1.0);
        grains.temperature.assign(grains.size(),
                                  h.initial_temperature +
                                      s * (h.final_temperature - h.initial_temperature));
    }

    /// Lattice faces across the cracks that resist heat in this world's state (0 without the
    /// gap model): what the next lattice advance would use.
    int resisting_faces(const dem::World& world) const {
        if (!crack_faces_) return 0;
        return static_cast<int>(
            crack_faces_->interfaces(world.grains(), world.bonds(), crack_law_).size());
    }

  private:
    const io::Scenario& sc_;
    double reference_;
    std::unique_ptr<Lattice2D> lattice_;
    std::optional<coupling::CrackFaces> crack_faces_; ///< [thermal.cracks] conduction = "gap"
    coupling::CrackConductance crack_law_;
    double time_ = 0.0;
};

/// Profiles along x (the paper's Figs. 7, 8, 10): grains binned by their reference centre.
class ProfileTable {
  public:
    ProfileTable(const PreparedWorld& p, int bins_requested) : lower_(p.lower), upper_(p.upper) {
        const dem::Grains& g = p.world->grains();
        double area = 0.0;
        for (int i = 0; i < g.size(); ++i)
            area += g.area[i] / g.size();
        const double width = upper_.x() - lower_.x();
        bins_ = bins_requested > 0
                    ? bins_requested
                    : std::max(1, static_cast<int>(std::lround(width / std::sqrt(area))));
        bin_of_.resize(g.size());
        for (int i = 0; i < g.size(); ++i)
            bin_of_[i] = std::clamp(
                static_cast<int>((g.position[i].x() - lower_.x()) / width * bins_), 0, bins_ - 1);
        text_ << "time_s,fourier_number,x_m,grains,temperature_C,lattice_temperature_C,"
                 "stress_xx_Pa,stress_yy_Pa,stress_xy_Pa\n";
    }

    void add(double time, double fourier, const dem::World& world, const Lattice2D* lattice) {
        const dem::Grains& g = world.grains();
        const std::vector<Mat2> sigma = measure::grain_stresses(world);
        std::vector<double> area(bins_, 0.0), temperature(bins_, 0.0);
        std::vector<Mat2> stress(bins_, Mat2::Zero());
        std::vector<int> count(bins_, 0);
        for (int i = 0; i < g.size(); ++i) {
            if (g.dof_mask[i] != dem::kFree) continue; // held grains miss their reaction
            const int b = bin_of_[i];
            area[b] += g.cell_area[i];
            temperature[b] += g.cell_area[i] * g.temperature[i];
            stress[b] += g.cell_area[i] * sigma[i];
            ++count[b];
        }
        const double width = (upper_.x() - lower_.x()) / bins_;
        const double y_mid = 0.5 * (lower_.y() + upper_.y());
        for (int b = 0; b < bins_; ++b) {
            if (count[b] == 0) continue;
            const double x = lower_.x() + (b + 0.5) * width;
            const double lattice_t = lattice ? lattice->temperature_at({x, y_mid, 0.0})
                                             : std::numeric_limits<double>::quiet_NaN();
            const Mat2 s = stress[b] / area[b];
            text_ << fmt::format("{},{},{},{},{},{},{},{},{}\n", time, fourier, x, count[b],
                                 temperature[b] / area[b], lattice_t, s(0, 0), s(1, 1), s(0, 1));
        }
    }
    std::string text() const { return text_.str(); }
    void set_text(const std::string& t) {
        text_.str("");
        text_ << t;
    }

  private:
    Vec2 lower_, upper_;
    int bins_;
    std::vector<int> bin_of_;
    std::ostringstream text_;
};

struct ProbeResult {
    double modulus = std::numeric_limits<double>::quiet_NaN(); ///< E (Pa)
    double stress = 0.0;                                       ///< compressive stress (Pa)
    long steps = 0;
    bool converged = true;
};

/// A thermo-mechanical run: the temperature field (heat lattice or prescribed heating) drives
/// the grains' thermal expansion, quasi-statically (increments relaxed to equilibrium) or
/// dynamically (one clock).
class CoupledRun final : public GrainRun {
  public:
    CoupledRun(io::Scenario scenario, RunOptions options)
        : GrainRun(std::move(scenario), std::move(options)), world_(*prepared_.world),
          driver_(sc_, prepared_,
                  dynamic() ? std::optional(world_.config().time_step) : std::nullopt),
          profiles_(prepared_, sc_.coupling->profile_bins),
          borehole_(BoreholeMonitor::find(sc_, prepared_)) {
        const io::Scenario& sc = sc_;
        settings_.tolerance = sc.coupling->relax_tolerance;
        settings_.max_steps = sc.coupling->relax_max_steps;
        settings_.check_interval = sc.coupling->relax_check_interval;
        settings_.stop_requested = [this] { return stop_requested(); };
        for (const auto& b : sc.boundaries)
            if (std::find(boundary_groups_.begin(), boundary_groups_.end(), b.group) ==
                boundary_groups_.end())
                boundary_groups_.push_back(b.group);
        reference_positions_ = world_.grains().position;
        if (sc.coupling->density_scaling) {
            scaling_ = dem::scale_density_to_median_step(world_);
            if (!sc.time_step)
                world_.set_time_step(sc.time_step_fraction * scaling_->critical_after);
        }
        if (sc.from_checkpoint) {
            check_inherited_temperature();
            // the thermal forces of the specimen as inherited: the scale of a cooling stage
            settings_.reference_force_floor = coupling::thermal_reference_force(world_);
        }
        const dem::Material& m = specimen_material(sc);
        if (driver_.lattice()) {
            capacity_ = m.density * m.heat_capacity;
            diffusivity_ = m.conductivity / capacity_;
            length_ = driver_.lattice()->cells()[0] * driver_.lattice()->spacing();
        }
    }

    RunKind kind() const override { return RunKind::coupled; }
    std::string_view step_unit() const override { return dynamic() ? "DEM steps" : "increments"; }
    double thermal_time() const override { return driver_.time(); }

  private:
    bool unit() override {
        if (dynamic()) {
            dynamic_step();
            return true;
        }
        return quasi_static_increment(); // false: done before the checkpoint of a resume
    }

    void begin() override {
        restart_checkpoint_clock();
        log_setup();
        history_ = history_schema();
        open_outputs(*out_, history_.names(), options_.resume,
                     [this](const SnapshotEvent&) { write_snapshot_files(); });
        if (options_.resume) {
            resume_from_checkpoint();
        } else {
            driver_.advance_to(0.0, world_);
            coupling::apply_thermal_expansion(world_, driver_.reference_temperature(),
                                              sc_.coupling->expansion);
            world_.step(); // fills the contact lists and the forces of the reference state
            if (sc_.modulus_probe) probe_ = probe_modulus();
            coupling::RelaxationResult reference_state;
            reference_state.converged = true; // built stress-free (after the probe: relaxed)
            if (borehole_) borehole_->after_increment(world_, 0, driver_.time());
            record(0, reference_state);
            output_snapshot();
            save_checkpoint(); // a run stopped in its first increment resumes from here
        }
        if (dynamic())
            begin_dynamic();
        else
            begin_quasi_static();
    }

    /// The end of a run stopped by its caller (Simulation::finish while it runs): resumable
    /// from the last checkpoint (quasi-static: the last increment's end; dynamic: now).
    void stop_here() {
        stop_reason_ = StopReason::interrupted;
        if (!dynamic()) return;
        save_checkpoint();
        if (recorded_step_ != world_.step_count()) record(0, {});
    }

    // --- checkpoints: the world, the lattice, and this run's counters and outputs so far ---
    void save_checkpoint() {
        io::RunLoopState st;
        st.scenario_digest = digest_;
        st.history_bytes = out_->history_bytes();
        st.vtk_index = out_->vtk_index();
        st.lattice_vtk_index = out_->lattice_vtk_index();
        st.pvd = out_->pvd();
        st.counters = {{"increment", increment_},
                       {"relax_steps_total", relax_steps_total_},
                       {"relax_steps_max", relax_steps_max_},
                       {"increments_not_in_equilibrium", capped_},
                       {"probe_steps", probe_.steps},
                       {"probe_converged", probe_.converged ? 1 : 0},
                       {"increments_subdivided", subdivisions_},
                       {"dem_steps_undone", relax_steps_undone_},
                       {"recorded_step", recorded_step_}};
        st.values = {{"thermal_time_s", driver_.time()},
                     {"wall_time_thermal_s", thermal_wall_},
                     {"probe_modulus_Pa", probe_.modulus},
                     {"probe_stress_Pa", probe_.stress}};
        st.text = profiles_.text();
        st.reference_temperature = driver_.reference_temperature();
        io::write_checkpoint(checkpoint_path(), world_, st, [&](StateSink& sink) {
            if (driver_.lattice()) driver_.lattice()->save(sink, "lattice");
            if (borehole_) borehole_->save(sink);
        });
        checkpoint_written(world_.step_count());
        log(fmt::format("checkpoint at increment {}, t = {:.6g} s", increment_, driver_.time()));
    }

    /// After an increment (quasi-static) or a step (dynamic): by the [checkpoint] intervals;
    /// quasi-static runs checkpoint after every increment (a few ms against seconds).
    void maybe_checkpoint(bool increment_done) {
        if (increment_done || checkpoint_due(sc_, world_.step_count())) save_checkpoint();
    }

    std::string checkpoint_path() const { return io::checkpoint_path(options_.out_dir); }

    void resume_from_checkpoint() {
        const io::RunLoopState st =
            io::read_checkpoint(checkpoint_path(), world_, digest_, [&](StateSource& source) {
                if (driver_.lattice()) driver_.lattice()->restore(source, "lattice");
                if (borehole_) borehole_->restore(source);
            });
        out_->resume(st.history_bytes, history_.size(), st.vtk_index, st.pvd, st.lattice_vtk_index);
        increment_ = st.counter("increment");
        relax_steps_total_ = st.counter("relax_steps_total");
        relax_steps_max_ = st.counter("relax_steps_max");
        capped_ = static_cast<int>(st.counter("increments_not_in_equilibrium"));
        probe_.steps = st.counter("probe_steps");
        probe_.converged = st.counter("probe_converged") != 0;
        subdivisions_ = st.counter("increments_subdivided");
        relax_steps_undone_ = st.counter("dem_steps_undone");
        // the step of the history's last row, so that a resume ended at once does not write a
        // dynamic run's checkpoint step twice (-1 from a checkpoint that did not say)
        const auto recorded = st.counters.find("recorded_step");
        recorded_step_ = recorded == st.counters.end() ? -1 : recorded->second;
        driver_.restore_time(st.value("thermal_time_s"));
        thermal_wall_ = st.value("wall_time_thermal_s");
        probe_.modulus = st.value("probe_modulus_Pa");
        probe_.stress = st.value("probe_stress_Pa");
        profiles_.set_text(st.text);
        resumed_at_ = driver_.time();
        checkpoint_written(world_.step_count());
        log(fmt::format("resumed from the checkpoint at increment {}, t = {:.6g} s", increment_,
                        driver_.time()),
            MessageLevel::info);
    }

    /// An inherited specimen must be at the run's initial temperature (uniformly: the field
    /// of a heat lattice cannot be carried over to another lattice yet).
    void check_inherited_temperature() const {
        const std::vector<double>& t = world_.grains().temperature;
        if (t.empty()) return; // a mechanical run's specimen: at any temperature
        const auto [lo, hi] = std::minmax_element(t.begin(), t.end());
        const double t0 = driver_.initial_temperature();
        const double tolerance = 0.1; // °C
        if (*hi - *lo > tolerance || std::abs(0.5 * (*lo + *hi) - t0) > tolerance)
            throw InputError(fmt::format(
                "{}: the inherited specimen ({}) is at {:.6g} to {:.6g} C, not at this run's "
                "initial temperature {:g} C (within {:g} C everywhere); start it at the "
                "specimen's temperature{}",
                sc_.file, *sc_.from_checkpoint, *lo, *hi, t0, tolerance,
                sc_.stage.empty() ? "" : ", or omit initial_temperature_C"));
    }

    /// The observer's stop request (a signal), or the --max-steps budget (DEM steps) spent.
    bool stop_requested() const { return Driver::stop_requested(world_.step_count()); }

    bool dynamic() const { return sc_.coupling->mode == io::CouplingMode::dynamic; }
    double critical_step() const {
        return scaling_ ? scaling_->critical_after : prepared_.critical_time_step;
    }
    double fourier(double t) const {
        return length_ > 0 ? t * diffusivity_ / (length_ * length_) : 0;
    }

    /// A line of run.log; `level`: the observer's message too.
    void log(const std::string& line, std::optional<MessageLevel> level = std::nullopt) {
        out_->log(line);
        if (level) tell(line, *level);
    }

    void log_setup() {
        log(fmt::format("thermodem {} run {} -> {} (coupled, {})", THERMODEM_VERSION, sc_.file,
                        options_.out_dir, io::to_string(sc_.coupling->mode)));
        log(fmt::format("specimen: {} -> {} grains, {} bonds", prepared_.specimen_source,
                        world_.grains().size(), world_.bonds().size()));
        log(describe(prepared_.grain_sizes));
        report_warnings(prepared_, *out_, options_.observer);
        for (std::size_t m = 0; m < sc_.materials.size(); ++m)
            log(fmt::format("material {}: area fraction {:.4f}, alpha {:g} 1/K",
                            sc_.materials[m].name, prepared_.material_fractions[m],
                            sc_.materials[m].thermal_expansion));
        if (scaling_)
            log(fmt::format("density scaling: critical step {:.4g} s -> {:.4g} s (mass x {:.3g} "
                            "on average, at most x {:.3g}; inertia x {:.3g} on average)",
                            scaling_->critical_before, scaling_->critical_after,
                            scaling_->mass_factor_mean, scaling_->mass_factor_max,
                            scaling_->inertia_factor_mean));
        log(fmt::format("DEM time step {:.4g} s (critical {:.4g} s); {} threads",
                        world_.config().time_step, critical_step(), omp_get_max_threads()));
        if (driver_.lattice()) {
            log(describe_lattice(*driver_.lattice()));
            const io::CrackConductionSpec& c = sc_.thermal->cracks;
            log(c.gap ? fmt::format("cracks resist heat: open gap k_gap = {:g} W/mK, closed {}",
                                    c.gap_conductivity,
                                    c.contact_conductance
                                        ? fmt::format("h_c = {:g} W/m2K", *c.contact_conductance)
                                        : std::string("as intact rock"))
                      : std::string("cracks conduct heat as intact rock ([thermal.cracks] "
                                    "conduction = \"intact\")"));
        }
    }

    /// Mean position of a group's grains along an axis (m).
    double group_centre(const std::vector<int>& grains, int axis) const {
        double c = 0.0;
        for (int g : grains)
            c += world_.grains().position[g][axis] / grains.size();
        return c;
    }

    /// The grains of the groups other than `p.moving_group` whose [[boundary]] holds them along
    /// the probe's axis.
    std::vector<int> probe_held_grains(const io::ModulusProbeSpec& p) const {
        std::vector<int> held;
        for (const auto& b : sc_.boundaries)
            if (b.group != p.moving_group && (p.axis == 0 ? b.velocity_x : b.velocity_y))
                for (int g : prepared_.groups.at(b.group))
                    held.push_back(g);
        std::sort(held.begin(), held.end());
        held.erase(std::unique(held.begin(), held.end()), held.end());
        return held;
    }

    /// Elastic compression of the same specimen by its held boundary grains: E = σ / ε with σ
    /// the moving group's reaction over the specimen's cross-section (width × thickness). Every
    /// held grain (the moving group and the other groups held along the axis) is moved toward
    /// the midpoint c of the two groups' centres by ε (X − c): the homogeneous compression ε
    /// that a constrained thermal expansion α ΔT = ε imposes on the same grains (held in place
    /// while the specimen would grow by α ΔT (X − c)), so that σ = α ΔT E compares like with
    /// like even when a held band is several grains thick. Without another held group the
    /// moving group alone moves by ε × the specimen's extent.
    ProbeResult probe_modulus() {
        const io::ModulusProbeSpec& p = *sc_.modulus_probe;
        const std::vector<int>& moving = prepared_.groups.at(p.moving_group);
        const int axis = p.axis;
        const double centre = 0.5 * (prepared_.lower[axis] + prepared_.upper[axis]);
        const double toward = centre > group_centre(moving, axis) ? 1.0 : -1.0;
        std::vector<int> held = probe_held_grains(p);
        std::vector<std::pair<int, double>> shifts; // (grain, displacement along the axis)
        double length = prepared_.upper[axis] - prepared_.lower[axis];
        if (held.empty()) {
            for (int g : moving)
                shifts.emplace_back(g, toward * p.strain * length);
        } else {
            const double moving_centre = group_centre(moving, axis);
            const double mid = 0.5 * (moving_centre + group_centre(held, axis));
            length = std::abs(moving_centre - group_centre(held, axis));
            held.insert(held.end(), moving.begin(), moving.end());
            std::sort(held.begin(), held.end()); // a grain in two groups moves once
            held.erase(std::unique(held.begin(), held.end()), held.end());
            for (int g : held)
                shifts.emplace_back(g, -p.strain * (world_.grains().position[g][axis] - mid));
        }
        const auto displace = [&](double sign) {
            for (const auto& [g, shift] : shifts)
                world_.grains().position[g][axis] += sign * shift;
        };

        ProbeResult r;
        // the probe runs whole (it is the reference state): only a signal cuts it short
        coupling::RelaxationSettings settings = settings_;
        settings.stop_requested = [this] {
            return options_.observer && options_.observer->stop_requested();
        };
        displace(1.0);
        const coupling::RelaxationResult loaded = coupling::relax(world_, settings);
        const double force = -toward * measure::group_force(world_, moving)[axis];
        const double width = (prepared_.upper - prepared_.lower)[1 - axis];
        r.stress = force / (width * world_.config().thickness);
        r.modulus = r.stress / p.strain;
        const double loaded_force = measure::force_balance(world_).mean_interaction;
        displace(-1.0);
        const coupling::RelaxationResult unloaded = coupling::relax(world_, settings, loaded_force);
        r.steps = loaded.steps + unloaded.steps;
        r.converged = loaded.converged && unloaded.converged;
        log(fmt::format("modulus probe: strain {:g} along {} over {:g} m by group '{}': stress "
                        "{:.6g} Pa, E = {:.6g} Pa ({} DEM steps{})",
                        p.strain, axis == 0 ? "x" : "y", length, p.moving_group, r.stress,
                        r.modulus, r.steps, r.converged ? "" : ", NOT in equilibrium"),
            MessageLevel::info);
        return r;
    }

    /// What a history row of a coupled run is made from (record()).
    struct CoupledSample {
        long relax_steps;
        const coupling::RelaxationResult& relax;
        const measure::Snapshot& snapshot;
        double t_mean, t_min, t_max; ///< grain temperatures (area-weighted mean) (°C)
        const Mat2& strain;          ///< affine fit of the grain centres since the start
    };

    /// history.csv of a coupled run: one row per increment (quasi-static) or output step
    /// (dynamic), then the borehole wall, each boundary group's reaction and each probe.
    HistorySchema<CoupledSample> history_schema() const {
        using S = const CoupledSample&;
        HistorySchema<CoupledSample> h;
        h.add("increment", "1", "thermal increment (dynamic: output step) count",
              [this](S) { return static_cast<double>(increment_); });
        h.add("time_s", "s", "thermal time", [this](S) { return driver_.time(); });
        h.add("fourier_number", "1", "t κ / L² (L the lattice's x extent; 0 without a lattice)",
              [this](S) { return fourier(driver_.time()); });
        h.add("dem_steps", "1", "DEM steps so far",
              [this](S) { return static_cast<double>(world_.step_count()); });
        h.add("relax_steps", "1", "DEM steps of this increment's ramp and relaxation",
              [](S x) { return static_cast<double>(x.relax_steps); });
        h.add("equilibrium_ratio", "1", "unbalanced over reference force at the record",
              [](S x) { return x.relax.ratio; });
        h.add("in_equilibrium", "1", "1 when the ratio is below relax_tolerance",
              [](S x) { return x.relax.converged ? 1.0 : 0.0; });
        h.add("temperature_mean_C", "°C", "area-weighted mean grain temperature",
              [](S x) { return x.t_mean; });
        h.add("temperature_min_C", "°C", "lowest grain temperature", [](S x) { return x.t_min; });
        h.add("temperature_max_C", "°C", "highest grain temperature", [](S x) { return x.t_max; });
        h.add("kinetic_energy_J", "J", "kinetic energy of the grains",
              [](S x) { return x.snapshot.kinetic_energy; });
        add_contact_and_crack_columns(h);
        add_mean_stress_columns(h);
        h.add("strain_xx", "1", "ε_xx of the affine fit of the grain centres",
              [](S x) { return x.strain(0, 0); });
        h.add("strain_yy", "1", "ε_yy (the same fit)", [](S x) { return x.strain(1, 1); });
        h.add("strain_xy", "1", "ε_xy (the same fit)", [](S x) { return x.strain(0, 1); });
        h.add("grain_stress_max_Pa", "Pa", "largest |principal stress| of a free grain",
              [](S x) { return x.snapshot.largest_grain_stress; });
        if (borehole_)
            h.add("borehole_temperature_C", "°C", "prescribed borehole wall temperature",
                  [this](S) { return borehole_->temperature(driver_.time()); });
        for (const std::string& g : boundary_groups_) {
            const std::vector<int>* grains = &prepared_.groups.at(g);
            for (int axis = 0; axis < 2; ++axis)
                h.add(fmt::format("boundary_{}_force_{}_N", g, axis == 0 ? "x" : "y"), "N",
                      fmt::format("{} component of the force the grains of group '{}' receive",
                                  axis == 0 ? "x" : "y", g),
                      [this, grains, axis](S) {
                          return measure::group_force(world_, *grains)[axis];
                      });
        }
        if (driver_.lattice())
            for (const auto& p : sc_.thermal->probes) {
                const std::array<double, 3> at = p.position;
                h.add(fmt::format("probe_{}_C", p.name), "°C", "lattice temperature at the probe",
                      [this, at](S) { return driver_.lattice()->temperature_at(at); });
            }
        return h;
    }

    void record(long relax_steps, const coupling::RelaxationResult& relax) {
        recorded_step_ = world_.step_count();
        const dem::Grains& g = world_.grains();
        const measure::Snapshot s = measure::snapshot(world_);
        double t_mean = 0.0, t_min = 1e300, t_max = -1e300, area = 0.0;
        for (int i = 0; i < g.size(); ++i) {
            t_mean += g.area[i] * g.temperature[i];
            area += g.area[i];
            t_min = std::min(t_min, g.temperature[i]);
            t_max = std::max(t_max, g.temperature[i]);
        }
        const Mat2 strain = measure::affine_strain(reference_positions_, g.position);
        write_history_row(
            history_.row({relax_steps, relax, s, t_mean / area, t_min, t_max, strain}), &world_);
    }

    /// An output time: the run's own files of it, then the user's outputs.
    void output_snapshot() { write_snapshot(driver_.time(), &world_); }

    /// Profiles, grains and lattice VTK at an output time.
    void write_snapshot_files() {
        profiles_.add(driver_.time(), fourier(driver_.time()), world_, driver_.lattice());
        out_->vtk(world_, driver_.time());
        if (const Lattice2D* lat = driver_.lattice())
            out_->lattice_vtk(driver_.time(), lat->cells(), lat->centre(0), lat->spacing(),
                              lat->temperatures());
    }

    /// Output times of the run: [thermal] output_times_s (or the end for [heating]).
    std::vector<double> output_times() const {
        std::vector<double> t;
        if (sc_.thermal) t = sc_.thermal->output_times;
        if (t.empty()) t = {driver_.end_time()};
        std::sort(t.begin(), t.end());
        return t;
    }

    // -------------------------------------------------------------------------------------
    // Quasi-static coupling: for each thermal increment (advance_increment)
    //   1. advance the temperature field to the increment's end time,
    //   2. project it to the grains and ramp their shapes to it (thermal expansion),
    //   3. relax the mechanics until equilibrium (or the step cap: a warning); an increment
    //      in which a bond breaks is undone and run as two halves (adaptive increments),
    //   4. record the equilibrium state (history row; profiles and VTK at output times).
    // -------------------------------------------------------------------------------------
    /// The increments' end times (the base increments and the output times, on the field's
    /// step: the lattice advances in whole steps) and the first output still ahead.
    void begin_quasi_static() {
        output_times_ = output_times();
        halving_.emplace(driver_.end_time() / sc_.coupling->increments,
                         sc_.coupling->max_subdivisions, driver_.time_step());
        const coupling::IncrementHalving& halving = *halving_;
        const double end = driver_.end_time();
        for (int k = 1; k <= sc_.coupling->increments; ++k)
            times_.push_back(halving.on_step(end * k / sc_.coupling->increments));
        for (double t : output_times_)
            if (t > 0.0) times_.push_back(halving.on_step(t));
        std::sort(times_.begin(), times_.end());
        times_.erase(std::unique(times_.begin(), times_.end()), times_.end());
        next_output_ = 0;
        while (next_output_ < output_times_.size() &&
               halving.on_step(output_times_[next_output_]) <= 0.0)
            ++next_output_; // the state at t = 0 was written already
        if (resumed_at_ >= 0.0)
            while (next_output_ < output_times_.size() &&
                   halving.on_step(output_times_[next_output_]) <= resumed_at_)
                ++next_output_;
        restart_progress_clock();
        if (times_.empty()) stop_reason_ = StopReason::end_time;
    }

    /// The next increment (times_[next_increment_]), in halves where its bonds break. Returns
    /// false for an increment a resumed run had done before its checkpoint (skipped).
    bool quasi_static_increment() {
        const std::size_t k = next_increment_++;
        const double start = k > 0 ? times_[k - 1] : 0.0, t = times_[k];
        if (next_increment_ == times_.size()) stop_reason_ = StopReason::end_time;
        // done before the checkpoint (the lattice's clock may differ from t by rounding)
        if (resumed_at_ >= 0.0 && t <= resumed_at_ + 0.5 * driver_.time_step()) return false;
        if (first_progress_done_ < 0) first_progress_done_ = static_cast<long>(k);
        if (world_.step_count() >= sc_.steps) {
            stop_reason_ = StopReason::steps;
            return true;
        }
        bool interrupted = stop_requested();
        for (const auto& [a, b] : halving_->remaining_parts(start, t, driver_.time()))
            if (!interrupted) interrupted = !advance_increment(a, b, *halving_, output_times_);
        if (interrupted) {
            stop_reason_ = StopReason::interrupted;
            return true;
        }
        if (progress_due()) progress(static_cast<long>(k + 1), static_cast<long>(times_.size()));
        return true;
    }

    /// Everything an increment changes, to redo it in halves.
    struct IncrementStart {
        dem::World world;
        TemperatureDriver::State temperature;
    };

    /// One quasi-static increment from the current state (thermal time `start`) to `end`:
    /// advance the temperature, ramp the grains' shapes, relax, record. An increment that
    /// breaks a bond and can be split is undone (at the end of its ramp, or at the first
    /// equilibrium check after the crack) and run as two halves, recursively
    /// (coupling::IncrementHalving): cracks then start and run in the smallest parts, so the
    /// crack sequence does not depend on the base increment size. Returns false when
    /// interrupted: the increment is abandoned as it is (the outputs written at the stop show
    /// that state; a resumed run redoes the increment from the last checkpoint).
    bool advance_increment(double start, double end, const coupling::IncrementHalving& halving,
                           const std::vector<double>& outputs) {
        const bool splittable = halving.can_split(start, end);
        std::optional<IncrementStart> before;
        if (splittable) before = IncrementStart{world_, driver_.state()};
        const auto thermal_start = clock_type::now();
        driver_.advance_to(end, world_);
        const dem::GrainShapes target =
            coupling::thermal_shapes(world_.grains(), world_.materials(),
                                     driver_.reference_temperature(), sc_.coupling->expansion);
        thermal_wall_ += seconds_since(thermal_start);
        const long ramp = sc_.coupling->expansion_ramp_steps;
        const std::size_t cracks = world_.cracks().size();
        coupling::ramp_shapes(world_, target, ramp);
        coupling::RelaxationSettings settings = settings_;
        settings.stop_at_first_crack = splittable;
        coupling::RelaxationResult r;
        if (!(splittable && world_.cracks().size() > cracks)) r = coupling::relax(world_, settings);
        if (stop_requested()) return false;
        if (splittable && world_.cracks().size() > cracks) {
            relax_steps_undone_ += ramp + r.steps;
            // copy-assigned, not moved: the grain and bond arrays keep their storage, so views
            // of them (the Python package's numpy arrays) stay valid
            world_ = before->world;
            driver_.restore(before->temperature);
            before.reset(); // each half keeps its own copy
            ++subdivisions_;
            const double mid = halving.midpoint(start, end);
            return advance_increment(start, mid, halving, outputs) &&
                   advance_increment(mid, end, halving, outputs);
        }
        r.steps += ramp;
        ++increment_;
        note_relaxation(r);
        if (borehole_) borehole_->after_increment(world_, increment_, driver_.time());
        record(r.steps, r);
        while (next_output_ < outputs.size() && halving.on_step(outputs[next_output_]) <= end) {
            output_snapshot();
            ++next_output_;
        }
        maybe_checkpoint(true);
        return true;
    }

    void note_relaxation(const coupling::RelaxationResult& r) {
        relax_steps_total_ += r.steps;
        relax_steps_max_ = std::max(relax_steps_max_, r.steps);
        if (r.converged) return;
        ++capped_;
        log(fmt::format("warning: increment {} (t = {:.6g} s) not in equilibrium after {} DEM "
                        "steps: ratio {:.3g} > relax_tolerance {:g}; raise [coupling] "
                        "relax_max_steps or use more increments",
                        increment_, driver_.time(), r.steps, r.ratio, settings_.tolerance),
            MessageLevel::warning);
    }

    /// The progress line: `done` of `total` (increments, or DEM steps in dynamic mode), the
    /// time left from this process's rate (a resumed run counts from where it started).
    void progress(long done, long total) {
        const double rate =
            (done - std::max(first_progress_done_, 0L)) / seconds_since(start_time_);
        const std::string line = fmt::format(
            "{} {}/{}, t = {:.6g} s, {} DEM steps, {} cracks, {} left",
            dynamic() ? "step" : "increment", done, total, driver_.time(), world_.step_count(),
            world_.cracks().size(), format_duration((total - done) / std::max(rate, 1e-300)));
        out_->log(line);
        show_progress(line, static_cast<double>(done) / total);
    }

    // -------------------------------------------------------------------------------------
    // Dynamic coupling, one clock: every DEM step advances the mechanics by Δt; every n-th
    // step (n Δt = the lattice step) the lattice advances and the grains take its
    // temperature. Uniform heating updates the temperature every step.
    // -------------------------------------------------------------------------------------
    void begin_dynamic() {
        const double dt = world_.config().time_step;
        dynamic_.every =
            driver_.lattice() ? std::max(1L, std::lround(driver_.time_step() / dt)) : 1L;
        dynamic_.total = std::min(sc_.steps, std::lround(driver_.end_time() / dt));
        output_times_ = output_times();
        next_output_ = 0;
        while (next_output_ < output_times_.size() && output_times_[next_output_] <= 0.0)
            ++next_output_;
        restart_progress_clock();
        first_progress_done_ = world_.step_count();
        if (world_.step_count() >= dynamic_.total) end_dynamic();
    }

    /// One DEM step; the lattice (or the uniform heating) advances on its own steps.
    void dynamic_step() {
        const double dt = world_.config().time_step;
        const long step = world_.step_count() + 1, total = dynamic_.total;
        const std::size_t cracks_before = world_.cracks().size();
        world_.step();
        if (borehole_ && world_.cracks().size() > cracks_before)
            world_.set_crack_stage(cracks_before, world_.time(),
                                   borehole_->temperature(world_.time()));
        if (step % dynamic_.every == 0) {
            const auto thermal_start = clock_type::now();
            driver_.advance_to(step * dt, world_);
            coupling::apply_thermal_expansion(world_, driver_.reference_temperature(),
                                              sc_.coupling->expansion);
            thermal_wall_ += seconds_since(thermal_start);
        }
        if (step % sc_.output_interval == 0 || step == total) {
            ++increment_;
            coupling::RelaxationResult state; // how far from equilibrium the run is
            state.ratio =
                coupling::equilibrium_ratio(world_, coupling::thermal_reference_force(world_));
            state.converged = state.ratio < settings_.tolerance;
            record(0, state);
        }
        while (next_output_ < output_times_.size() &&
               output_times_[next_output_] <= step * dt + 0.5 * dt) {
            output_snapshot();
            ++next_output_;
        }
        if (progress_due()) progress(step, total);
        const bool stop = stop_requested();
        maybe_checkpoint(stop);
        if (stop) {
            stop_reason_ = StopReason::interrupted;
            if (recorded_step_ != world_.step_count()) record(0, {}); // not twice at a step
            return;
        }
        if (step >= total) end_dynamic();
    }

    /// The dynamic run reached its last step: the end time, or the [run] steps cap before it.
    void end_dynamic() {
        const double dt = world_.config().time_step;
        stop_reason_ = dynamic_.total < std::lround(driver_.end_time() / dt) ? StopReason::steps
                                                                             : StopReason::end_time;
        save_checkpoint(); // a later run may start from it
    }

    nlohmann::json summary(double wall) const {
        nlohmann::json materials = nlohmann::json::array();
        for (std::size_t m = 0; m < sc_.materials.size(); ++m) {
            const dem::Material& mat = sc_.materials[m];
            materials.push_back({{"name", mat.name},
                                 {"area_fraction", prepared_.material_fractions[m]},
                                 {"thermal_expansion_per_K", mat.thermal_expansion},
                                 {"conductivity_W_mK", mat.conductivity},
                                 {"heat_capacity_J_kgK", mat.heat_capacity},
                                 {"density_kg_m3", mat.density}});
        }
        const measure::Snapshot last = measure::snapshot(world_);
        nlohmann::json j = {
            {"scenario", sc_.file},
            {"version", THERMODEM_VERSION},
            {"kind", "coupled"},
            {"mode", io::to_string(sc_.coupling->mode)},
            {"grains", world_.grains().size()},
            {"grain_size", grain_size_json(prepared_.grain_sizes)},
            {"bonds", world_.bonds().size()},
            {"bonds_broken", world_.bonds().size() - world_.bonds_intact()},
            {"cracks_tensile", last.cracks_tensile},
            {"cracks_shear", last.cracks_shear},
            {"increments", increment_},
            {"dem_steps", world_.step_count()},
            {"increments_not_in_equilibrium", capped_},
            {"increments_subdivided", subdivisions_},
            {"max_subdivisions",
             dynamic() ? nlohmann::json() : nlohmann::json(sc_.coupling->max_subdivisions)},
            {"dem_steps_undone", relax_steps_undone_},
            {"relax_steps_max", relax_steps_max_},
            {"relax_steps_mean", increment_ > 0 && !dynamic()
                                     ? static_cast<double>(relax_steps_total_) / increment_
                                     : 0.0},
            {"relax_tolerance", settings_.tolerance},
            {"stop_reason", to_string(stop_reason_)},
            {"simulated_time_s", driver_.time()},
            {"time_step_s", world_.config().time_step},
            {"critical_time_step_s", critical_step()},
            {"density_scaling",
             scaling_ ? nlohmann::json{{"critical_time_step_before_s", scaling_->critical_before},
                                       {"mass_factor_mean", scaling_->mass_factor_mean},
                                       {"mass_factor_max", scaling_->mass_factor_max},
                                       {"inertia_factor_mean", scaling_->inertia_factor_mean}}
                      : nlohmann::json()},
            {"reference_temperature_C", driver_.reference_temperature()},
            {"materials", materials},
            {"threads", omp_get_max_threads()},
            {"wall_time_s", wall},
            {"wall_time_thermal_s", thermal_wall_},
            {"youngs_modulus_Pa", nlohmann::json()},
            {"history_columns", history_.description()},
        };
        if (sc_.modulus_probe) {
            j["youngs_modulus_Pa"] =
                std::isfinite(probe_.modulus) ? nlohmann::json(probe_.modulus) : nlohmann::json();
            j["modulus_probe"] = {{"group", sc_.modulus_probe->moving_group},
                                  {"axis", sc_.modulus_probe->axis == 0 ? "x" : "y"},
                                  {"strain", sc_.modulus_probe->strain},
                                  {"stress_Pa", probe_.stress},
                                  {"dem_steps", probe_.steps},
                                  {"in_equilibrium", probe_.converged}};
        }
        add_inherited_summary(j, sc_, prepared_);
        add_warnings(j, prepared_);
        if (borehole_) // the crack rate over a base increment, the lattice's clock within a step
            borehole_->add_summary(j, world_, sc_.coupling->critical_crack_rate,
                                   driver_.end_time() / sc_.coupling->increments,
                                   std::max(driver_.time_step(), 1e-9 * driver_.end_time()));
        if (const Lattice2D* lat = driver_.lattice()) {
            nlohmann::json sides = nlohmann::json::object();
            for (int s = 0; s < 4; ++s)
                sides[kLatticeSideNames[s]] = thermal_condition_json(sc_.thermal->sides[s]);
            j["thermal"] = {{"lattice", "D2Q5"},
                            {"cells", {lat->cells()[0], lat->cells()[1]}},
                            {"spacing_m", lat->spacing()},
                            {"origin_m", {lat->origin()[0], lat->origin()[1]}},
                            {"time_step_s", lat->time_step()},
                            {"tau_min", lat->min_tau()},
                            {"tau_max", lat->max_tau()},
                            {"steps", lat->steps()},
                            {"diffusivity_m2_s", diffusivity_},
                            {"heat_capacity_per_volume_J_m3K", capacity_},
                            {"length_m", length_},
                            {"initial_temperature_C", sc_.thermal->initial_temperature},
                            {"sides", sides},
                            {"cracks", crack_conduction_json()}};
        } else {
            j["heating"] = {{"initial_temperature_C", sc_.heating->initial_temperature},
                            {"final_temperature_C", sc_.heating->final_temperature},
                            {"duration_s", sc_.heating->duration}};
        }
        return j;
    }

    /// The results where the run stands: profiles, section forces, VTK, summary.json.
    /// [thermal.cracks] as applied, with the lattice faces that resist heat at the end (those
    /// of finite conductance, from the final state of the cracks).
    nlohmann::json crack_conduction_json() const {
        const io::CrackConductionSpec& c = sc_.thermal->cracks;
        nlohmann::json contact = nlohmann::json();
        if (c.contact_conductance) contact = *c.contact_conductance;
        return {{"conduction", c.gap ? "gap" : "intact"},
                {"gap_conductivity_W_mK", c.gap_conductivity},
                {"contact_conductance_W_m2K", contact},
                {"resisting_faces", driver_.resisting_faces(world_)}};
    }

    void end() override {
        if (stop_reason_ == StopReason::running) stop_here();
        if (stop_reason_ == StopReason::steps)
            log(fmt::format("warning: stopped at the [run] steps cap ({} DEM steps) at t = {:.6g} "
                            "s, before the end of the thermal run",
                            world_.step_count(), driver_.time()),
                MessageLevel::warning);
        const double wall = seconds_since(start_time_);
        out_->write_text("profiles.csv", profiles_.text());
        if (borehole_ && !dynamic())
            out_->write_text("section_forces.csv", borehole_->section_csv());
        out_->finish(world_, summary(wall), borehole_.has_value());
        outputs_finished(stop_reason_);
        log(fmt::format("done: {} increments, {} DEM steps in {:.1f} s ({:.1f} s thermal), {} "
                        "bonds broken",
                        increment_, world_.step_count(), wall, thermal_wall_,
                        world_.bonds().size() - world_.bonds_intact()));
        tell(fmt::format("done: {} increments, {} DEM steps, results in {}", increment_,
                         world_.step_count(), options_.out_dir));
        if (stop_reason_ == StopReason::interrupted) {
            tell(fmt::format("interrupted at t = {:.6g} s: the outputs so far are in {}",
                             driver_.time(), options_.out_dir),
                 MessageLevel::stop);
            return;
        }
        results_written(sc_.figures);
    }

    dem::World& world_;
    TemperatureDriver driver_;
    ProfileTable profiles_;
    HistorySchema<CoupledSample> history_;       ///< set by begin()
    std::optional<BoreholeMonitor> borehole_;    ///< when the scenario heats a borehole
    std::optional<dem::DensityScaling> scaling_; ///< [coupling] density_scaling
    coupling::RelaxationSettings settings_;
    std::vector<std::string> boundary_groups_;
    std::vector<Vec2> reference_positions_;
    ProbeResult probe_;
    double diffusivity_ = 0.0, capacity_ = 0.0, length_ = 0.0; ///< of the specimen's material
    long increment_ = 0;
    long recorded_step_ = -1;     ///< the DEM step of the last history row
    long subdivisions_ = 0;       ///< quasi-static increments redone as two halves
    long relax_steps_undone_ = 0; ///< DEM steps of the tries that were undone
    std::size_t next_output_ = 0; ///< quasi-static: the next output time's index
    long relax_steps_total_ = 0, relax_steps_max_ = 0;
    int capped_ = 0;
    double thermal_wall_ = 0.0;
    std::uint64_t digest_ = sc_.digest;
    double resumed_at_ = -1.0;      ///< thermal time of the checkpoint a resumed run started from
    long first_progress_done_ = -1; ///< `done` before this process's first progress line
    // the loop's position: quasi-static increments' end times, dynamic steps
    std::vector<double> output_times_; ///< output times (s)
    std::vector<double> times_;        ///< quasi-static: the increments' end times (s)
    std::size_t next_increment_ = 0;
    std::optional<coupling::IncrementHalving> halving_;
    struct {
        long every = 1; ///< DEM steps per lattice step
        long total = 0; ///< the run's last DEM step
    } dynamic_;
};

} // namespace

std::unique_ptr<Driver> make_coupled_run(io::Scenario sc, RunOptions options) {
    return std::make_unique<CoupledRun>(std::move(sc), std::move(options));
}

std::string check_coupled(const io::Scenario& sc) {
    const PreparedWorld p = prepare_world(sc);
    double dt = p.world->config().time_step, critical = p.critical_time_step;
    if (sc.coupling->density_scaling) {
        critical = dem::scale_density_to_median_step(*p.world).critical_after;
        if (!sc.time_step) dt = sc.time_step_fraction * critical;
    }
    std::string text = fmt::format(
        "{}\n  DEM time step {:.4g} s (critical {:.4g} s{}), coupling {}", describe_specimen(p), dt,
        critical, sc.coupling->density_scaling ? ", density-scaled" : "",
        io::to_string(sc.coupling->mode));
    if (sc.thermal) {
        const bool dynamic = sc.coupling->mode == io::CouplingMode::dynamic;
        const auto lat = build_coupled_lattice(
            sc, p, dynamic ? std::optional(p.world->config().time_step) : std::nullopt);
        text += "; " + describe_lattice(*lat);
    }
    return text;
}

} // namespace thermodem::run
