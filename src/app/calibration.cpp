#include "app/calibration.hpp"

#include "app/child_runs.hpp"
#include "app/interrupt.hpp"
#include "app/run_launcher.hpp"
#include "common/errors.hpp"
#include "io/scenario.hpp"
#include "io/scenario_reader.hpp"
#include "run/prepared_world.hpp"

#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <nlopt.hpp>
#include <sstream>

namespace thermodem::app {

namespace fs = std::filesystem;

namespace {

/// The table of a base scenario that holds `key`: [specimen] for its own keys, otherwise the
/// calibrated [[material]].
toml::table& material_table(toml::table& scenario, const std::string& material,
                            const std::string& where) {
    if (toml::array* materials = scenario["material"].as_array())
        for (toml::node& m : *materials)
            if (toml::table* t = m.as_table();
                t && t->at_path("name").value_or(std::string{}) == material)
                return *t;
    throw InputError(fmt::format("{}: no [[material]] is named '{}'", where, material));
}

toml::table& table_for(toml::table& scenario, const std::string& key, const std::string& material,
                       const std::string& where) {
    toml::table* specimen = scenario["specimen"].as_table();
    if (specimen && (key == "sweep_radius_m" || specimen->contains(key))) return *specimen;
    return material_table(scenario, material, where);
}

double base_value(toml::table& scenario, const std::string& key, const std::string& material,
                  const std::string& where) {
    const auto v = table_for(scenario, key, material, where)[key].value<double>();
    if (!v || !(*v > 0.0))
        throw InputError(fmt::format("{}: key '{}' has no positive number in the base scenario "
                                     "(a calibrated parameter must have one)",
                                     where, key));
    return *v;
}

CalibrationParameter read_parameter(io::Section s, toml::table& base, const std::string& material,
                                    const std::string& base_file) {
    CalibrationParameter p;
    p.key = s.string("key");
    const std::string where = fmt::format("{} (base of {})", base_file, s.where("key"));
    const double value = base_value(base, p.key, material, where);
    p.tied = s.strings("tied");
    for (const std::string& t : p.tied)
        base_value(base, t, material, where);
    p.min = s.number("min", io::Bounds::positive());
    p.max = s.number("max", io::Bounds::positive());
    if (p.max <= p.min) s.fail("max", fmt::format("must be > min = {:g}", p.min));
    p.initial = s.number("initial", value, {p.min, p.max, false, false});
    s.finish();
    return p;
}

/// Sets each parameter (and its tied keys, at their base ratio) to `values` in a scenario.
void apply_parameters(toml::table& scenario, const CalibrationSpec& spec,
                      const std::vector<double>& values, const std::string& where) {
    for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
        const CalibrationParameter& p = spec.parameters[i];
        const double base = base_value(scenario, p.key, spec.material, where);
        for (const std::string& t : p.tied) {
            const double ratio = base_value(scenario, t, spec.material, where) / base;
            table_for(scenario, t, spec.material, where).insert_or_assign(t, values[i] * ratio);
        }
        table_for(scenario, p.key, spec.material, where).insert_or_assign(p.key, values[i]);
    }
}

/// Writes the base scenario (read once, at the start) with the trial parameters.
void write_trial(const std::string& base_file, const toml::table& base, const CalibrationSpec& spec,
                 const std::vector<double>& values, const std::string& out) {
    toml::table scenario = base;
    apply_parameters(scenario, spec, values, base_file);
    write_scenario_copy(base_file, std::move(scenario), out, "thermodem calibrate");
}

struct Measured {
    double youngs_modulus = std::numeric_limits<double>::quiet_NaN();
    double compressive_strength = std::numeric_limits<double>::quiet_NaN();
    double tensile_strength = std::numeric_limits<double>::quiet_NaN();
    double poisson_ratio = std::numeric_limits<double>::quiet_NaN();
    std::string failure; ///< why a run gave no result; empty when both ran
};

double json_number(const nlohmann::json& j, const char* key) {
    return j.contains(key) && j[key].is_number() ? j[key].get<double>()
                                                 : std::numeric_limits<double>::quiet_NaN();
}

class Calibration {
  public:
    Calibration(const CalibrationSpec& spec, const CalibrationOptions& options)
        : spec_(spec), options_(options), local_launcher_(options.jobs),
          launcher_(options.launcher ? *options.launcher : local_launcher_),
          start_(std::chrono::steady_clock::now()) {
        // A folder of an earlier calibration: its results go (only the files this writes).
        const fs::path out = options.out_dir;
        try {
            fs::remove_all(out / "runs");
            for (const char* f : {"fit_history.csv", "fit_history.csv.partial", "fit_history.png",
                                  "best_material.toml", "calibration.json", "calibration.log"})
                fs::remove(out / f);
            fs::create_directories(out / "runs");
        } catch (const fs::filesystem_error& e) {
            throw InputError(fmt::format("{}: cannot prepare the calibration folder ({})",
                                         options.out_dir, e.code().message()));
        }
        log_.open(fs::path(options.out_dir) / "calibration.log");
        history_.open(fs::path(options.out_dir) / "fit_history.csv.partial");
        if (!log_ || !history_)
            throw InputError(
                fmt::format("{}: cannot write the calibration folder", options.out_dir));
        history_ << "evaluation";
        for (const CalibrationParameter& p : spec.parameters)
            history_ << "," << p.key;
        history_ << ",youngs_modulus_Pa,compressive_strength_Pa,tensile_strength_Pa,"
                    "poisson_ratio,objective,wall_s,status\n";
    }

    /// J at the parameters exp(x); also records the evaluation.
    double objective(const std::vector<double>& x) {
        std::vector<double> values;
        for (double v : x)
            values.push_back(std::exp(v));
        const auto t0 = std::chrono::steady_clock::now();
        const int k = ++evaluations_;
        const Measured m = measure(k, values);
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double j = m.failure.empty() ? misfit(m) : 1e3;
        history_ << k;
        for (double v : values)
            history_ << "," << fmt::format("{:.9g}", v);
        history_ << fmt::format(",{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.3f},{}\n", m.youngs_modulus,
                                m.compressive_strength, m.tensile_strength, m.poisson_ratio, j,
                                wall, m.failure.empty() ? "ok" : "failed");
        history_.flush();
        if (j < best_objective_)
            best_objective_ = j, best_ = k, best_values_ = values, best_measured_ = m;
        report(k, values, m, j, wall);
        return j;
    }

    int evaluations() const { return evaluations_; }
    int best() const { return best_; }
    double best_objective() const { return best_objective_; }

    /// fit_history.csv into place, best_material.toml, calibration.json, figures.
    void finish(const std::string& stop) {
        history_.close();
        fs::rename(fs::path(options_.out_dir) / "fit_history.csv.partial",
                   fs::path(options_.out_dir) / "fit_history.csv");
        write_snippet();
        write_summary(stop);
        if (options_.figures) make_calibration_figures();
    }

    void log(const std::string& line, bool also_stderr = true) {
        log_ << line << "\n";
        log_.flush();
        if (also_stderr && options_.progress) fmt::print(stderr, "{}\n", line);
    }

  private:
    std::string run_dir(int k) const {
        return (fs::path(options_.out_dir) / "runs" / fmt::format("eval_{:03d}", k)).string();
    }

    Measured measure(int k, const std::vector<double>& values) {
        const std::string dir = run_dir(k);
        fs::create_directories(dir);
        struct Job {
            std::string name, base;
            const toml::table* table;
        };
        std::vector<Job> jobs;
        if (!spec_.ucs_scenario.empty())
            jobs.push_back({"compression", spec_.ucs_scenario, &spec_.ucs_table});
        if (!spec_.brazilian_scenario.empty())
            jobs.push_back({"brazilian", spec_.brazilian_scenario, &spec_.brazilian_table});
        std::vector<ChildRun> runs;
        for (const Job& job : jobs) {
            const std::string scenario = fmt::format("{}/{}.toml", dir, job.name);
            write_trial(job.base, *job.table, spec_, values, scenario);
            if (k == 1) io::load_scenario(scenario); // a bad key fails here, with its message
            runs.push_back({job.name, scenario, fmt::format("{}/{}", dir, job.name),
                            fmt::format("{}/{}.log", dir, job.name), options_.run_threads});
        }
        const std::vector<int> exit_codes = launcher_.run(runs);
        Measured m;
        for (std::size_t i = 0; i < jobs.size(); ++i) {
            const Job& job = jobs[i];
            if (exit_codes[i] != 0) {
                m.failure +=
                    fmt::format("{} run exit {} (see {}); ", job.name, exit_codes[i], runs[i].log);
                continue;
            }
            std::ifstream f(fmt::format("{}/{}/summary.json", dir, job.name));
            const nlohmann::json s = nlohmann::json::parse(f);
            if (job.name == "compression") {
                m.youngs_modulus = json_number(s, "youngs_modulus_Pa");
                m.compressive_strength = json_number(s, "peak_stress_Pa");
                m.poisson_ratio = json_number(s, "poisson_ratio");
            } else {
                m.tensile_strength = json_number(s, "tensile_strength_Pa");
            }
        }
        return m;
    }

    double misfit(const Measured& m) const {
        double j = 0.0;
        const auto log_term = [&](const std::optional<double>& target, double value) {
            if (!target) return;
            j += std::isfinite(value) && value > 0 ? std::pow(std::log(value / *target), 2) : 1e2;
        };
        log_term(spec_.youngs_modulus, m.youngs_modulus);
        log_term(spec_.compressive_strength, m.compressive_strength);
        log_term(spec_.tensile_strength, m.tensile_strength);
        if (spec_.poisson_ratio)
            j += std::isfinite(m.poisson_ratio)
                     ? std::pow((m.poisson_ratio - *spec_.poisson_ratio) / *spec_.poisson_ratio, 2)
                     : 1e2;
        return j;
    }

    void report(int k, const std::vector<double>& values, const Measured& m, double j,
                double wall) {
        std::string line = fmt::format("eval {}/{}:", k, spec_.max_evaluations);
        for (std::size_t i = 0; i < values.size(); ++i)
            line += fmt::format(" {} {:.4g}", spec_.parameters[i].key, values[i]);
        const auto show = [&](const char* name, const std::optional<double>& target, double v,
                              double unit, const char* units) {
            if (!target) return;
            line += fmt::format(" | {} {:.4g}{}{} ({:+.1f}%)", name, v / unit, *units ? " " : "",
                                units, 100.0 * (v / *target - 1.0));
        };
        show("E", spec_.youngs_modulus, m.youngs_modulus, 1e9, "GPa");
        show("sc", spec_.compressive_strength, m.compressive_strength, 1e6, "MPa");
        show("st", spec_.tensile_strength, m.tensile_strength, 1e6, "MPa");
        show("nu", spec_.poisson_ratio, m.poisson_ratio, 1.0, "");
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        line += fmt::format(" | J {:.4g} (best {:.4g}, eval {}) | {:.0f} s, at most {:.0f} min "
                            "left",
                            j, best_objective_, best_, wall,
                            (spec_.max_evaluations - k) * elapsed / k / 60.0);
        if (!m.failure.empty()) line += " | " + m.failure;
        log(line);
    }

    void write_snippet() const {
        std::ostringstream s;
        s << fmt::format(
            "# Calibrated by thermodem calibrate {} (evaluation {} of {}, J = {:.4g}).\n",
            spec_.file, best_, evaluations_, best_objective_);
        const auto show = [&](const char* name, const std::optional<double>& target, double v) {
            if (target)
                s << fmt::format("#   {}: {:.4g} (target {:.4g}, {:+.1f}%)\n", name, v, *target,
                                 100.0 * (v / *target - 1.0));
        };
        show("youngs_modulus_Pa", spec_.youngs_modulus, best_measured_.youngs_modulus);
        show("compressive_strength_Pa", spec_.compressive_strength,
             best_measured_.compressive_strength);
        show("tensile_strength_Pa", spec_.tensile_strength, best_measured_.tensile_strength);
        show("poisson_ratio", spec_.poisson_ratio, best_measured_.poisson_ratio);
        const std::string base =
            spec_.ucs_scenario.empty() ? spec_.brazilian_scenario : spec_.ucs_scenario;
        toml::table scenario = spec_.ucs_scenario.empty() ? spec_.brazilian_table : spec_.ucs_table;
        std::vector<double> values = best_values_;
        if (values.empty())
            for (const CalibrationParameter& p : spec_.parameters)
                values.push_back(p.initial);
        apply_parameters(scenario, spec_, values, base);
        std::string specimen_keys; // [specimen] keys differ between scenarios: comments only
        for (std::size_t i = 0; i < spec_.parameters.size(); ++i)
            if (&table_for(scenario, spec_.parameters[i].key, spec_.material, base) ==
                scenario["specimen"].as_table())
                specimen_keys += fmt::format("{} = {:.6g}\n", spec_.parameters[i].key, values[i]);
        s << "[[material]]\n" << material_table(scenario, spec_.material, base) << "\n";
        if (!specimen_keys.empty()) s << "\n# in [specimen]:\n# " << specimen_keys;
        std::ofstream(fs::path(options_.out_dir) / "best_material.toml") << s.str();
    }

    void write_summary(const std::string& stop) const {
        nlohmann::json params = nlohmann::json::object();
        for (std::size_t i = 0; i < best_values_.size(); ++i)
            params[spec_.parameters[i].key] = best_values_[i];
        const auto opt = [](const std::optional<double>& v) {
            return v ? nlohmann::json(*v) : nlohmann::json();
        };
        const auto num = [](double v) {
            return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
        };
        const nlohmann::json j = {
            {"calibration", spec_.file},
            {"algorithm", spec_.algorithm},
            {"evaluations", evaluations_},
            {"stop_reason", stop},
            {"best_evaluation", best_},
            {"best_run_folder", best_ > 0 ? run_dir(best_) : ""},
            {"objective", best_objective_},
            {"parameters", params},
            {"target",
             {{"youngs_modulus_Pa", opt(spec_.youngs_modulus)},
              {"compressive_strength_Pa", opt(spec_.compressive_strength)},
              {"tensile_strength_Pa", opt(spec_.tensile_strength)},
              {"poisson_ratio", opt(spec_.poisson_ratio)}}},
            {"measured",
             {{"youngs_modulus_Pa", num(best_measured_.youngs_modulus)},
              {"compressive_strength_Pa", num(best_measured_.compressive_strength)},
              {"tensile_strength_Pa", num(best_measured_.tensile_strength)},
              {"poisson_ratio", num(best_measured_.poisson_ratio)}}},
            {"wall_time_s",
             std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count()},
        };
        std::ofstream(fs::path(options_.out_dir) / "calibration.json") << j.dump(2) << "\n";
    }

    void make_calibration_figures() {
        if (run_python_module("calibration_figures", {options_.out_dir}) != 0)
            log("warning: the fit figure failed");
        if (best_ > 0)
            for (const char* test : {"compression", "brazilian"})
                if (fs::exists(fs::path(run_dir(best_)) / test / "summary.json"))
                    make_figures((fs::path(run_dir(best_)) / test).string());
    }

    const CalibrationSpec& spec_;
    const CalibrationOptions& options_;
    LocalRunLauncher local_launcher_;
    RunLauncher& launcher_; ///< options.launcher, or the local one
    std::chrono::steady_clock::time_point start_;
    std::ofstream log_, history_;
    int evaluations_ = 0;
    int best_ = 0;
    double best_objective_ = std::numeric_limits<double>::infinity();
    std::vector<double> best_values_;
    Measured best_measured_;
};

nlopt::algorithm algorithm_of(const std::string& name) {
    if (name == "subplex") return nlopt::LN_SBPLX;
    if (name == "bobyqa") return nlopt::LN_BOBYQA;
    return nlopt::LN_NELDERMEAD;
}

} // namespace

CalibrationSpec load_calibration(const std::string& path) {
    const toml::table root = io::parse_toml_file(path);
    io::Section top(root, path, "");
    CalibrationSpec spec;
    spec.file = path;
    io::Section c = top.table("calibration");
    spec.ucs_scenario = resolve_relative_to(path, c.string("compression_scenario", ""));
    spec.brazilian_scenario = resolve_relative_to(path, c.string("brazilian_scenario", ""));
    spec.material = c.string("material");
    spec.max_evaluations = static_cast<int>(c.integer("max_evaluations", 40, 1, 100000));
    spec.tolerance = c.number("tolerance", 0.02, {0.0, 1.0, true, true});
    spec.algorithm = c.choice("algorithm", {"nelder_mead", "subplex", "bobyqa"}, "nelder_mead");
    spec.initial_step = c.number("initial_step", 0.3, {0.0, 3.0, true, false});
    io::Section t = top.table("target");
    spec.youngs_modulus = t.optional_number("youngs_modulus_Pa", io::Bounds::positive());
    spec.compressive_strength =
        t.optional_number("compressive_strength_Pa", io::Bounds::positive());
    spec.tensile_strength = t.optional_number("tensile_strength_Pa", io::Bounds::positive());
    spec.poisson_ratio = t.optional_number("poisson_ratio", {0.0, 0.5, true, true});
    t.finish();
    const bool needs_ucs = spec.youngs_modulus || spec.compressive_strength || spec.poisson_ratio;
    if (!needs_ucs && !spec.tensile_strength)
        t.fail("youngs_modulus_Pa", "give at least one target (youngs_modulus_Pa, "
                                    "compressive_strength_Pa, tensile_strength_Pa, poisson_ratio)");
    const auto check_base = [&](std::string& file, bool needed, const char* key, const char* type) {
        if (!needed) {
            file.clear();
            return;
        }
        if (file.empty()) c.fail(key, fmt::format("missing: the targets need a {} test", type));
        const io::Scenario sc = io::load_scenario(file);
        if (!sc.lab_test || io::to_string(sc.lab_test->type) != type)
            c.fail(key, fmt::format("{} has no [test] type = \"{}\"", file, type));
    };
    check_base(spec.ucs_scenario, needs_ucs, "compression_scenario", "uniaxial_compression");
    check_base(spec.brazilian_scenario, spec.tensile_strength.has_value(), "brazilian_scenario",
               "brazilian");
    c.finish();
    if (!spec.ucs_scenario.empty()) spec.ucs_table = toml::parse_file(spec.ucs_scenario);
    if (!spec.brazilian_scenario.empty())
        spec.brazilian_table = toml::parse_file(spec.brazilian_scenario);
    const bool ucs = !spec.ucs_scenario.empty();
    toml::table& base_table = ucs ? spec.ucs_table : spec.brazilian_table;
    const std::string& base = ucs ? spec.ucs_scenario : spec.brazilian_scenario;
    for (io::Section& p : top.tables("parameter"))
        spec.parameters.push_back(read_parameter(p, base_table, spec.material, base));
    if (spec.parameters.empty())
        top.fail("[[parameter]]", "missing: give at least one [[parameter]] to search");
    top.finish();
    return spec;
}

int run_calibration(const CalibrationSpec& spec, const CalibrationOptions& options) {
    Calibration cal(spec, options);
    const std::size_t n = spec.parameters.size();
    nlopt::opt opt(algorithm_of(spec.algorithm), static_cast<unsigned>(n));
    std::vector<double> x, lo, hi, step;
    for (const CalibrationParameter& p : spec.parameters) {
        x.push_back(std::log(p.initial));
        lo.push_back(std::log(p.min));
        hi.push_back(std::log(p.max));
        step.push_back(spec.initial_step);
    }
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_initial_step(step);
    opt.set_maxeval(spec.max_evaluations);
    // Every property within `tolerance`: J below (number of targets) × ln(1 + tol)².
    const int targets = (spec.youngs_modulus ? 1 : 0) + (spec.compressive_strength ? 1 : 0) +
                        (spec.tensile_strength ? 1 : 0) + (spec.poisson_ratio ? 1 : 0);
    opt.set_stopval(targets * std::pow(std::log1p(spec.tolerance), 2));
    opt.set_xtol_rel(1e-4);
    // NLopt turns an exception from the objective into a bare "nlopt failure": keep it and
    // rethrow it after the optimiser has stopped.
    struct Context {
        Calibration* calibration;
        std::exception_ptr error;
    } context{&cal, nullptr};
    opt.set_min_objective(
        [](const std::vector<double>& v, std::vector<double>&, void* data) {
            auto* c = static_cast<Context*>(data);
            if (interrupt_requested()) throw nlopt::forced_stop();
            try {
                return c->calibration->objective(v);
            } catch (...) {
                c->error = std::current_exception();
                throw nlopt::forced_stop();
            }
        },
        &context);
    cal.log(fmt::format("thermodem {} calibrate {} -> {}: {} parameters, {} algorithm, at most {} "
                        "evaluations, runs {}",
                        THERMODEM_VERSION, spec.file, options.out_dir, n, spec.algorithm,
                        spec.max_evaluations,
                        options.launcher ? std::string("on the given executor")
                                         : fmt::format("{} at once", options.jobs)));
    std::string stop;
    double best = 0.0;
    try {
        const nlopt::result r = opt.optimize(x, best);
        stop = r == nlopt::STOPVAL_REACHED   ? "tolerance"
               : r == nlopt::MAXEVAL_REACHED ? "max_evaluations"
               : r == nlopt::XTOL_REACHED    ? "parameters_converged"
                                             : fmt::format("nlopt_{}", static_cast<int>(r));
    } catch (const nlopt::forced_stop&) {
        if (context.error) std::rethrow_exception(context.error);
        stop = "interrupted";
    } catch (const nlopt::roundoff_limited&) {
        stop = "roundoff_limited";
    }
    cal.finish(stop);
    cal.log(fmt::format("done: {} evaluations ({}), best J {:.4g} at evaluation {}; "
                        "{}/best_material.toml",
                        cal.evaluations(), stop, cal.best_objective(), cal.best(),
                        options.out_dir));
    return stop == "interrupted" ? kExitInterrupted : 0;
}

} // namespace thermodem::app
