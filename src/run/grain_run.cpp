#include "run/grain_run.hpp"

#include "io/checkpoint.hpp"

#include <fmt/format.h>

namespace thermodem::run {

namespace {
io::Scenario checked_for_resume(io::Scenario sc, const RunOptions& options) {
    if (options.resume) io::check_checkpoint(io::checkpoint_path(options.out_dir), sc.digest);
    return sc;
}
} // namespace

GrainRun::GrainRun(io::Scenario sc, RunOptions options)
    : Driver(std::move(options)), sc_(checked_for_resume(std::move(sc), options_)),
      prepared_(prepare_world(sc_)) {}

template <class F> void GrainRun::logged(F f) {
    try {
        f();
    } catch (const RunError& e) {
        out_->log(fmt::format("run stopped: {}", e.what()));
        throw;
    }
}

void GrainRun::start() {
    if (started_) return;
    started_ = true;
    out_.emplace(open_run_output(sc_, options_)); // everything was checked: now write
    logged([&] { begin(); });
}

long GrainRun::advance(long n) {
    long done = 0;
    logged([&] {
        while (done < n && stop_reason_ == StopReason::running)
            if (unit()) ++done;
    });
    return done;
}

int GrainRun::finish() {
    if (finished_) return exit_code();
    finished_ = true;
    logged([&] { end(); });
    return exit_code();
}

} // namespace thermodem::run
