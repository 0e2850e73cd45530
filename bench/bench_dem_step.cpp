// DEM step benchmarks. Run: build/release/thermodem-bench [--benchmark_filter=DemStep]
// DemStep/disc2400/threads:N times one step of a bonded triangle-mesh disc of about 2400 grains
// (MechSys's Brazilian example size) squeezed between two platens (then held), so that
// contacts, bonds and platen contacts are all active. Counter us_per_grain_step = wall time per
// step / grains. DemStep/voronoi2400: the same disc tessellated by Voronoi cells (6 vertices per
// grain on average). DemStep/fractured2400: the triangle disc with 90% of its bonds broken (chosen
// with a fixed seed) and squeezed 4x longer, so that contacts between loose grains dominate.
// DemStepScaling/disc/level:L: the squeezed disc at element size 11.2 mm / 2^L (one thread).
// DemStepScaling/expanded/grains:N: about N grains (10^3 to 10^6), loaded by a 1% growth of
// every sweep radius instead (set-up independent of the disc's size; one thread).
#include "common/random.hpp"
#include "dem/kernels.hpp"
#include "dem/time_step.hpp"
#include "dem/world.hpp"
#include "specimen/gmsh_mesher.hpp"
#include "specimen/specimen_builder.hpp"
#include "specimen/voronoi.hpp"

#include <benchmark/benchmark.h>
#include <cmath>
#include <fstream>
#include <omp.h>
#include <string>

using namespace thermodem;

namespace {

enum class DiscKind { triangles, voronoi, fractured };

/// How the disc is put under load before the timed steps.
enum class Loading {
    squeeze,  ///< the platens close on it (2000 steps; 8000 when fractured), then stop
    expansion ///< every sweep radius grows by 1% at once (a uniform thermal load), 200 steps
};

/// A loaded bonded disc of radius 5 cm meshed at the given element size (m).
dem::World make_disc(double element_size, bool guard = true, DiscKind kind = DiscKind::triangles,
                     Loading loading = Loading::squeeze) {
    const double radius = 0.05;
    specimen::Tessellation t;
    if (kind == DiscKind::voronoi) {
        specimen::VoronoiSettings v;
        v.grain_size = 0.74 * element_size; // the equivalent diameter of the triangles
        t = specimen::voronoi_tessellation(specimen::disc_outline(radius, element_size), v);
    } else {
        t = specimen::mesh_disc(radius, element_size);
    }
    const specimen::Specimen s = specimen::build_specimen(t, 2e-5 * element_size / 0.0028);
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
        p.velocity = loading == Loading::squeeze ? Vec2(0.5 * p.normal) : Vec2::Zero();
        p.surface.friction = 0.5; // the material's stiffnesses and damping (none)
        p.loaded_length = 2 * radius;
        w.add_platen(p);
    }
    w.set_time_step(0.25 * dem::critical_time_step(w).critical);
    if (kind == DiscKind::fractured) {
        SplitMix64 random{7};
        for (int b = 0; b < w.bonds().size(); ++b)
            if (random.uniform() < 0.9) w.break_bond(b);
    }
    if (loading == Loading::expansion)
        for (double& r : w.grains().radius)
            r *= 1.01; // compresses every bonded face and contact, whatever the disc's size
    const int loading_steps = loading == Loading::expansion ? 200
                              : kind == DiscKind::fractured ? 8000
                                                            : 2000;
    for (int i = 0; i < loading_steps; ++i)
        w.step(); // load it: contacts and bond forces everywhere
    for (int p = 0; p < static_cast<int>(w.platens().size()); ++p)
        w.set_platen_velocity(p, Vec2::Zero()); // then hold it: timed steps must not crush it
    return w;
}

/// A memory figure of this process (bytes) from /proc/self/status: VmHWM (peak resident set)
/// or VmRSS (resident now).
double resident_bytes(const std::string& field) {
    std::ifstream status("/proc/self/status");
    std::string key;
    while (status >> key) {
        if (key == field) {
            double kib = 0;
            status >> kib;
            return kib * 1024.0;
        }
        status.ignore(1 << 20, '\n');
    }
    return 0.0;
}

double peak_resident_bytes() {
    return resident_bytes("VmHWM:");
}

void report(benchmark::State& state, const dem::World& world) {
    state.counters["grains"] = world.grains().size();
    state.counters["contact_candidates"] = world.contacts().size();
    int touching = 0;
    for (std::uint8_t t : world.contacts().touching)
        touching += t;
    state.counters["contacts_touching"] = touching;
    // Pairs the next step skips as apart unless the grains move (ContactList::apart_until).
    const dem::ContactList& c = world.contacts();
    const dem::Grains& g = world.grains();
    int apart = 0;
    for (int k = 0; k < c.size(); ++k) {
        const int i = c.vertex_grain[k], j = c.edge_grain[k];
        apart +=
            dem::still_apart(g.travel[i] + g.travel[j], g.radius[i], g.radius[j], c.apart_until[k]);
    }
    state.counters["candidates_apart"] = apart;
    state.counters["bonds_intact"] = world.bonds_intact();
    state.counters["us_per_grain_step"] =
        benchmark::Counter(static_cast<double>(state.iterations()) * world.grains().size() * 1e-6,
                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

/// Times world.step() at the benchmark's thread count (its argument) and reports per grain.
void time_steps(benchmark::State& state, dem::World& world) {
    omp_set_num_threads(static_cast<int>(state.range(0)));
    for (auto _ : state)
        world.step();
    report(state, world);
}

// Each specimen is built and loaded once (static); every run (thread count, repetition) steps
// its own copy, so all start from the same state (the loose grains of the fractured disc
// flow sideways under the held platens: a shared world would give later runs fewer contacts).
void DemStepDisc(benchmark::State& state) {
    static const dem::World loaded = make_disc(0.0028);
    dem::World world = loaded;
    time_steps(state, world);
}

void DemStepVoronoi(benchmark::State& state) {
    static const dem::World loaded = make_disc(0.0028, true, DiscKind::voronoi);
    dem::World world = loaded;
    time_steps(state, world);
}

void DemStepFractured(benchmark::State& state) {
    static const dem::World loaded = make_disc(0.0028, true, DiscKind::fractured);
    dem::World world = loaded;
    time_steps(state, world);
}

/// The same disc without the numerical guards (their cost is the difference).
void DemStepDiscNoGuard(benchmark::State& state) {
    static const dem::World loaded = make_disc(0.0028, false);
    dem::World world = loaded;
    time_steps(state, world);
}

/// Cost per grain-step against size: element size halved at each level (4x the grains).
/// Memory: the peak resident set of a process that ran the levels up to this one, over the
/// grains of this level (the largest level dominates; run one level alone for exact figures).
void DemStepScaling(benchmark::State& state) {
    dem::World world = make_disc(0.0112 / (1 << state.range(0)));
    omp_set_num_threads(1);
    for (auto _ : state)
        world.step();
    report(state, world);
    state.counters["peak_rss_bytes_per_grain"] = peak_resident_bytes() / world.grains().size();
}

/// The same against size up to 10^6 grains, with a set-up whose cost does not grow with the
/// number of loading steps a wave needs to cross the disc: the argument is the target grain
/// count, the element size follows from the 2395 grains of the 2.8 mm mesh. Memory: also the
/// resident set after set-up (VmRSS), since the peak includes gmsh's meshing.
void DemStepScalingExpanded(benchmark::State& state) {
    const double element_size = 0.0028 * std::sqrt(2395.0 / static_cast<double>(state.range(0)));
    dem::World world = make_disc(element_size, true, DiscKind::triangles, Loading::expansion);
    const double resident = resident_bytes("VmRSS:");
    omp_set_num_threads(1);
    for (auto _ : state)
        world.step();
    report(state, world);
    state.counters["peak_rss_bytes_per_grain"] = peak_resident_bytes() / world.grains().size();
    state.counters["rss_bytes_per_grain"] = resident / world.grains().size();
}

} // namespace

BENCHMARK(DemStepDisc)
    ->Name("DemStep/disc2400")
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->MinTime(2.0);
BENCHMARK(DemStepVoronoi)
    ->Name("DemStep/voronoi2400")
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->MinTime(2.0);
BENCHMARK(DemStepFractured)
    ->Name("DemStep/fractured2400")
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
    ->DenseRange(0, 6)
    ->UseRealTime()
    ->MinTime(1.0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(DemStepScalingExpanded)
    ->Name("DemStepScaling/expanded")
    ->ArgName("grains")
    ->Arg(1000)
    ->Arg(4000)
    ->Arg(16000)
    ->Arg(64000)
    ->Arg(256000)
    ->Arg(1000000)
    ->UseRealTime()
    ->MinTime(1.0)
    ->Unit(benchmark::kMillisecond);
