// A boundary value that may change in time: a constant, a linear ramp, or a table of
// (time, value) pairs interpolated linearly (held constant outside the table).
#pragma once

#include <utility>
#include <vector>

namespace thermodem::lbm {

class TimeFunction {
  public:
    static TimeFunction constant(double value) { return TimeFunction({{0.0, value}}, 0.0); }
    /// value(t) = start + rate t
    static TimeFunction ramp(double start, double rate) {
        return TimeFunction({{0.0, start}}, rate);
    }
    /// Pairs must have increasing times.
    static TimeFunction table(std::vector<std::pair<double, double>> pairs) {
        return TimeFunction(std::move(pairs), 0.0);
    }

    double operator()(double t) const {
        if (points_.size() == 1) return points_[0].second + rate_ * t;
        if (t <= points_.front().first) return points_.front().second;
        if (t >= points_.back().first) return points_.back().second;
        std::size_t k = 1;
        while (points_[k].first < t)
            ++k;
        const auto& [t0, v0] = points_[k - 1];
        const auto& [t1, v1] = points_[k];
        return v0 + (v1 - v0) * (t - t0) / (t1 - t0);
    }

  private:
    TimeFunction(std::vector<std::pair<double, double>> points, double rate)
        : points_(std::move(points)), rate_(rate) {}
    std::vector<std::pair<double, double>> points_;
    double rate_;
};

} // namespace thermodem::lbm
