// Progress lines on stderr: on a terminal one live line (rewritten in place, with a bar), in
// a pipe or a log file plain lines.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <string>
#include <unistd.h>

namespace thermodem::app {

class ProgressLine {
  public:
    ProgressLine() : live_(isatty(fileno(stderr)) != 0) {}
    ~ProgressLine() { end(); }
    ProgressLine(const ProgressLine&) = delete;
    ProgressLine& operator=(const ProgressLine&) = delete;

    /// Shows `text` with a bar for `fraction` (in [0, 1]; NaN: no bar) on a terminal.
    void show(const std::string& text, double fraction) {
        if (!live_) {
            fmt::print(stderr, "{}\n", text);
            return;
        }
        std::string bar;
        if (std::isfinite(fraction)) {
            const int n = static_cast<int>(std::lround(20 * std::clamp(fraction, 0.0, 1.0)));
            bar = fmt::format("[{}{}] ", std::string(n, '#'), std::string(20 - n, '.'));
        }
        fmt::print(stderr, "\r{}{:<90}", bar, text);
        std::fflush(stderr);
        open_ = true;
    }
    /// Ends the live line (before other output).
    void end() {
        if (open_) fmt::print(stderr, "\n");
        open_ = false;
    }

  private:
    bool live_;
    bool open_ = false;
};

} // namespace thermodem::app
