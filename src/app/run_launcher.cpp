#include "app/run_launcher.hpp"

#include "app/child_runs.hpp"
#include "app/interrupt.hpp"
#include "common/errors.hpp"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

namespace thermodem::app {

namespace {

struct Running {
    std::size_t index;
    pid_t pid;
    std::chrono::steady_clock::time_point start;
};

/// Reaps the runs of `running` that have ended (their own pids only: other children of this
/// process, a Python caller's, are not touched), records their exit codes and calls `ended`.
template <class Ended>
void reap_ended(std::vector<Running>& running, std::vector<int>& exit_codes, Ended ended) {
    for (std::size_t i = 0; i < running.size();) {
        int status = 0;
        if (waitpid(running[i].pid, &status, WNOHANG) != running[i].pid) {
            ++i;
            continue;
        }
        exit_codes[running[i].index] = exit_code_of(status);
        ended(running[i]);
        running.erase(running.begin() + static_cast<long>(i));
    }
}

constexpr useconds_t kPollMicroseconds = 20000;

} // namespace

std::vector<int> LocalRunLauncher::run(const std::vector<ChildRun>& runs) {
    std::vector<int> exit_codes(runs.size(), kRunNotStarted);
    std::vector<Running> running;
    const auto report = [&](const Running& r) {
        if (progress_label_.empty()) return;
        fmt::print(
            stderr, "{}: {} finished (exit {}) in {:.0f} s\n", progress_label_, runs[r.index].name,
            exit_codes[r.index],
            std::chrono::duration<double>(std::chrono::steady_clock::now() - r.start).count());
    };
    // No run outlives its batch. After a stop request the runs have `grace` to stop by
    // themselves (Ctrl-C at the terminal reached them too: a second signal would end them at
    // once, without their outputs); those still running are sent SIGTERM, each writes what it
    // has. After an error they are sent it at once.
    const auto stop_all = [&](std::chrono::duration<double> grace) {
        const auto deadline = std::chrono::steady_clock::now() + grace;
        while (!running.empty() && std::chrono::steady_clock::now() < deadline) {
            reap_ended(running, exit_codes, report);
            if (!running.empty()) usleep(kPollMicroseconds);
        }
        for (const Running& r : running) {
            kill(r.pid, SIGTERM);
            exit_codes[r.index] = wait_for(r.pid);
        }
        running.clear();
    };
    std::size_t next = 0;
    try {
        while ((next < runs.size() || !running.empty()) && !interrupt_requested()) {
            while (next < runs.size() && static_cast<int>(running.size()) < jobs_) {
                const ChildRun& r = runs[next];
                running.push_back({next,
                                   spawn_run(r.scenario, r.out_dir, r.log, r.threads, r.figures),
                                   std::chrono::steady_clock::now()});
                if (!progress_label_.empty())
                    fmt::print(stderr, "{}: started {}\n", progress_label_, r.name);
                ++next;
            }
            reap_ended(running, exit_codes, report);
            usleep(kPollMicroseconds);
        }
    } catch (...) {
        stop_all(std::chrono::seconds(0));
        throw;
    }
    stop_all(kStopGrace); // after an interrupt: the children stop too
    return exit_codes;
}

} // namespace thermodem::app
