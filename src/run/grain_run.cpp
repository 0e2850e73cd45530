#include "run/grain_run.hpp"

#include "io/checkpoint.hpp"

#include <fmt/format.h>

namespace thermodem::run {

namespace {

template <class Prepared>
io::Scenario checked_for_resume(io::Scenario sc, const RunOptions& options) {
    if (options.resume)
        io::check_checkpoint(io::checkpoint_path(options.out_dir), sc.digest, Prepared::dimension);
    return sc;
}

PreparedWorld prepared(const io::Scenario& sc, const PreparedWorld*) {
    return prepare_world(sc);
}
PreparedWorld3 prepared(const io::Scenario& sc, const PreparedWorld3*) {
    return prepare_world3(sc);
}

} // namespace

template <class Prepared>
GrainRunOf<Prepared>::GrainRunOf(io::Scenario sc, RunOptions options)
    : Driver(std::move(options)), sc_(checked_for_resume<Prepared>(std::move(sc), options_)),
      prepared_(prepared(sc_, static_cast<const Prepared*>(nullptr))) {}

template <class Prepared> template <class F> void GrainRunOf<Prepared>::logged(F f) {
    try {
        f();
    } catch (const RunError& e) {
        out_->log(fmt::format("run stopped: {}", e.what()));
        throw;
    }
}

template <class Prepared> void GrainRunOf<Prepared>::start() {
    if (started_) return;
    started_ = true;
    out_.emplace(open_run_output(sc_, options_)); // everything was checked: now write
    logged([&] { begin(); });
}

template <class Prepared> long GrainRunOf<Prepared>::advance(long n) {
    long done = 0;
    logged([&] {
        while (done < n && stop_reason_ == StopReason::running)
            if (unit()) ++done;
    });
    return done;
}

template <class Prepared> int GrainRunOf<Prepared>::finish() {
    if (finished_) return exit_code();
    finished_ = true;
    logged([&] { end(); });
    return exit_code();
}

template class GrainRunOf<PreparedWorld>;
template class GrainRunOf<PreparedWorld3>;

} // namespace thermodem::run
