// Heat-solver benchmarks against the memory-bandwidth bound, measured in the same run.
// Run: build/release/thermodem-bench --benchmark_filter=HeatStep
//
// HeatStep/<lattice>/<size>/threads:N alternates lattice steps with a STREAM triad
// a = b + s c over three arrays holding as many bytes as the two population buffers, and
// reports bytes per second of both: the lattice counts 2·Q·8 bytes per cell per step (each
// population read once and written once), the triad 24 bytes per element. `ratio` is
// lattice / triad; `mlups` million lattice-cell updates per second.
#include "lbm/heat_lattice.hpp"

#include <benchmark/benchmark.h>
#include <chrono>
#include <memory>
#include <omp.h>
#include <vector>

using namespace thermodem;

namespace {

void triad(std::vector<double>& a, const std::vector<double>& b, const std::vector<double>& c,
           double s) {
    const long n = static_cast<long>(a.size());
    double* pa = a.data();
    const double* pb = b.data();
    const double* pc = c.data();
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i)
        pa[i] = pb[i] + s * pc[i];
}

template <class Desc>
void heat_vs_triad(benchmark::State& state, std::array<int, 3> cells, bool heterogeneous) {
    omp_set_num_threads(static_cast<int>(state.range(0)));
    lbm::HeatLattice<Desc> lat(cells, 0.01, {0, 0, 0}, 1.0, 20.0);
    lat.set_uniform_material(1e-5, 2.7e6);
    if (heterogeneous) { // two materials in a checkerboard of 8-cell blocks, and a central void
                         // disc
        const double side = cells[0] * 0.01, hole = 0.1 * side;
        for (int c = 0; c < lat.cell_count(); ++c) {
            const auto x = lat.centre(c);
            if (((static_cast<int>(x[0] / 0.08) + static_cast<int>(x[1] / 0.08)) & 1) != 0)
                lat.set_cell_material(c, 0.5e-5, 2.0e6);
            const double dx = x[0] - side / 2, dy = x[1] - side / 2;
            if (dx * dx + dy * dy < hole * hole) lat.set_void(c, 0);
        }
    }
    lat.finalize();
    const double cells_total = lat.cell_count();
    const std::size_t n = static_cast<std::size_t>(2.0 * Desc::Q * cells_total / 3.0);
    std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
    using clock = std::chrono::steady_clock;
    double lattice_s = 0.0, triad_s = 0.0;
    for (auto _ : state) {
        auto t0 = clock::now();
        lat.step();
        auto t1 = clock::now();
        triad(a, b, c, 3.0);
        auto t2 = clock::now();
        lattice_s += std::chrono::duration<double>(t1 - t0).count();
        triad_s += std::chrono::duration<double>(t2 - t1).count();
        state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
        benchmark::DoNotOptimize(a.data());
    }
    const double it = static_cast<double>(state.iterations());
    const double lattice_bw = it * 2.0 * Desc::Q * 8.0 * cells_total / lattice_s;
    const double triad_bw = it * 24.0 * n / triad_s;
    state.counters["lattice_GB_s"] = lattice_bw / 1e9;
    state.counters["triad_GB_s"] = triad_bw / 1e9;
    state.counters["ratio"] = lattice_bw / triad_bw;
    state.counters["mlups"] = it * cells_total / lattice_s / 1e6;
}

} // namespace

void D2Q5Uniform(benchmark::State& s) {
    heat_vs_triad<lbm::D2Q5>(s, {2048, 2048, 1}, false);
}
void D2Q5Heterogeneous(benchmark::State& s) {
    heat_vs_triad<lbm::D2Q5>(s, {2048, 2048, 1}, true);
}
void D3Q7Uniform(benchmark::State& s) {
    heat_vs_triad<lbm::D3Q7>(s, {256, 256, 256}, false);
}

BENCHMARK(D2Q5Uniform)
    ->Name("HeatStep/D2Q5/2048")
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseManualTime()
    ->MinTime(3.0);
BENCHMARK(D2Q5Heterogeneous)
    ->Name("HeatStep/D2Q5/2048/heterogeneous")
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseManualTime()
    ->MinTime(3.0);
BENCHMARK(D3Q7Uniform)
    ->Name("HeatStep/D3Q7/256")
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseManualTime()
    ->MinTime(3.0);

BENCHMARK_MAIN();
