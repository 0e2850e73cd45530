// thermodem command line: run, check, figures, calibrate, study and sweep. A sweep, and a
// calibration or study on another executor than this machine's processes, continue in the
// Python package's command line (python3 -m thermodem), which this process becomes.
#include "app/borehole_study.hpp"
#include "app/calibration.hpp"
#include "app/child_runs.hpp"
#include "app/cli_observer.hpp"
#include "app/installation.hpp"
#include "app/interrupt.hpp"
#include "common/errors.hpp"
#include "thermodem/simulation.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>

using namespace thermodem;

namespace {

/// How many ranks an MPI launcher (mpiexec, srun) started this program on (1: none).
long mpi_ranks() {
    long ranks = 1;
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "SLURM_STEP_NUM_TASKS"})
        if (const char* value = std::getenv(name))
            ranks = std::max(ranks, std::strtol(value, nullptr, 10));
    return ranks;
}

} // namespace

int main(int argc, char** argv) {
    CLI::App cli{"thermodem: thermo-mechanically coupled DEM of sphero-polygon grains"};
    cli.require_subcommand(1);
    cli.set_version_flag("--version", THERMODEM_VERSION);

    std::string scenario_path, out_dir;
    int threads = 0;
    bool quiet = false, no_figures = false;
    CLI::App* run_command = cli.add_subcommand("run", "run a scenario and write its results");
    run_command->add_option("scenario", scenario_path, "scenario TOML file")->required();
    run_command->add_option("-o,--output", out_dir, "output folder")->required();
    run_command->add_option("--threads", threads, "OpenMP threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
    run_command->add_flag("--quiet", quiet, "no progress lines");
    run_command->add_flag("--no-figures", no_figures, "do not make the PNG figures");
    bool resume = false, overwrite = false;
    run_command->add_flag("--overwrite", overwrite,
                          "replace the results in a non-empty output folder (default: refuse)");
    long max_steps = 0;
    run_command->add_flag("--resume", resume,
                          "continue from OUTPUT/checkpoint.h5 (same scenario file)");
    run_command
        ->add_option("--max-steps", max_steps,
                     "stop after this step as if interrupted (checkpoint written, exit code 4)")
        ->check(CLI::Range(1L, 2'000'000'000L));

    CLI::App* check =
        cli.add_subcommand("check", "validate a scenario (build it, check the time step)");
    check->add_option("scenario", scenario_path, "scenario TOML file")->required();

    std::string figures_dir;
    CLI::App* figures = cli.add_subcommand("figures", "make the PNG figures of a run folder");
    figures->add_option("output", figures_dir, "run folder")->required();

    // the options of the commands that run many runs: calibrate, study, sweep
    int jobs = 2, run_threads = 1;
    std::string executor = "local", scheduler;
    const auto add_many_runs_options = [&](CLI::App* command, const std::string& threads_default) {
        command->add_option("--jobs", jobs, "runs at once on this machine (default 2)")
            ->check(CLI::Range(1, 1024));
        command
            ->add_option("--threads", run_threads,
                         fmt::format("each run's OpenMP threads (default {})", threads_default))
            ->check(CLI::Range(1, 1024));
        command->add_flag("--quiet", quiet, "no progress lines");
        command
            ->add_option("--executor", executor,
                         "where the runs run: local (child processes, --jobs at once), mpi "
                         "(mpi4py's pool: the other ranks under mpiexec), dask (the cluster at "
                         "--scheduler, or a local one of --jobs workers)")
            ->check(CLI::IsMember({"local", "mpi", "dask"}));
        command->add_option("--scheduler", scheduler,
                            "the Dask scheduler's address or file (with --executor dask)");
    };

    std::string calibration_path;
    CLI::App* calibrate = cli.add_subcommand(
        "calibrate", "search micro-parameters that reproduce target E, σc, σt (and ν)");
    calibrate->add_option("calibration", calibration_path, "calibration TOML file")->required();
    calibrate->add_option("-o,--output", out_dir, "output folder")->required();
    calibrate->add_flag("--no-figures", no_figures, "do not make the PNG figures");
    add_many_runs_options(calibrate, "1");

    app::BoreholeStudyOptions study_options;
    CLI::App* study = cli.add_subcommand("study", "run one of the paper's studies");
    study->require_subcommand(1);
    CLI::App* borehole = study->add_subcommand(
        "borehole", "thermal gradient cracking around a heated borehole, homogeneous vs "
                    "heterogeneous (paper §4.3, Figs. 14-16)");
    borehole->add_option("homogeneous", study_options.homogeneous, "homogeneous scenario")
        ->required();
    borehole->add_option("heterogeneous", study_options.heterogeneous, "heterogeneous scenario")
        ->required();
    borehole->add_option("-o,--output", study_options.out_dir, "output folder")->required();
    borehole
        ->add_option("--seeds", study_options.seeds,
                     "[run] seeds of the heterogeneous runs (default 1)")
        ->delimiter(',')
        ->check(CLI::Range(0L, 2'000'000'000L));
    add_many_runs_options(borehole, "1");

    std::string sweep_path;
    CLI::App* sweep = cli.add_subcommand(
        "sweep", "run a base scenario over a grid or list of key values and seeds (docs/sweep.md)");
    sweep->add_option("sweep", sweep_path, "sweep TOML file")->required();
    sweep->add_option("-o,--output", out_dir, "output folder")->required();
    sweep->add_flag("--no-figures", no_figures, "do not make the sweep's figure");
    add_many_runs_options(sweep, "[sweep] threads, else 1");

    try {
        cli.parse(argc, argv);
    } catch (const CLI::Success& e) { // --help, --version
        return cli.exit(e);
    } catch (const CLI::ParseError& e) {
        // a usage error: exit 2 like every input error (docs/usage.md), with the usage line
        fmt::print(stderr,
                   "error: {}\nusage: thermodem run|check|figures|calibrate|study|sweep ... "
                   "(thermodem --help; thermodem SUBCOMMAND --help)\n",
                   e.what());
        return 2;
    }
    install_interrupt_handlers();
    app::set_program_path("/proc/self/exe"); // this program: child runs start it again
    try {
        if (resume && overwrite)
            throw InputError("--resume continues the run in the folder, --overwrite replaces "
                             "it: give one of them");
        if (!scheduler.empty() && executor != "dask")
            throw InputError("--scheduler is the address of a Dask scheduler: it needs "
                             "--executor dask");
        if ((*sweep || *calibrate || *borehole) && executor != "mpi" && mpi_ranks() > 1)
            throw InputError(fmt::format("started by an MPI launcher on {} ranks: give "
                                         "--executor mpi (else every rank would run all of it "
                                         "into the same folder)",
                                         mpi_ranks()));
        if (*sweep || executor != "local") // the package's command line takes it from here
            app::exec_python_cli(std::vector<std::string>(argv + 1, argv + argc),
                                 executor == "mpi");
        if (*figures) {
            if (!std::filesystem::is_directory(figures_dir))
                throw InputError(fmt::format("{}: no such run folder", figures_dir));
            return app::make_figures(figures_dir);
        }
        if (*borehole) {
            study_options.progress = !quiet;
            study_options.jobs = jobs;
            study_options.run_threads = run_threads;
            return app::run_borehole_study(study_options);
        }
        if (*calibrate)
            return app::run_calibration(app::load_calibration(calibration_path),
                                        {out_dir, jobs, !quiet, !no_figures, nullptr, run_threads});
        if (*check) {
            fmt::print("{}: ok: {}\n", scenario_path, check_scenario_file(scenario_path));
            return 0;
        }
        app::CliObserver observer(quiet, !no_figures);
        RunOptions options;
        options.out_dir = out_dir;
        options.threads = threads;
        options.resume = resume;
        options.max_steps = max_steps;
        options.overwrite = overwrite;
        options.observer = &observer;
        Simulation simulation = Simulation::from_file(scenario_path, options);
        return simulation.run();
    } catch (const InputError& e) {
        fmt::print(stderr, "error: {}\n", e.what());
        return 2;
    } catch (const RunError& e) {
        fmt::print(stderr, "run stopped: {}\n", e.what());
        return 3;
    } catch (const std::exception& e) {
        fmt::print(stderr, "internal error: {}\n", e.what());
        return 1;
    }
}
