#include "run/mechanical_run.hpp"

#include "common/errors.hpp"
#include "io/checkpoint.hpp"
#include "io/output.hpp"
#include "measure/measurements.hpp"
#include "run/compression_curve.hpp"
#include "run/grain_run.hpp"
#include "run/history_schema.hpp"
#include "run/prepared_world.hpp"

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

/// What a history row of a mechanical run is made from.
struct MechanicalSample {
    const measure::Snapshot& snapshot;
    std::optional<SpecimenStrain> specimen;
};

/// history.csv of a mechanical run (run/history_schema.hpp) with the 2D mean stresses.
HistorySchema<MechanicalSample> history_schema(const dem::World& w, bool specimen_strains) {
    std::vector<std::string> platens;
    for (const dem::Platen& p : w.platens())
        platens.push_back(p.name);
    return mechanical_history<MechanicalSample>(
        platens, "that force over the loaded length × thickness", "contacts in touch",
        specimen_strains, add_mean_stress_columns<MechanicalSample>);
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

/// The progress line of a mechanical run and its completed fraction. A [test] ends by its
/// stop rules, not its step cap: its line tells the strain against the strain cap (its ETA
/// is the bound that cap gives) and, past the peak, the load against the post-peak stop.
std::pair<std::string, double> progress_text(const io::Scenario& sc, const dem::World& world,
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

} // namespace

namespace {

/// A run with grains and no heat: the step loop with its measurements, stop rules and
/// outputs ([stop], [test] laboratory tests, [[platen]] and [[boundary]] loading).
class MechanicalRun final : public GrainRun {
  public:
    MechanicalRun(io::Scenario sc, RunOptions options)
        : GrainRun(std::move(sc), std::move(options)) {}

    RunKind kind() const override { return RunKind::mechanical; }
    std::string_view step_unit() const override { return "DEM steps"; }

  private:
    dem::World& world_() { return *prepared_.world; }

    bool unit() override {
        one_step(world_().step_count() + 1);
        return true;
    }

    void begin() override {
        dem::World& world = world_();
        out_->log(fmt::format("thermodem {} run {} -> {}", THERMODEM_VERSION, sc_.file,
                              options_.out_dir));
        out_->log(fmt::format("specimen: {} -> {} grains, {} bonds", prepared_.specimen_source,
                              world.grains().size(), world.bonds().size()));
        out_->log(describe(prepared_.grain_sizes));
        report_warnings(prepared_, *out_, options_.observer);
        out_->log(
            fmt::format("time step {:.4g} s (critical estimate {:.4g} s, grain {}); {} threads",
                        world.config().time_step, prepared_.critical_time_step,
                        prepared_.critical_grain, omp_get_max_threads()));
        // A compression test also measures the specimen's strains: the affine fit of the grain
        // centres' displacements (loading along y).
        uniaxial_ = sc_.lab_test && sc_.lab_test->type == io::LabTestType::uniaxial_compression;
        reference_positions_ = world.grains().position;
        history_ = history_schema(world, uniaxial_);
        open_outputs(*out_, history_.names(), options_.resume,
                     [this](const SnapshotEvent&) { out_->vtk(world_()); });
        if (options_.resume) {
            resume();
        } else {
            world.step(); // the first step fills the contact lists; record the state it starts from
            record(measure::snapshot(world));
            if (sc_.vtk_interval > 0) write_snapshot(world.time(), &world);
        }
        done_ = world.step_count();
        first_step_ = done_ + 1; // of this process (a resumed run counts from here)
        if (stop_reason_ == StopReason::running && done_ >= sc_.steps)
            stop_reason_ = StopReason::steps;
        restart_progress_clock();
        restart_checkpoint_clock();
    }

    void record(const measure::Snapshot& s) {
        std::optional<SpecimenStrain> specimen;
        const dem::World& world = world_();
        if (uniaxial_) {
            const Mat2 e = measure::affine_strain(reference_positions_, world.grains().position);
            specimen = SpecimenStrain{-e(1, 1), e(0, 0)};
        }
        write_history_row(history_.row({s, specimen}), &world);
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
        st.reference_temperature =
            prepared_.reference_temperature.value_or(std::numeric_limits<double>::quiet_NaN());
        if (final)
            st.stop_reason = std::string(to_string(stop_reason_)), st.stop_detail = stop_detail_;
        io::write_checkpoint(checkpoint_path(), world_(), st);
        out_->log(fmt::format("checkpoint at step {}", world_().step_count()));
        checkpoint_written(world_().step_count());
    }

    std::string checkpoint_path() const { return io::checkpoint_path(options_.out_dir); }

    void resume() {
        dem::World& world = world_();
        const io::RunLoopState st = io::read_checkpoint(checkpoint_path(), world, sc_.digest);
        out_->resume(st.history_bytes, history_.size(), st.vtk_index, st.pvd);
        restore_curve(curve_, st);
        out_->log(fmt::format("resumed from the checkpoint at step {}", world.step_count()));
        checkpoint_written(world.step_count());
        if (!st.stop_reason.empty()) { // the run had ended: write its results again
            stop_reason_ = parse_stop_reason(st.stop_reason);
            stop_detail_ = st.stop_detail;
            finished_before_ = true;
        }
    }

    /// DEM step `step` with its outputs, stop rules and checkpoints.
    void one_step(long step) {
        dem::World& world = world_();
        try {
            world.step();
        } catch (const dem::PenetrationError& e) {
            // A laboratory test whose load has fallen past its peak: the failed specimen is
            // being crushed; the test ends here (E and the peak are measured before).
            if (!sc_.lab_test || !curve_.fallen_below(0.95, sc_.stop_seating_stress)) throw;
            stop_reason_ = StopReason::crushed_after_peak;
            stop_detail_ = e.what();
            out_->log(fmt::format("test ended after its peak: {}", stop_detail_));
            record(measure::snapshot(world));
            return;
        }
        done_ = step;
        const bool output = step % sc_.output_interval == 0 || step == sc_.steps;
        if (output) {
            const measure::Snapshot s = measure::snapshot(world);
            record(s);
            stop_reason_ = curve_stop(sc_, curve_, s.axial_strain);
        }
        if (sc_.vtk_interval > 0 && step % sc_.vtk_interval == 0)
            write_snapshot(world.time(), &world);
        // a stop rule met on this very step ends the run as finished, not interrupted
        if (stop_reason_ == StopReason::running && stop_requested(step))
            stop_reason_ = StopReason::interrupted;
        if (checkpoint_due(sc_, step) || stop_reason_ == StopReason::interrupted)
            save_checkpoint(); // before the rows an interrupted run adds, so a resume matches
        if (stop_reason_ != StopReason::running) {
            if (!output) record(measure::snapshot(world));
            return;
        }
        if (progress_due()) {
            const double rate = (step - first_step_ + 1) / seconds_since(start_time_);
            const auto [line, fraction] = progress_text(sc_, world, curve_, step, rate);
            show_progress(line, fraction);
            out_->log(line);
        }
        if (step >= sc_.steps) stop_reason_ = StopReason::steps;
    }

    /// The last outputs, the final checkpoint and summary.json.
    void end() override {
        dem::World& world = world_();
        if (stop_reason_ == StopReason::running) { // ended by its caller: resumable
            stop_reason_ = StopReason::interrupted;
            save_checkpoint();
            if (recorded_step_ != world.step_count()) record(measure::snapshot(world));
        }
        const bool interrupted = stop_reason_ == StopReason::interrupted;
        // The last state; a [test] always keeps it, for its damage-pattern figure.
        if (!finished_before_ && ((sc_.vtk_interval > 0 && done_ % sc_.vtk_interval != 0) ||
                                  (sc_.lab_test && sc_.vtk_interval == 0)))
            write_snapshot(world.time(), &world);
        if (!interrupted && !finished_before_)
            save_checkpoint(true); // a later run may start from it

        const double wall = seconds_since(start_time_);
        out_->finish(world, summary(wall));
        outputs_finished(stop_reason_);
        out_->log(fmt::format("done: {} steps in {} ({}), {} bonds broken", world.step_count(),
                              format_duration(wall), to_string(stop_reason_),
                              world.bonds().size() - world.bonds_intact()));
        tell(fmt::format("done: {} steps in {}, results in {}", world.step_count(),
                         format_duration(wall), options_.out_dir));
        if (interrupted)
            tell(fmt::format("interrupted at step {}: the outputs so far are in {}",
                             world.step_count(), options_.out_dir),
                 MessageLevel::stop);
        else
            results_written(sc_.figures);
    }

    nlohmann::json summary(double wall) const {
        const dem::World& world = *prepared_.world;
        const measure::Snapshot last = measure::snapshot(world);
        nlohmann::json summary = {
            {"scenario", sc_.file},
            {"version", THERMODEM_VERSION},
            {"grains", world.grains().size()},
            {"grain_size", grain_size_json(prepared_.grain_sizes)},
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
            {"contact_candidates", world.contacts().size()},
            {"threads", omp_get_max_threads()},
            {"wall_time_s", wall},
            {"us_per_grain_step",
             1e6 * wall / (static_cast<double>(world.step_count()) * world.grains().size())},
        };
        if (world.platens().size() >= 2) add_curve_summary(summary, curve_, sc_, prepared_);
        summary["history_columns"] = history_.description();
        add_inherited_summary(summary, sc_, prepared_);
        add_warnings(summary, prepared_);
        return summary;
    }

    HistorySchema<MechanicalSample> history_;
    CompressionCurve curve_;
    std::string stop_detail_;
    bool finished_before_ = false; ///< resumed from the checkpoint a finished run wrote last
    bool uniaxial_ = false;
    std::vector<Vec2> reference_positions_;
    long done_ = 0;           ///< the last DEM step done
    long first_step_ = 1;     ///< the first DEM step of this process
    long recorded_step_ = -1; ///< the step of the last history row
};

} // namespace

std::unique_ptr<Driver> make_mechanical_run(io::Scenario sc, RunOptions options) {
    return std::make_unique<MechanicalRun>(std::move(sc), std::move(options));
}

} // namespace thermodem::run
