// Error types. Every error a user can cause is an InputError whose message says where (file,
// key or line), what was wrong and what is allowed; the program prints it on one line and exits
// with a non-zero code.
#pragma once

#include <stdexcept>
#include <string>

namespace thermodem {

/// Bad user input (scenario, mesh file, geometry). Printed as one line, exit code 2.
class InputError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// A numerical or physical failure during a run (instability). Exit code 3.
class RunError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// Exit code of an interrupted run (its checkpoint lets `--resume` continue it).
inline constexpr int kExitInterrupted = 4;

} // namespace thermodem
