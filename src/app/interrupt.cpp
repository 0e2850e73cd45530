#include "app/interrupt.hpp"

#include <atomic>
#include <csignal>
#include <unistd.h>

namespace thermodem {

namespace {

std::atomic<bool> requested{false};

extern "C" void on_signal(int) {
    if (requested.exchange(true)) _exit(130); // the second signal: at once
}

} // namespace

void install_interrupt_handlers() {
    struct sigaction action {};
    action.sa_handler = on_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

bool interrupt_requested() {
    return requested.load(std::memory_order_relaxed);
}

void set_interrupt_requested(bool value) {
    requested.store(value);
}

} // namespace thermodem
