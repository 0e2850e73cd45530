#include "run/mechanical_run.hpp"

#include "common/errors.hpp"
#include "io/checkpoint.hpp"
#include "io/output.hpp"
#include "measure/measurements.hpp"
#include "measure/measurements3.hpp"
#include "run/compression_curve.hpp"
#include "run/grain_run.hpp"
#include "run/history_schema.hpp"
#include "run/prepared_world.hpp"
#include "run/prepared_world3.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <limits>
#include <omp.h>
#include <optional>

namespace thermodem::run {

namespace {

nlohmann::json number_or_null(double x) {
    return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}

/// Axial (compression > 0) and lateral (extension > 0) strain of the specimen.
struct SpecimenStrain {
    double axial, lateral;
};

/// What a history row of a mechanical run is made from (measure::Snapshot or Snapshot3).
template <class Snapshot> struct MechanicalSample {
    const Snapshot& snapshot;
    std::optional<SpecimenStrain> specimen;
};

/// The types of a mechanical run of one dimension.
template <class Prepared> struct Dimension;
template <> struct Dimension<PreparedWorld> {
    using World = dem::World;
    using Snapshot = measure::Snapshot;
    using Position = Vec2;
};
template <> struct Dimension<PreparedWorld3> {
    using World = dem::World3;
    using Snapshot = measure::Snapshot3;
    using Position = Vec3;
};

// ---- 2D: loading along y over the loaded length × thickness ----

/// history.csv of a 2D mechanical run (run/history_schema.hpp) with the 2D mean stresses.
HistorySchema<MechanicalSample<measure::Snapshot>> history_schema(const dem::World& w,
                                                                  bool specimen_strains) {
    std::vector<std::string> platens;
    for (const dem::Platen& p : w.platens())
        platens.push_back(p.name);
    return mechanical_history<MechanicalSample<measure::Snapshot>>(
        platens, "that force over the loaded length × thickness", "contacts in touch",
        specimen_strains, add_mean_stress_columns<MechanicalSample<measure::Snapshot>>);
}

measure::Snapshot snapshot_of(const PreparedWorld& p) {
    return measure::snapshot(*p.world);
}

/// The specimen strains from the affine fit of the grain centres (loading along y).
SpecimenStrain specimen_strain(const std::vector<Vec2>& reference, const std::vector<Vec2>& now) {
    const Mat2 e = measure::affine_strain(reference, now);
    return {-e(1, 1), e(0, 0)};
}

/// The world the Driver's history rows and snapshots pass to the observer (2D only).
const dem::World* observed(const dem::World& w) {
    return &w;
}

void log_specimen(const PreparedWorld& p, io::RunOutput& out, RunObserver* observer) {
    const dem::World& w = *p.world;
    out.log(fmt::format("specimen: {} -> {} grains, {} bonds", p.specimen_source, w.grains().size(),
                        w.bonds().size()));
    out.log(describe(p.grain_sizes));
    report_warnings(p, out, observer);
    out.log(fmt::format("time step {:.4g} s (critical estimate {:.4g} s, grain {}); {} threads",
                        w.config().time_step, p.critical_time_step, p.critical_grain,
                        omp_get_max_threads()));
}

/// E, peak stress and strain at peak of a compression; for a Brazilian test the peak force and
/// σt (Eq. 27) instead of E.
void add_curve_summary(nlohmann::json& summary, const CompressionCurve& curve,
                       const io::Scenario& sc, const PreparedWorld& prepared) {
    const nlohmann::json at_peak =
        curve.strain.empty() ? nlohmann::json() : nlohmann::json(curve.strain[curve.peak]);
    if (sc.lab_test) {
        summary["test"] = io::to_string(sc.lab_test->type);
        summary["strain_rate_per_s"] = sc.lab_test->strain_rate;
    }
    if (sc.lab_test && sc.lab_test->type == io::LabTestType::brazilian) {
        // The platen stress is the force over the loaded length D and the thickness t.
        const double diameter = prepared.upper.x() - prepared.lower.x();
        const double peak_force = curve.peak_stress() * diameter * sc.thickness;
        summary["diameter_m"] = diameter;
        summary["peak_force_N"] = peak_force;
        summary["tensile_strength_Pa"] =
            measure::brazilian_tensile_strength(peak_force, diameter, sc.thickness);
        summary["displacement_at_peak_m"] =
            curve.strain.empty() ? nlohmann::json()
                                 : nlohmann::json(curve.strain[curve.peak] *
                                                  (prepared.upper.y() - prepared.lower.y()));
        return;
    }
    summary["youngs_modulus_Pa"] = number_or_null(curve.modulus());
    summary["peak_stress_Pa"] = curve.peak_stress();
    summary["strain_at_peak"] = at_peak;
    if (curve.specimen_strains()) {
        summary["youngs_modulus_definition"] = "specimen strain (affine fit of the grain centres)";
        summary["youngs_modulus_platen_Pa"] = number_or_null(curve.platen_modulus());
        summary["specimen_strain_at_peak"] = curve.axial[curve.peak];
        summary["poisson_ratio"] = number_or_null(curve.poisson_ratio());
    }
}

/// The 2D summary.json keys: the grain sizes, the contacts in the list, a test's results
/// (with two platens), an inherited specimen's, the plausibility warnings.
void add_specimen_summary(nlohmann::json& summary, const CompressionCurve& curve,
                          const io::Scenario& sc, const PreparedWorld& prepared) {
    summary["grain_size"] = grain_size_json(prepared.grain_sizes);
    summary["contact_candidates"] = prepared.world->contacts().size();
    if (prepared.world->platens().size() >= 2) add_curve_summary(summary, curve, sc, prepared);
    add_inherited_summary(summary, sc, prepared);
    add_warnings(summary, prepared);
}

// ---- 3D: compression along z over the mean cross-section, a disc loaded along y ----

/// The six components of the specimen's Love–Weber stress (σ_ij, i ≤ j).
void add_stress_columns3(HistorySchema<MechanicalSample<measure::Snapshot3>>& h) {
    static constexpr const char* kAxes = "xyz";
    static constexpr int kComponents[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {1, 2}, {0, 2}};
    for (const auto& component : kComponents) {
        const int i = component[0], j = component[1]; // (clang 14 captures no bindings)
        h.add(fmt::format("stress_{}{}_Pa", kAxes[i], kAxes[j]), "Pa",
              fmt::format("σ_{}{}: Love–Weber stress of the specimen (its tessellation's volume)",
                          kAxes[i], kAxes[j]),
              [i, j](const MechanicalSample<measure::Snapshot3>& x) {
                  return 0.5 * (x.snapshot.mean_stress(i, j) + x.snapshot.mean_stress(j, i));
              });
    }
}

/// history.csv of a 3D run; the lateral strain is the mean of the x and y strains.
HistorySchema<MechanicalSample<measure::Snapshot3>> history_schema(const dem::World3& w,
                                                                   bool specimen_strains) {
    std::vector<std::string> platens;
    for (const dem::Platen3& p : w.platens())
        platens.push_back(p.name);
    return mechanical_history<MechanicalSample<measure::Snapshot3>>(
        platens, "that force over the loaded area",
        "grain pairs in touch (with at least one touching feature pair)", specimen_strains,
        add_stress_columns3);
}

measure::Snapshot3 snapshot_of(const PreparedWorld3& p) {
    return measure::snapshot(*p.world, p.specimen_volume);
}

/// Loading along z; the lateral strain is the mean of the x and y strains.
SpecimenStrain specimen_strain(const std::vector<Vec3>& reference, const std::vector<Vec3>& now) {
    const Mat3 e = measure::affine_strain<3>(reference, now);
    return {-e(2, 2), 0.5 * (e(0, 0) + e(1, 1))};
}

const dem::World* observed(const dem::World3&) {
    return nullptr;
}

void log_specimen(const PreparedWorld3& p, io::RunOutput& out, RunObserver*) {
    const dem::World3& w = *p.world;
    out.log(fmt::format("3D specimen: {} -> {} grains, {} bonds", p.specimen_source,
                        w.grains().size(), w.bonds().size()));
    out.log(describe(p.grain_sizes, kGrainSize3));
    out.log(fmt::format("time step {:.4g} s (critical estimate {:.4g} s); {} threads",
                        w.config().time_step, p.critical_time_step, omp_get_max_threads()));
}

/// E, ν and the peak of a compression; the peak force and σt = 2P/(π D t) of a disc.
void add_test_summary3(nlohmann::json& summary, const CompressionCurve& curve,
                       const io::LabTestSpec& t, const PreparedWorld3& prepared) {
    summary["test"] = io::to_string(t.type);
    summary["strain_rate_per_s"] = t.strain_rate;
    const Vec3 size = prepared.upper - prepared.lower;
    const double loaded_area = prepared.world->platens()[0].loaded_area;
    if (t.type == io::LabTestType::brazilian) {
        // the platen stress is the force over the loaded area D t, D the disc's x extent
        // (the diameter the platens load along y)
        const double diameter = size.x(), thickness = size.z();
        const double peak_force = curve.peak_stress() * loaded_area;
        summary["diameter_m"] = diameter;
        summary["thickness_m"] = thickness;
        summary["peak_force_N"] = peak_force;
        summary["tensile_strength_Pa"] =
            measure::brazilian_tensile_strength(peak_force, diameter, thickness);
        summary["displacement_at_peak_m"] =
            curve.strain.empty() ? nlohmann::json()
                                 : nlohmann::json(curve.strain[curve.peak] * size.y());
        return;
    }
    summary["height_m"] = size.z();
    summary["loaded_area_m2"] = loaded_area;
    summary["youngs_modulus_Pa"] = number_or_null(curve.modulus());
    summary["youngs_modulus_definition"] = "specimen strain (affine fit of the grain centres)";
    summary["youngs_modulus_platen_Pa"] = number_or_null(curve.platen_modulus());
    summary["poisson_ratio"] = number_or_null(curve.poisson_ratio());
    summary["peak_stress_Pa"] = curve.peak_stress();
    summary["strain_at_peak"] =
        curve.strain.empty() ? nlohmann::json() : nlohmann::json(curve.strain[curve.peak]);
    if (curve.specimen_strains()) summary["specimen_strain_at_peak"] = curve.axial[curve.peak];
}

/// The 3D summary.json keys: the dimension, the grain sizes (equivalent spheres), the
/// specimen's volume, the candidate grain pairs, a test's results.
void add_specimen_summary(nlohmann::json& summary, const CompressionCurve& curve,
                          const io::Scenario& sc, const PreparedWorld3& prepared) {
    nlohmann::json grain_size = grain_size_json(prepared.grain_sizes);
    grain_size["definition"] = "equivalent sphere diameter (6 V / pi)^(1/3) of the cell";
    summary["grain_size"] = grain_size;
    summary["dimension"] = 3;
    summary["specimen_volume_m3"] = prepared.specimen_volume;
    summary["contact_candidates"] = prepared.world->candidates().size();
    if (sc.lab_test) add_test_summary3(summary, curve, *sc.lab_test, prepared);
}

// ---- both ----

/// The step of the last history row a checkpoint's history holds (its run may have stopped
/// after or before writing the row of the checkpoint's step), so that a resumed run ended at
/// once does not write that row twice; -1 for a checkpoint that did not say.
long recorded_step(const io::RunLoopState& st) {
    const auto it = st.counters.find("recorded_step");
    return it == st.counters.end() ? -1 : static_cast<long>(it->second);
}

/// The progress line of a mechanical run and its completed fraction. A [test] ends by its
/// stop rules, not its step cap: its line tells the strain against the strain cap (its ETA
/// is the bound that cap gives) and, past the peak, the load against the post-peak stop.
template <class World>
std::pair<std::string, double> progress_text(const io::Scenario& sc, const World& world,
                                             const CompressionCurve& curve, long step,
                                             double rate) {
    if (!sc.lab_test || curve.strain.empty()) {
        const double fraction = static_cast<double>(step) / sc.steps;
        return {fmt::format("step {}/{} ({:.0f}%), t = {:.4g} s, {:.0f} steps/s, {} left", step,
                            sc.steps, 100.0 * fraction, world.time(), rate,
                            format_duration((sc.steps - step) / rate)),
                fraction};
    }
    const io::LabTestSpec& t = *sc.lab_test;
    const double strain = curve.strain.back();
    const double strain_rate = strain / std::max(world.time(), 1e-300); // per simulated second
    const double seconds_to_cap =
        (t.max_strain - strain) / std::max(strain_rate, 1e-300) / world.config().time_step / rate;
    std::string load = fmt::format("load {:.4g} MPa", curve.stress.back() / 1e6);
    double fraction = strain / t.max_strain;
    if (curve.past_peak(t.seating_stress)) { // the post-peak stop approaches
        const double fall = (curve.peak_stress() - curve.stress.back()) /
                            ((1.0 - t.stop_after_peak_fraction) * curve.peak_stress());
        fraction = std::max(fraction, std::clamp(fall, 0.0, 1.0));
        load += fmt::format(", {:.0f}% of its peak {:.4g} MPa (stops below {:.0f}%)",
                            100 * curve.stress.back() / curve.peak_stress(),
                            curve.peak_stress() / 1e6, 100 * t.stop_after_peak_fraction);
    }
    return {fmt::format("step {}, axial strain {:.3g} (stops by {:g}), {}, {:.0f} steps/s, at "
                        "most {} left",
                        step, strain, t.max_strain, load, rate, format_duration(seconds_to_cap)),
            fraction};
}

/// A run with grains and no heat, 2D (MechanicalRun<PreparedWorld>) or 3D: the step loop with
/// its measurements, stop rules and outputs ([stop], [test] laboratory tests, and in 2D
/// [[platen]] and [[boundary]] loading).
template <class Prepared> class MechanicalRun final : public GrainRunOf<Prepared> {
    using Base = GrainRunOf<Prepared>;
    using World = typename Dimension<Prepared>::World;
    using Snapshot = typename Dimension<Prepared>::Snapshot;
    using Sample = MechanicalSample<Snapshot>;
    using Base::out_, Base::prepared_, Base::sc_, Base::stop_reason_, Base::options_,
        Base::start_time_;

  public:
    MechanicalRun(io::Scenario sc, RunOptions options) : Base(std::move(sc), std::move(options)) {}

    RunKind kind() const override { return RunKind::mechanical; }
    std::string_view step_unit() const override { return "DEM steps"; }

  private:
    World& world_() { return *prepared_.world; }

    bool unit() override {
        one_step(world_().step_count() + 1);
        return true;
    }

    void begin() override {
        World& world = world_();
        out_->log(fmt::format("thermodem {} run {} -> {}", THERMODEM_VERSION, sc_.file,
                              options_.out_dir));
        log_specimen(prepared_, *out_, options_.observer);
        // A compression test also measures the specimen's strains: the affine fit of the grain
        // centres' displacements.
        uniaxial_ = sc_.lab_test && sc_.lab_test->type == io::LabTestType::uniaxial_compression;
        reference_positions_ = world.grains().position;
        history_ = history_schema(world, uniaxial_);
        this->open_outputs(*out_, history_.names(), options_.resume,
                           [this](const SnapshotEvent&) { out_->vtk(world_()); });
        if (options_.resume) {
            resume();
        } else {
            world.step(); // the first step fills the contact lists; record the state it starts from
            record(snapshot_of(prepared_));
            if (sc_.vtk_interval > 0) this->write_snapshot(world.time(), observed(world));
        }
        done_ = world.step_count();
        first_step_ = done_ + 1; // of this process (a resumed run counts from here)
        if (stop_reason_ == StopReason::running && done_ >= sc_.steps)
            stop_reason_ = StopReason::steps;
        this->restart_progress_clock();
        this->restart_checkpoint_clock();
    }

    void record(const Snapshot& s) {
        std::optional<SpecimenStrain> specimen;
        const World& world = world_();
        if (uniaxial_) specimen = specimen_strain(reference_positions_, world.grains().position);
        this->write_history_row(history_.row({s, specimen}), observed(world));
        recorded_step_ = world.step_count();
        if (s.platens.size() >= 2)
            curve_.add(s.axial_strain, 0.5 * (s.platens[0].stress + s.platens[1].stress));
        if (specimen) {
            curve_.axial.push_back(specimen->axial);
            curve_.lateral.push_back(specimen->lateral);
        }
    }

    void save_checkpoint(bool final = false) {
        io::RunLoopState st;
        st.scenario_digest = sc_.digest;
        st.history_bytes = out_->history_bytes();
        st.vtk_index = out_->vtk_index();
        st.pvd = out_->pvd();
        save_curve(curve_, st);
        st.counters["recorded_step"] = recorded_step_;
        if constexpr (Prepared::dimension == 2)
            st.reference_temperature =
                prepared_.reference_temperature.value_or(std::numeric_limits<double>::quiet_NaN());
        if (final)
            st.stop_reason = std::string(to_string(stop_reason_)), st.stop_detail = stop_detail_;
        io::write_checkpoint(checkpoint_path(), world_(), st);
        out_->log(fmt::format("checkpoint at step {}", world_().step_count()));
        this->checkpoint_written(world_().step_count());
    }

    std::string checkpoint_path() const { return io::checkpoint_path(options_.out_dir); }

    void resume() {
        World& world = world_();
        const io::RunLoopState st = io::read_checkpoint(checkpoint_path(), world, sc_.digest);
        out_->resume(st.history_bytes, history_.size(), st.vtk_index, st.pvd);
        restore_curve(curve_, st);
        recorded_step_ = recorded_step(st);
        out_->log(fmt::format("resumed from the checkpoint at step {}", world.step_count()));
        this->checkpoint_written(world.step_count());
        if (!st.stop_reason.empty()) { // the run had ended: write its results again
            stop_reason_ = parse_stop_reason(st.stop_reason);
            stop_detail_ = st.stop_detail;
            finished_before_ = true;
        }
    }

    /// DEM step `step` with its outputs, stop rules and checkpoints.
    void one_step(long step) {
        World& world = world_();
        try {
            world.step();
        } catch (const dem::PenetrationError& e) {
            // A laboratory test whose load has fallen past its peak: the failed specimen is
            // being crushed; the test ends here (E and the peak are measured before).
            if (!sc_.lab_test || !curve_.fallen_below(0.95, sc_.stop_seating_stress)) throw;
            stop_reason_ = StopReason::crushed_after_peak;
            stop_detail_ = e.what();
            out_->log(fmt::format("test ended after its peak: {}", stop_detail_));
            record(snapshot_of(prepared_));
            return;
        }
        done_ = step;
        const bool output = step % sc_.output_interval == 0 || step == sc_.steps;
        if (output) {
            const Snapshot s = snapshot_of(prepared_);
            record(s);
            stop_reason_ = curve_stop(sc_, curve_, s.axial_strain);
        }
        if (sc_.vtk_interval > 0 && step % sc_.vtk_interval == 0)
            this->write_snapshot(world.time(), observed(world));
        // a stop rule met on this very step ends the run as finished, not interrupted
        if (stop_reason_ == StopReason::running && this->stop_requested(step))
            stop_reason_ = StopReason::interrupted;
        if (this->checkpoint_due(sc_, step) || stop_reason_ == StopReason::interrupted)
            save_checkpoint(); // before the rows an interrupted run adds, so a resume matches
        if (stop_reason_ != StopReason::running) {
            if (!output) record(snapshot_of(prepared_));
            return;
        }
        if (this->progress_due()) {
            const double rate = (step - first_step_ + 1) / seconds_since(start_time_);
            const auto [line, fraction] = progress_text(sc_, world, curve_, step, rate);
            this->show_progress(line, fraction);
            out_->log(line);
        }
        if (step >= sc_.steps) stop_reason_ = StopReason::steps;
    }

    /// The last outputs, the final checkpoint and summary.json.
    void end() override {
        World& world = world_();
        if (stop_reason_ == StopReason::running) { // ended by its caller: resumable
            stop_reason_ = StopReason::interrupted;
            save_checkpoint();
            if (recorded_step_ != world.step_count()) record(snapshot_of(prepared_));
        }
        const bool interrupted = stop_reason_ == StopReason::interrupted;
        // The last state; a [test] always keeps it, for its damage-pattern figure.
        if (!finished_before_ && ((sc_.vtk_interval > 0 && done_ % sc_.vtk_interval != 0) ||
                                  (sc_.lab_test && sc_.vtk_interval == 0)))
            this->write_snapshot(world.time(), observed(world));
        if (!interrupted && !finished_before_)
            save_checkpoint(true); // a later run may start from it

        const double wall = seconds_since(start_time_);
        out_->finish(world, summary(wall));
        this->outputs_finished(stop_reason_);
        out_->log(fmt::format("done: {} steps in {} ({}), {} bonds broken", world.step_count(),
                              format_duration(wall), to_string(stop_reason_),
                              world.bonds().size() - world.bonds_intact()));
        this->tell(fmt::format("done: {} steps in {}, results in {}", world.step_count(),
                               format_duration(wall), options_.out_dir));
        if (interrupted)
            this->tell(fmt::format("interrupted at step {}: the outputs so far are in {}",
                                   world.step_count(), options_.out_dir),
                       MessageLevel::stop);
        else
            this->results_written(sc_.figures);
    }

    nlohmann::json summary(double wall) const {
        const World& world = *prepared_.world;
        const Snapshot last = snapshot_of(prepared_);
        nlohmann::json summary = {
            {"scenario", sc_.file},
            {"version", THERMODEM_VERSION},
            {"grains", world.grains().size()},
            {"bonds", world.bonds().size()},
            {"bonds_broken", world.bonds().size() - world.bonds_intact()},
            {"cracks_tensile", last.cracks_tensile},
            {"cracks_shear", last.cracks_shear},
            {"steps", world.step_count()},
            {"stop_reason", to_string(stop_reason_)},
            {"stop_detail", stop_detail_},
            {"simulated_time_s", world.time()},
            {"time_step_s", world.config().time_step},
            {"critical_time_step_s", prepared_.critical_time_step},
            {"broad_phase_rebuilds", world.broad_phase_rebuilds()},
            {"threads", omp_get_max_threads()},
            {"wall_time_s", wall},
            {"us_per_grain_step",
             1e6 * wall / (static_cast<double>(world.step_count()) * world.grains().size())},
        };
        summary["history_columns"] = history_.description();
        add_specimen_summary(summary, curve_, sc_, prepared_);
        return summary;
    }

    HistorySchema<Sample> history_;
    CompressionCurve curve_;
    std::string stop_detail_;
    bool finished_before_ = false; ///< resumed from the checkpoint a finished run wrote last
    bool uniaxial_ = false;
    std::vector<typename Dimension<Prepared>::Position> reference_positions_;
    long done_ = 0;           ///< the last DEM step done
    long first_step_ = 1;     ///< the first DEM step of this process
    long recorded_step_ = -1; ///< the step of the last history row
};

} // namespace

std::unique_ptr<Driver> make_mechanical_run(io::Scenario sc, RunOptions options) {
    return std::make_unique<MechanicalRun<PreparedWorld>>(std::move(sc), std::move(options));
}

std::unique_ptr<Driver> make_mechanical_run3(io::Scenario sc, RunOptions options) {
    return std::make_unique<MechanicalRun<PreparedWorld3>>(std::move(sc), std::move(options));
}

} // namespace thermodem::run
