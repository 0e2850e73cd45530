// Where the command-line program and the Python package are, found at run time relative to
// the program (no path fixed at build time): calibrations and studies start child runs of the
// program, and the figure scripts run as `python3 -m thermodem.MODULE`.
//   build tree:  BUILD/thermodem,       BUILD/python/thermodem/
//   installed:   PREFIX/bin/thermodem,  PREFIX/<THERMODEM_PYTHON_DIR>/thermodem/
#pragma once

#include <string>

namespace thermodem::app {

/// The `thermodem` program that child runs start. The command line sets it to itself
/// (main); the Python package to the program next to it.
void set_program_path(const std::string& path);
const std::string& program_path();
bool program_path_known();

/// The folder that holds the `thermodem` Python package (for PYTHONPATH), found next to the
/// program; empty when there is none (the interpreter's own path is used then).
std::string python_package_dir();

} // namespace thermodem::app
