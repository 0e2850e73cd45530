// `thermodem study borehole`: the paper's thermal gradient cracking study (§4.3, Figs. 14–16)
// in one command. Runs the homogeneous specimen and the heterogeneous one for each seed as
// child `thermodem run` processes (at most `jobs` at once), then tools/borehole_study.py
// compares them: broken bonds against the borehole temperature (Fig. 15), the bond forces
// across the horizontal section before cracking (Fig. 16), crack snapshots (Fig. 14), the
// paper's findings checked one by one (study.json, report.md, study_sheet.png).
//
// OUTDIR/scenarios/   the scenarios as run (the heterogeneous one once per seed)
// OUTDIR/runs/NAME/   each run's folder and NAME.log (NAME = homogeneous, heterogeneous_seedN)
#pragma once

#include "app/run_launcher.hpp"

#include <string>
#include <vector>

namespace thermodem::app {

struct BoreholeStudyOptions {
    std::string homogeneous, heterogeneous; ///< scenario files
    std::string out_dir;
    std::vector<long> seeds = {1}; ///< [run] seed of the heterogeneous runs
    int jobs = 2;                  ///< runs at once (the local launcher's)
    bool progress = true;
    RunLauncher* launcher = nullptr; ///< where the runs run; null: this machine, `jobs` at once
    int run_threads = 1;             ///< each run's --threads
};

/// Runs the study; returns the process exit code.
int run_borehole_study(const BoreholeStudyOptions& options);

} // namespace thermodem::app
