// The part every run with grains shares (mechanical and coupled; a staged run's stages; 2D
// and 3D): the scenario, its prepared world, the run folder, and the start / advance / finish
// protocol around the three steps a kind of run defines (begin, one unit, end).
#pragma once

#include "io/output.hpp"
#include "run/driver.hpp"
#include "run/prepared_world.hpp"
#include "run/prepared_world3.hpp"

#include <optional>

namespace thermodem::run {

/// GrainRunOf<PreparedWorld> (GrainRun) runs a 2D specimen, GrainRunOf<PreparedWorld3> a 3D
/// one; the Driver's world() or world3() is the one it holds.
template <class Prepared> class GrainRunOf : public Driver {
  public:
    static constexpr int dimension = Prepared::dimension;

    /// Builds the world (bad input throws here, before any output); a resume's checkpoint is
    /// checked first (a refused resume is quick and writes nothing).
    GrainRunOf(io::Scenario sc, RunOptions options);

    const io::Scenario& scenario() const final { return sc_; }
    StopReason stop_reason() const final { return stop_reason_; }
    dem::World* world() final {
        if constexpr (dimension == 2)
            return prepared_.world.get();
        else
            return nullptr;
    }
    dem::World3* world3() final {
        if constexpr (dimension == 3)
            return prepared_.world.get();
        else
            return nullptr;
    }
    const std::map<std::string, std::vector<int>>* groups() const final {
        if constexpr (dimension == 2)
            return &prepared_.groups;
        else
            return nullptr;
    }

    void start() final;
    long advance(long n) final;
    int finish() final;

  protected:
    /// Writes the run's initial state (or reads a resume's checkpoint).
    virtual void begin() = 0;
    /// One unit (a DEM step, an increment); false when it counted for nothing (an increment a
    /// resumed run had done before its checkpoint).
    virtual bool unit() = 0;
    /// The last outputs, the final checkpoint and summary.json.
    virtual void end() = 0;

    io::Scenario sc_;
    Prepared prepared_;
    std::optional<io::RunOutput> out_; ///< opened by start(), once all is checked
    StopReason stop_reason_ = StopReason::running;

  private:
    int exit_code() const { return stop_reason_ == StopReason::interrupted ? kExitInterrupted : 0; }
    /// Runs f; a RunError it throws (a guard) is logged in run.log first.
    template <class F> void logged(F f);
};

using GrainRun = GrainRunOf<PreparedWorld>;

extern template class GrainRunOf<PreparedWorld>;
extern template class GrainRunOf<PreparedWorld3>;

} // namespace thermodem::run
