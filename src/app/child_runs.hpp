// Scenarios run as child `thermodem run` processes (calibration evaluations, the borehole
// study's specimens): writing a scenario copy that runs from another folder, starting the
// child, and waiting for it.
#pragma once

#include <string>
#include <sys/types.h>
#include <toml++/toml.h>
#include <vector>

namespace thermodem::app {

/// `path` relative to the folder of `file` (absolute paths unchanged).
std::string resolve_relative_to(const std::string& file, const std::string& path);

/// Writes `scenario` (read from `base_file`) to `out` with its [specimen] path and
/// from_checkpoint made absolute
/// (so the copy runs from any folder) and [output] figures removed; `origin` goes into the
/// first comment line. Throws RunError when the file cannot be written.
void write_scenario_copy(const std::string& base_file, toml::table scenario, const std::string& out,
                         const std::string& origin);

/// Starts `thermodem run SCENARIO -o OUT --threads THREADS --quiet [--no-figures]` with its
/// stdout and stderr in LOG. Throws RunError when it cannot be started.
pid_t spawn_run(const std::string& scenario, const std::string& out, const std::string& log,
                int threads = 1, bool figures = false);

/// A waitpid status as an exit code: the child's, or 128 + the signal that ended it.
int exit_code_of(int wait_status);

/// Waits for a child; its exit code, or 128 + the signal that ended it.
int wait_for(pid_t pid);

/// Runs `python3 -m thermodem.MODULE ARGUMENTS...` (the package's figure and report scripts)
/// as a child process with its arguments as they are (no shell: any folder name works), the
/// package next to the program first on PYTHONPATH. Returns its exit code (1 when it could
/// not be started).
int run_python_module(const std::string& module, const std::vector<std::string>& arguments);

/// Replaces this process by `python3 [-m mpi4py.futures] -m thermodem ARGUMENTS...` (the
/// package's command line: sweeps, and calibrations and studies on an executor), the package
/// next to this program first on PYTHONPATH and $THERMODEM_PROGRAM this program. Under
/// `mpiexec` each rank becomes the interpreter, rank 0 the client of mpi4py's pool. Returns
/// only by throwing RunError (the interpreter could not be started).
[[noreturn]] void exec_python_cli(const std::vector<std::string>& arguments, bool under_mpi);

/// The PNG figures of a run folder (thermodem.figures). Returns its exit code.
int make_figures(const std::string& out_dir);

} // namespace thermodem::app
