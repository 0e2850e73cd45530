// A run's stop request from SIGINT / SIGTERM. The first signal sets the flag: the loops finish
// the current step (a quasi-static relaxation its current check interval), write the outputs
// so far and the run exits with kExitInterrupted. A second signal exits at once (code 130).
#pragma once

#include "common/errors.hpp"

namespace thermodem {

/// Installs the handlers (idempotent).
void install_interrupt_handlers();
/// True once a stop was requested.
bool interrupt_requested();
/// Sets or clears the request (tests; the handler sets it).
void set_interrupt_requested(bool value);

} // namespace thermodem
