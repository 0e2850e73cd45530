// The command line's RunObserver: progress on one live line of stderr (plain lines in a
// pipe), messages on stderr (--quiet keeps only where an interrupted run's outputs are), stop
// requests from SIGINT/SIGTERM, and the figures of each finished run folder.
#pragma once

#include "app/child_runs.hpp"
#include "app/interrupt.hpp"
#include "app/progress.hpp"
#include "thermodem/simulation.hpp"

#include <fmt/format.h>

namespace thermodem::app {

class CliObserver final : public RunObserver {
  public:
    CliObserver(bool quiet, bool figures) : quiet_(quiet), figures_(figures) {}

    void progress(const std::string& line, double fraction) override {
        if (!quiet_) line_.show(line, fraction);
    }
    void message(MessageLevel level, const std::string& line) override {
        if (quiet_ && level != MessageLevel::stop) return;
        line_.end(); // a message ends the live progress line
        fmt::print(stderr, "{}\n", line);
    }
    bool stop_requested() override { return interrupt_requested(); }
    void results_written(const std::string& out_dir, bool figures) override {
        line_.end();
        if (!figures_ || !figures) return;
        if (const int rc = make_figures(out_dir); rc != 0)
            fmt::print(stderr,
                       "warning: making the figures failed (exit {}); the results are complete "
                       "(`thermodem figures {}` makes them again)\n",
                       rc, out_dir);
    }

  private:
    bool quiet_, figures_;
    ProgressLine line_;
};

} // namespace thermodem::app
