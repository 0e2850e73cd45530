// `thermodem calibrate`: searches micro-parameters (bond moduli and thresholds, contact
// stiffness, sweep radius, ...) so that a uniaxial compression test and a Brazilian test
// reproduce target macro-properties (E, σc, σt, optionally ν).
//
// Each evaluation writes the two base scenarios with the trial parameters into
// OUTDIR/runs/eval_NNN/ and runs them as independent `thermodem run` processes, in parallel
// (one core each). The optimiser is NLopt's derivative-free Nelder–Mead (or Subplex, BOBYQA)
// in the logarithms of the parameters, within their bounds, on
//   J = Σ_k (ln(y_k / y_k*))²   (E, σc, σt)   + ((ν − ν*) / ν*)²   (when ν* is given),
// y_k the measured and y_k* the target value. The runs are deterministic and so is the
// optimiser: the same calibration file gives the same fit.
#pragma once

#include "app/run_launcher.hpp"

#include <optional>
#include <string>
#include <toml++/toml.h>
#include <vector>

namespace thermodem::app {

struct CalibrationParameter {
    std::string key;               ///< a [[material]] key, or a [specimen] key (sweep_radius_m)
    std::vector<std::string> tied; ///< keys that keep their base ratio to this one
    double initial = 0, min = 0, max = 0;
};

struct CalibrationSpec {
    std::string file;
    std::string ucs_scenario;       ///< resolved path; empty when no target needs it
    std::string brazilian_scenario; ///< resolved path; empty when no target needs it
    std::string material;           ///< the [[material]] whose keys are searched
    std::vector<CalibrationParameter> parameters;
    std::optional<double> youngs_modulus, compressive_strength, tensile_strength, poisson_ratio;
    int max_evaluations = 40;
    double tolerance = 0.02; ///< stop when every property is within this relative error
    std::string algorithm = "nelder_mead";  ///< nelder_mead | subplex | bobyqa
    double initial_step = 0.3;              ///< first simplex step in ln(parameter)
    toml::table ucs_table, brazilian_table; ///< the base scenarios, read once
};

/// Reads and checks a calibration file (and that its base scenarios load).
CalibrationSpec load_calibration(const std::string& path);

struct CalibrationOptions {
    std::string out_dir;
    int jobs = 2;         ///< runs at once of the local launcher
    bool progress = true; ///< a line per evaluation on stderr
    bool figures = true;
    RunLauncher* launcher = nullptr; ///< where the runs run; null: this machine, `jobs` at once
    int run_threads = 1;             ///< each run's --threads
};

/// Runs the calibration; returns the process exit code.
int run_calibration(const CalibrationSpec& spec, const CalibrationOptions& options);

} // namespace thermodem::app
