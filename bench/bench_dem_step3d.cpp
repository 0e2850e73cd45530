// 3D DEM step benchmarks. Run: build/release/thermodem-bench --benchmark_filter=DemStep3D
// DemStep3D/cylinder2500/threads:N times one World3 step of a bonded Voronoi cylinder of about
// 2500 sphero-polyhedra (radius 2.5 cm, height 10 cm, grain size 5.3 mm) squeezed between two
// platens (then held), so that contacts, bonds and platen contacts are all active. Counter
// us_per_grain_step = wall time per step / grains. DemStep3D/fractured2500: the same cylinder
// with 90% of its bonds broken (fixed seed) before the squeeze. DemStep3DScaling/grains:N:
// the same cylinder shape with about N grains (10^3 to 1.6·10^4), one thread; bytes_per_grain is
// the resident memory of the world divided by its grains.
#include "common/random.hpp"
#include "dem/world3.hpp"
#include "specimen/specimen_builder3d.hpp"
#include "specimen/voronoi3d.hpp"

#include <benchmark/benchmark.h>
#include <cmath>
#include <fstream>
#include <omp.h>
#include <string>

using namespace thermodem;

namespace {

double resident_bytes3() {
    std::ifstream status("/proc/self/status");
    std::string key;
    while (status >> key) {
        if (key == "VmRSS:") {
            double kib = 0;
            status >> kib;
            return kib * 1024.0;
        }
        status.ignore(1 << 20, '\n');
    }
    return 0.0;
}

/// A bonded Voronoi cylinder (H = 4R) of about `grains` grains, squeezed by its platens for
/// `squeeze_steps` steps and then held; `broken` of its bonds broken first.
dem::World3 make_cylinder(int grains, double broken = 0.0, int squeeze_steps = 1000) {
    const double radius = 0.025, height = 4 * radius;
    const double grain_size = std::cbrt(24.0 * radius * radius * radius / grains);
    specimen::VoronoiSettings v;
    v.grain_size = grain_size;
    v.seed = 1;
    const specimen::Specimen3 s = specimen::build_specimen3(
        specimen::voronoi_tessellation3d(
            specimen::cylinder_domain(radius, height, 0.5 * grain_size), v),
        0.02 * grain_size);
    dem::Material m;
    m.name = "granite";
    m.contact = dem::LinearSpringContact::Params{1e8, 1e8, 0.5, 0.0};
    m.bond = dem::StrainBond::Params{2e9, 4.17e9, 0.024};
    dem::World3Config c;
    c.local_damping = 0.7;
    dem::World3 w(s, std::vector<int>(s.grains.size(), 0), {m}, c);
    for (int side = 0; side < 2; ++side) {
        dem::Platen3 p;
        p.name = side ? "top" : "bottom";
        p.normal = side ? Vec3(0, 0, -1) : Vec3(0, 0, 1);
        p.point = side ? s.upper : s.lower;
        p.velocity = 0.5 * p.normal;
        p.surface.friction = 0.5;
        w.add_platen(p);
    }
    w.set_time_step(w.stable_time_step(0.2));
    if (broken > 0.0) {
        SplitMix64 random{7};
        for (int b = 0; b < w.bonds().size(); ++b)
            if (random.uniform() < broken) w.break_bond(b);
    }
    for (int i = 0; i < squeeze_steps; ++i)
        w.step();
    for (int p = 0; p < 2; ++p)
        w.set_platen_velocity(p, Vec3::Zero());
    return w;
}

void report(benchmark::State& state, const dem::World3& w) {
    state.counters["grains"] = w.grains().size();
    state.counters["candidates"] = w.candidates().size();
    const dem::FeatureCandidates3& f = w.candidates().features;
    state.counters["candidate_queries"] = static_cast<double>(f.queries.size());
    state.counters["candidate_query_features"] = static_cast<double>(f.ids.size());
    state.counters["candidate_edge_pairs"] = static_cast<double>(f.edge_pairs.size());
    state.counters["rebuilds"] = w.broad_phase_rebuilds();
    state.counters["feature_pairs"] = w.contacts().size();
    state.counters["platen_pairs"] = w.platen_contacts().size();
    state.counters["bonds_intact"] = w.bonds_intact();
    state.counters["us_per_grain_step"] =
        benchmark::Counter(static_cast<double>(state.iterations()) * w.grains().size() * 1e-6,
                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void time_steps(benchmark::State& state, dem::World3& w) {
    omp_set_num_threads(static_cast<int>(state.range(0)));
    for (auto _ : state)
        w.step();
    report(state, w);
}

void DemStep3DCylinder(benchmark::State& state) {
    static const dem::World3 loaded = make_cylinder(2500);
    dem::World3 w = loaded;
    time_steps(state, w);
}

void DemStep3DFractured(benchmark::State& state) {
    static const dem::World3 loaded = make_cylinder(2500, 0.9, 3000);
    dem::World3 w = loaded;
    time_steps(state, w);
}

void DemStep3DScaling(benchmark::State& state) {
    const double before = resident_bytes3();
    dem::World3 w = make_cylinder(static_cast<int>(state.range(0)), 0.0, 200);
    const double bytes = resident_bytes3() - before;
    omp_set_num_threads(1);
    for (auto _ : state)
        w.step();
    report(state, w);
    state.counters["bytes_per_grain"] = bytes / w.grains().size();
}

} // namespace

/// A benchmark run at 1 and 2 threads (its argument), 3 s each at least.
void at_one_and_two_threads(benchmark::internal::Benchmark* b) {
    b->ArgName("threads")
        ->Arg(1)
        ->Arg(2)
        ->MinTime(3.0)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
}

BENCHMARK(DemStep3DCylinder)->Name("DemStep3D/cylinder2500")->Apply(at_one_and_two_threads);
BENCHMARK(DemStep3DFractured)->Name("DemStep3D/fractured2500")->Apply(at_one_and_two_threads);
BENCHMARK(DemStep3DScaling)
    ->Name("DemStep3DScaling/cylinder")
    ->ArgName("grains")
    ->Arg(1000)
    ->Arg(4000)
    ->Arg(16000)
    ->MinTime(2.0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
