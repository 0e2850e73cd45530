#include "run/mechanical_run3.hpp"

#include "common/errors.hpp"
#include "io/checkpoint.hpp"
#include "io/output.hpp"
#include "measure/measurements.hpp"
#include "measure/measurements3.hpp"
#include "run/compression_curve.hpp"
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

/// Axial (compression > 0) and lateral (mean of the two others, extension > 0) strain.
struct SpecimenStrain3 {
    double axial, lateral;
};

struct MechanicalSample3 {
    const measure::Snapshot3& snapshot;
    std::optional<SpecimenStrain3> specimen;
};

/// The six components of the specimen's Love–Weber stress (σ_ij, i ≤ j).
void add_stress_columns3(HistorySchema<MechanicalSample3>& h) {
    static constexpr const char* kAxes = "xyz";
    static constexpr int kComponents[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {1, 2}, {0, 2}};
    for (const auto& component : kComponents) {
        const int i = component[0], j = component[1]; // (clang 14 captures no bindings)
        h.add(fmt::format("stress_{}{}_Pa", kAxes[i], kAxes[j]), "Pa",
              fmt::format("σ_{}{}: Love–Weber stress of the specimen (its tessellation's volume)",
                          kAxes[i], kAxes[j]),
              [i, j](const MechanicalSample3& x) {
                  return 0.5 * (x.snapshot.mean_stress(i, j) + x.snapshot.mean_stress(j, i));
              });
    }
}

/// history.csv of a 3D run (run/history_schema.hpp); the lateral strain is the mean of the x
/// and y strains.
HistorySchema<MechanicalSample3> history_schema3(const dem::World3& w, bool specimen_strains) {
    std::vector<std::string> platens;
    for (const dem::Platen3& p : w.platens())
        platens.push_back(p.name);
    return mechanical_history<MechanicalSample3>(
        platens, "that force over the loaded area",
        "grain pairs in touch (with at least one touching feature pair)", specimen_strains,
        add_stress_columns3);
}

class MechanicalRun3 final : public Driver {
  public:
    MechanicalRun3(io::Scenario sc, RunOptions options)
        : Driver(std::move(options)), sc_(checked_for_resume(std::move(sc), options_)),
          prepared_(prepare_world3(sc_)) {}

    RunKind kind() const override { return RunKind::mechanical; }
    const io::Scenario& scenario() const override { return sc_; }
    std::string_view step_unit() const override { return "DEM steps"; }
    StopReason stop_reason() const override { return stop_reason_; }
    dem::World3* world3() override { return prepared_.world.get(); }

    void start() override {
        if (started_) return;
        started_ = true;
        out_.emplace(open_run_output(sc_, options_));
        logged([&] { begin(); });
    }

    long advance(long n) override {
        long done = 0;
        logged([&] {
            while (done < n && stop_reason_ == StopReason::running) {
                one_step(w3().step_count() + 1);
                ++done;
            }
        });
        return done;
    }

    int finish() override {
        if (finished_) return exit_code();
        finished_ = true;
        logged([&] { end(); });
        return exit_code();
    }

  private:
    static io::Scenario checked_for_resume(io::Scenario sc, const RunOptions& options) {
        if (options.resume)
            io::check_checkpoint(io::checkpoint_path(options.out_dir), sc.digest, 3);
        return sc;
    }
    dem::World3& w3() { return *prepared_.world; }
    const dem::World3& w3() const { return *prepared_.world; }
    int exit_code() const { return stop_reason_ == StopReason::interrupted ? kExitInterrupted : 0; }

    template <class F> void logged(F f) {
        try {
            f();
        } catch (const RunError& e) {
            out_->log(fmt::format("run stopped: {}", e.what()));
            throw;
        }
    }

    void begin() {
        dem::World3& w = w3();
        out_->log(fmt::format("thermodem {} run {} -> {}", THERMODEM_VERSION, sc_.file,
                              options_.out_dir));
        out_->log(fmt::format("3D specimen: {} -> {} grains, {} bonds", prepared_.specimen_source,
                              w.grains().size(), w.bonds().size()));
        out_->log(describe(prepared_.grain_sizes, kGrainSize3));
        out_->log(fmt::format("time step {:.4g} s (critical estimate {:.4g} s); {} threads",
                              w.config().time_step, prepared_.critical_time_step,
                              omp_get_max_threads()));
        uniaxial_ = sc_.lab_test && sc_.lab_test->type == io::LabTestType::uniaxial_compression;
        reference_positions_ = w.grains().position;
        history_ = history_schema3(w, uniaxial_);
        open_outputs(*out_, history_.names(), options_.resume,
                     [this](const SnapshotEvent&) { out_->vtk(w3()); });
        if (options_.resume) {
            resume();
        } else {
            w.step(); // the first step fills the contact lists; record the state it starts from
            record();
            if (sc_.vtk_interval > 0) write_snapshot(w.time(), nullptr);
        }
        done_ = w.step_count();
        first_step_ = done_ + 1;
        if (stop_reason_ == StopReason::running && done_ >= sc_.steps)
            stop_reason_ = StopReason::steps;
        restart_progress_clock();
        restart_checkpoint_clock();
    }

    measure::Snapshot3 record() {
        const dem::World3& w = w3();
        const measure::Snapshot3 s = measure::snapshot(w, prepared_.specimen_volume);
        std::optional<SpecimenStrain3> specimen;
        if (uniaxial_) {
            const Mat3 e = measure::affine_strain<3>(reference_positions_, w.grains().position);
            specimen = SpecimenStrain3{-e(2, 2), 0.5 * (e(0, 0) + e(1, 1))};
        }
        write_history_row(history_.row({s, specimen}), nullptr);
        recorded_step_ = w.step_count();
        if (s.platens.size() >= 2)
            curve_.add(s.axial_strain, 0.5 * (s.platens[0].stress + s.platens[1].stress));
        if (specimen) {
            curve_.axial.push_back(specimen->axial);
            curve_.lateral.push_back(specimen->lateral);
        }
        return s;
    }

    std::string checkpoint_path() const { return io::checkpoint_path(options_.out_dir); }

    void save_checkpoint(bool final = false) {
        io::RunLoopState st;
        st.scenario_digest = sc_.digest;
        st.history_bytes = out_->history_bytes();
        st.vtk_index = out_->vtk_index();
        st.pvd = out_->pvd();
        save_curve(curve_, st);
        if (final)
            st.stop_reason = std::string(to_string(stop_reason_)), st.stop_detail = stop_detail_;
        io::write_checkpoint(checkpoint_path(), w3(), st);
        out_->log(fmt::format("checkpoint at step {}", w3().step_count()));
        checkpoint_written(w3().step_count());
    }

    void resume() {
        dem::World3& w = w3();
        const io::RunLoopState st = io::read_checkpoint(checkpoint_path(), w, sc_.digest);
        out_->resume(st.history_bytes, history_.size(), st.vtk_index, st.pvd);
        restore_curve(curve_, st);
        out_->log(fmt::format("resumed from the checkpoint at step {}", w.step_count()));
        checkpoint_written(w.step_count());
        if (!st.stop_reason.empty()) { // the run had ended: write its results again
            stop_reason_ = parse_stop_reason(st.stop_reason);
            stop_detail_ = st.stop_detail;
            finished_before_ = true;
        }
    }

    /// DEM step `step` with its outputs, stop rules and checkpoints.
    void one_step(long step) {
        dem::World3& w = w3();
        try {
            w.step();
        } catch (const dem::PenetrationError& e) {
            // A laboratory test whose load has fallen past its peak: the failed specimen is
            // being crushed; the test ends here (E and the peak are measured before).
            if (!sc_.lab_test || !curve_.fallen_below(0.95, sc_.stop_seating_stress)) throw;
            stop_reason_ = StopReason::crushed_after_peak;
            stop_detail_ = e.what();
            out_->log(fmt::format("test ended after its peak: {}", stop_detail_));
            record();
            return;
        }
        done_ = step;
        const bool output = step % sc_.output_interval == 0 || step == sc_.steps;
        if (output) {
            const measure::Snapshot3 s = record();
            stop_reason_ = curve_stop(sc_, curve_, s.axial_strain);
        }
        if (sc_.vtk_interval > 0 && step % sc_.vtk_interval == 0) write_snapshot(w.time(), nullptr);
        if (stop_reason_ == StopReason::running && stop_requested(step))
            stop_reason_ = StopReason::interrupted;
        if (checkpoint_due(sc_, step) || stop_reason_ == StopReason::interrupted) save_checkpoint();
        if (stop_reason_ != StopReason::running) {
            if (!output) record();
            return;
        }
        if (progress_due()) {
            const auto [line, fraction] = progress_line(step);
            show_progress(line, fraction);
            out_->log(line);
        }
        if (step >= sc_.steps) stop_reason_ = StopReason::steps;
    }

    /// The progress line and the completed fraction: of the step cap, or for a [test] of its
    /// strain cap (it ends by its stop rules) with the load against its peak.
    std::pair<std::string, double> progress_line(long step) const {
        const double rate = (step - first_step_ + 1) / seconds_since(start_time_);
        if (!sc_.lab_test || curve_.strain.empty()) {
            const double fraction = static_cast<double>(step) / sc_.steps;
            return {fmt::format("step {}/{} ({:.0f}%), t = {:.4g} s, {:.0f} steps/s, {} left", step,
                                sc_.steps, 100 * fraction, w3().time(), rate,
                                format_duration((sc_.steps - step) / rate)),
                    fraction};
        }
        const double max_strain = sc_.lab_test->max_strain;
        return {fmt::format("step {}, axial strain {:.3g} (stops by {:g}), load {:.4g} MPa (peak "
                            "{:.4g} MPa), {:.0f} steps/s",
                            step, curve_.strain.back(), max_strain, curve_.stress.back() / 1e6,
                            curve_.peak_stress() / 1e6, rate),
                std::clamp(curve_.strain.back() / max_strain, 0.0, 1.0)};
    }

    void end() {
        dem::World3& w = w3();
        if (stop_reason_ == StopReason::running) {
            stop_reason_ = StopReason::interrupted;
            save_checkpoint();
            if (recorded_step_ != w.step_count()) record();
        }
        const bool interrupted = stop_reason_ == StopReason::interrupted;
        if (!finished_before_ && ((sc_.vtk_interval > 0 && done_ % sc_.vtk_interval != 0) ||
                                  (sc_.lab_test && sc_.vtk_interval == 0)))
            write_snapshot(w.time(), nullptr);
        if (!interrupted && !finished_before_) save_checkpoint(true);
        const double wall = seconds_since(start_time_);
        out_->finish(w, summary(wall));
        outputs_finished(stop_reason_);
        out_->log(fmt::format("done: {} steps in {} ({}), {} bonds broken", w.step_count(),
                              format_duration(wall), to_string(stop_reason_),
                              w.bonds().size() - w.bonds_intact()));
        tell(fmt::format("done: {} steps in {}, results in {}", w.step_count(),
                         format_duration(wall), options_.out_dir));
        if (interrupted)
            tell(fmt::format("interrupted at step {}: the outputs so far are in {}", w.step_count(),
                             options_.out_dir),
                 MessageLevel::stop);
        else
            results_written(sc_.figures);
    }

    /// E, ν and the peak of a compression; the peak force and σt = 2P/(π D t) of a disc.
    void add_test_summary(nlohmann::json& summary) const {
        const io::LabTestSpec& t = *sc_.lab_test;
        summary["test"] = io::to_string(t.type);
        summary["strain_rate_per_s"] = t.strain_rate;
        const Vec3 size = prepared_.upper - prepared_.lower;
        if (t.type == io::LabTestType::brazilian) {
            // the platen stress is the force over the loaded area D t, D the disc's x extent
            // (the diameter the platens load along y)
            const double diameter = size.x(), thickness = size.z();
            const double peak_force = curve_.peak_stress() * w3().platens()[0].loaded_area;
            summary["diameter_m"] = diameter;
            summary["thickness_m"] = thickness;
            summary["peak_force_N"] = peak_force;
            summary["tensile_strength_Pa"] =
                measure::brazilian_tensile_strength(peak_force, diameter, thickness);
            summary["displacement_at_peak_m"] =
                curve_.strain.empty() ? nlohmann::json()
                                      : nlohmann::json(curve_.strain[curve_.peak] * size.y());
            return;
        }
        summary["height_m"] = size.z();
        summary["loaded_area_m2"] = w3().platens()[0].loaded_area;
        summary["youngs_modulus_Pa"] = number_or_null(curve_.modulus());
        summary["youngs_modulus_definition"] = "specimen strain (affine fit of the grain centres)";
        summary["youngs_modulus_platen_Pa"] = number_or_null(curve_.platen_modulus());
        summary["poisson_ratio"] = number_or_null(curve_.poisson_ratio());
        summary["peak_stress_Pa"] = curve_.peak_stress();
        summary["strain_at_peak"] =
            curve_.strain.empty() ? nlohmann::json() : nlohmann::json(curve_.strain[curve_.peak]);
        if (curve_.specimen_strains())
            summary["specimen_strain_at_peak"] = curve_.axial[curve_.peak];
    }

    nlohmann::json summary(double wall) const {
        const dem::World3& w = w3();
        const measure::Snapshot3 last = measure::snapshot(w, prepared_.specimen_volume);
        nlohmann::json grain_size = grain_size_json(prepared_.grain_sizes);
        grain_size["definition"] = "equivalent sphere diameter (6 V / pi)^(1/3) of the cell";
        nlohmann::json summary = {
            {"scenario", sc_.file},
            {"version", THERMODEM_VERSION},
            {"dimension", 3},
            {"grains", w.grains().size()},
            {"grain_size", grain_size},
            {"specimen_volume_m3", prepared_.specimen_volume},
            {"bonds", w.bonds().size()},
            {"bonds_broken", w.bonds().size() - w.bonds_intact()},
            {"cracks_tensile", last.cracks_tensile},
            {"cracks_shear", last.cracks_shear},
            {"steps", w.step_count()},
            {"stop_reason", to_string(stop_reason_)},
            {"stop_detail", stop_detail_},
            {"simulated_time_s", w.time()},
            {"time_step_s", w.config().time_step},
            {"critical_time_step_s", prepared_.critical_time_step},
            {"broad_phase_rebuilds", w.broad_phase_rebuilds()},
            {"contact_candidates", w.candidates().size()},
            {"threads", omp_get_max_threads()},
            {"wall_time_s", wall},
            {"us_per_grain_step",
             1e6 * wall / (static_cast<double>(w.step_count()) * w.grains().size())},
        };
        if (sc_.lab_test) add_test_summary(summary);
        summary["history_columns"] = history_.description();
        return summary;
    }

    io::Scenario sc_;
    PreparedWorld3 prepared_;
    std::optional<io::RunOutput> out_;
    StopReason stop_reason_ = StopReason::running;
    HistorySchema<MechanicalSample3> history_;
    CompressionCurve curve_;
    std::string stop_detail_;
    bool finished_before_ = false;
    bool uniaxial_ = false;
    std::vector<Vec3> reference_positions_;
    long done_ = 0;
    long first_step_ = 1;
    long recorded_step_ = -1;
};

} // namespace

std::unique_ptr<Driver> make_mechanical_run3(io::Scenario sc, RunOptions options) {
    return std::make_unique<MechanicalRun3>(std::move(sc), std::move(options));
}

} // namespace thermodem::run
