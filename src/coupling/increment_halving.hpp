// Adaptive quasi-static increments: where an increment that broke a bond is halved, and which
// halves are still ahead after a resume (app/coupled_run.cpp, CoupledRun::advance_increment).
//
// An increment (start, end] of thermal time is halved at the thermal step nearest its
// midpoint; each half may be halved again while it is at least twice 2^-max_subdivisions of
// a base increment long (and two thermal steps). Everything here is a function of the two
// ends alone, so a run resumed from a checkpoint taken after any part halves as the
// uninterrupted run did.
#pragma once

#include <utility>
#include <vector>

namespace thermodem::coupling {

class IncrementHalving {
  public:
    /// `base_increment` (s): the run's increment before halving; `thermal_step` (s): the
    /// lattice's step that every time lies on (0: continuous time, uniform heating).
    IncrementHalving(double base_increment, int max_subdivisions, double thermal_step);

    /// t on the thermal step grid (s).
    double on_step(double t) const;
    /// Where (start, end] is halved: the thermal step nearest its midpoint (s).
    double midpoint(double start, double end) const;
    /// Whether (start, end] may be halved: at least twice the smallest part long and its
    /// midpoint strictly inside (see the .cpp for the rounding).
    bool can_split(double start, double end) const;
    /// The parts of (start, end] still to run when the state is at thermal time `now`: the
    /// whole increment when now = start; after a resume inside a halved increment, the halves
    /// the interrupted run had still ahead of it (the right siblings along the halving path to
    /// `now`), in order; none when now = end.
    std::vector<std::pair<double, double>> remaining_parts(double start, double end,
                                                           double now) const;

  private:
    bool same_time(double a, double b) const;

    double smallest_part_; ///< (s)
    double thermal_step_;  ///< (s)
};

} // namespace thermodem::coupling
