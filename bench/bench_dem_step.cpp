// DEM step benchmarks. Run: build/release/thermodem-bench [--benchmark_filter=DemStep]
// DemStep/disc2400/threads:N times one step of a bonded triangle-mesh disc of about 2400 grains
// (MechSys's Brazilian example size) squeezed between two platens, so that contacts, bonds and
// platen contacts are all active. Counter us_per_grain_step = wall time per step / grains.
#include "dem/time_step.hpp"
#include "dem/world.hpp"
#include "specimen/gmsh_mesher.hpp"
#include "specimen/specimen_builder.hpp"

#include <benchmark/benchmark.h>
#include <omp.h>

using namespace thermodem;

namespace {

/// A loaded bonded disc of radius 5 cm meshed at the given element size (m).
dem::World make_disc(double element_size, bool guard = true) {
    const double radius = 0.05;
    const specimen::Specimen s = specimen::build_specimen(specimen::mesh_disc(radius, element_size),
                                                          2e-5 * element_size / 0.0028);
    dem::Material m;
    m.name = "granite";
    dem::WorldConfig c;
    c.thickness = 0.1;
    c.local_damping = 0.7;
    c.guard.enabled = guard;
    dem::World w(s, std::vector<int>(s.grains.size(), 0), {m}, c);
    for (int side = 0; side < 2; ++side) {
        dem::Platen p;
        p.name = side ? "top" : "bottom";
        p.normal = side ? Vec2(0, -1) : Vec2(0, 1);
        p.point = side ? s.upper : s.lower;
        p.velocity = 0.5 * p.normal;
        p.params = {m.contact_normal_stiffness, m.contact_tangential_stiffness, 0.5, 0.0};
        p.loaded_length = 2 * radius;
        w.add_platen(p);
    }
    w.set_time_step(0.25 * dem::critical_time_step(w).critical);
    for (int i = 0; i < 2000; ++i)
        w.step(); // load it: contacts and bond forces everywhere
    return w;
}

void report(benchmark::State& state, const dem::World& world) {
    state.counters["grains"] = world.grains().size();
    state.counters["contact_candidates"] = world.contacts().size();
    state.counters["us_per_grain_step"] =
        benchmark::Counter(static_cast<double>(state.iterations()) * world.grains().size() * 1e-6,
                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void DemStepDisc(benchmark::State& state) {
    static dem::World world = make_disc(0.0028);
    omp_set_num_threads(static_cast<int>(state.range(0)));
    for (auto _ : state)
        world.step();
    report(state, world);
}

/// The same disc without the numerical guards (their cost is the difference).
void DemStepDiscNoGuard(benchmark::State& state) {
    static dem::World world = make_disc(0.0028, false);
    omp_set_num_threads(static_cast<int>(state.range(0)));
    for (auto _ : state)
        world.step();
    report(state, world);
}

/// Cost per grain-step against size: element size halved at each level (4x the grains).
void DemStepScaling(benchmark::State& state) {
    dem::World world = make_disc(0.0112 / (1 << state.range(0)));
    omp_set_num_threads(1);
    for (auto _ : state)
        world.step();
    report(state, world);
}

} // namespace

BENCHMARK(DemStepDisc)
    ->Name("DemStep/disc2400")
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->MinTime(2.0);
BENCHMARK(DemStepDiscNoGuard)
    ->Name("DemStep/disc2400_noguard")
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->MinTime(2.0);
BENCHMARK(DemStepScaling)
    ->Name("DemStepScaling/disc")
    ->ArgName("level")
    ->DenseRange(0, 4)
    ->UseRealTime()
    ->MinTime(1.0)
    ->Unit(benchmark::kMillisecond);
