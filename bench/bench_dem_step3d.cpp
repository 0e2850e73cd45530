// 3D DEM step benchmarks. Run: build/release/thermodem-bench --benchmark_filter=DemStep3D
// DemStep3D/cylinder2500/threads:N times one World3 step of a bonded Voronoi cylinder of about
// 2500 sphero-polyhedra (radius 2.5 cm, height 10 cm, grain size 5.3 mm) squeezed between two
// platens (then held), so that contacts, bonds and platen contacts are all active. Counters
// queries_searched and edge_pairs_searched: the shares of the feature lists the last step
// searched (the rest skipped by their build distance). Counter
// us_per_grain_step = wall time per step / grains. DemStep3D/fractured2500: the same cylinder
// with 90% of its bonds broken (fixed seed) before the squeeze. DemStep3DScaling/grains:N:
// the same cylinder shape with about N grains (10^3 to 10^5), loaded alike everywhere by an
// affine pre-strain and held there (the same work per bonded face at every size), one thread
// (10^6 too with THERMODEM_BENCH_LARGE=1); bytes_per_grain is the heap the world holds (its
// tessellation freed) divided by its grains. DemStep3D/mechsys_beam1250: a bonded Voronoi beam like
// MechSys' test_beam (tdem/tbeam.inp: 5 × 50 × 5 cells of unit volume, sweep radius 0.1 of the cell
// size, 1250 cells), clamped at one end and bent by a prescribed velocity of the other. Bonded
// grains touch at their bonds' quadrature points (World3Config::bonded_face_contact); the
// _feature_pairs variants of the cylinder and the beam search them for feature pairs like every
// other pair, for the ratio of the two in one run. Counter bonded_face_pairs: the contacts at
// bonds' quadrature points.
#include "common/random.hpp"
#include "dem/rigid_motion.hpp"
#include "dem/world3.hpp"
#include "specimen/specimen_builder3d.hpp"
#include "specimen/voronoi3d.hpp"

#include <algorithm>
#include <benchmark/benchmark.h>
#include <cmath>
#include <cstdlib>
#include <malloc.h>
#include <omp.h>
#include <string>

using namespace thermodem;

namespace {

/// Bytes the heap holds in use now (glibc's mallinfo2: small blocks plus mmapped ones).
double heap_bytes_in_use() {
    const struct mallinfo2 m = mallinfo2();
    return static_cast<double>(m.uordblks + m.hblkhd);
}

/// The specimen as one granite-like material (contact and bond stiffnesses of the benchmarks,
/// the given friction), local damping 0.7; bonded grains touch at their bonds' quadrature
/// points unless `bonded_face_contact` is false (World3Config).
dem::World3 granite_world(const specimen::Specimen3& s, double friction, bool bonded_face_contact) {
    dem::Material m;
    m.name = "granite";
    m.contact = dem::LinearSpringContact::Params{1e8, 1e8, friction, 0.0};
    m.bond = dem::StrainBond::Params{2e9, 4.17e9, 0.024};
    dem::World3Config c;
    c.local_damping = 0.7;
    c.bonded_face_contact = bonded_face_contact;
    return dem::World3(s, std::vector<int>(s.grains.size(), 0), {m}, c);
}

/// A bonded Voronoi cylinder (H = 4R) of about `grains` grains, squeezed by its platens for
/// `squeeze_steps` steps and then held; `broken` of its bonds broken first.
dem::World3 make_cylinder(int grains, double broken = 0.0, int squeeze_steps = 1000,
                          bool bonded_face_contact = true) {
    const double radius = 0.025, height = 4 * radius;
    const double grain_size = std::cbrt(24.0 * radius * radius * radius / grains);
    specimen::VoronoiSettings v;
    v.grain_size = grain_size;
    v.seed = 1;
    const specimen::Specimen3 s = specimen::build_specimen3(
        specimen::voronoi_tessellation3d(
            specimen::cylinder_domain(radius, height, 0.5 * grain_size), v),
        0.02 * grain_size);
    dem::World3 w = granite_world(s, 0.5, bonded_face_contact);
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

/// The cylinder of make_cylinder with about `grains` grains, every grain centre moved toward
/// their mean by a relative 1e-4 before the first step (an affine pre-strain: every bonded
/// face is compressed alike, whatever the size) and every grain then held there (all its
/// degrees of freedom prescribed at rest), so that each step does the same work per bonded
/// face at every size (free, the specimen springs back in a time that grows with its size, and
/// the faces touching at a given step differ by 4x between sizes); then 2 steps. Held grains
/// skip the free rotation's update and their travels stay zero (no rebuild): a little less
/// than a free specimen's step.
dem::World3 make_prestrained_cylinder(int grains) {
    dem::World3 w = make_cylinder(grains, 0.0, 0);
    Vec3 centre = Vec3::Zero();
    for (const Vec3& x : w.grains().position)
        centre += x;
    centre /= w.grains().size();
    for (Vec3& x : w.grains().position)
        x = centre + (1.0 - 1e-4) * (x - centre);
    for (int p = 0; p < 2; ++p)
        w.set_platen_velocity(p, Vec3::Zero());
    for (int g = 0; g < w.grains().size(); ++g)
        w.prescribe(g, dem::kAllDegreesOfFreedom3, Vec3::Zero(), Vec3::Zero());
    for (int i = 0; i < 2; ++i)
        w.step();
    return w;
}

/// MechSys' Voronoi beam (tdem/test_beam.cpp with tdem/tbeam.inp, ptype voronoi): 5 × 50 × 5
/// cells of 1 cm³ (here voro++ seeds at a minimum spacing, d = (6/π)^⅓ cm), sweep radius 0.1 of
/// the cell size, every shared face bonded; the grains within one cell of y = 0 clamped, those
/// within one cell of the far end moved along z at 0.05 m/s (a bending test), 200 steps first.
dem::World3 make_mechsys_beam(bool bonded_face_contact = true) {
    const double cell = 0.01;
    specimen::VoronoiSettings v;
    v.grain_size = std::cbrt(6.0 / M_PI) * cell;
    v.seed = 1;
    const specimen::Specimen3 s = specimen::build_specimen3(
        specimen::voronoi_tessellation3d(specimen::box_domain(5 * cell, 50 * cell, 5 * cell), v),
        0.1 * cell);
    dem::World3 w = granite_world(s, 0.3, bonded_face_contact);
    for (int g = 0; g < w.grains().size(); ++g) {
        const double y = w.grains().position[g].y();
        if (y < cell) w.prescribe(g, dem::kAllDegreesOfFreedom3, Vec3::Zero(), Vec3::Zero());
        if (y > 49 * cell)
            w.prescribe(g, dem::kAllDegreesOfFreedom3, Vec3(0, 0, 0.05), Vec3::Zero());
    }
    w.set_time_step(w.stable_time_step(0.2));
    for (int i = 0; i < 200; ++i)
        w.step();
    return w;
}

/// The shares of the listed queries and edge pairs that the world's last step searched: those
/// of grain pairs without an intact bond (those touch at its quadrature points) whose bounding
/// spheres overlap and whose build distance the grains' travels could have brought within
/// r_a + r_b (dem/polyhedron_contact.hpp; the others are skipped).
std::pair<double, double> searched_shares(const dem::World3& w) {
    const dem::Grains3& g = w.grains();
    const dem::ContactCandidates3& c = w.candidates();
    const dem::FeatureCandidates3& f = c.features;
    long queries = 0, edge_pairs = 0;
    for (int k = 0; k < c.size(); ++k) {
        const int a = c.grain_a[k], b = c.grain_b[k];
        if (c.bond[k] >= 0 && !w.bonds().broken[c.bond[k]]) continue;
        const double bound = g.bound_radius[a] + g.bound_radius[b];
        if ((g.position[a] - g.position[b]).squaredNorm() >= bound * bound) continue;
        const double limit =
            dem::listed_search_limit(g.radius[a] + g.radius[b], g.travel[a] + g.travel[b]);
        const dem::CandidateRange& r = c.range[k];
        for (int q = r.query_begin; q < r.query_end; ++q)
            queries += f.query_distance[q] <= limit;
        for (int e = r.edge_begin; e < r.edge_end; ++e)
            edge_pairs += f.edge_pair_distance[e] <= limit;
    }
    return {static_cast<double>(queries) / std::max<std::size_t>(f.queries.size(), 1),
            static_cast<double>(edge_pairs) / std::max<std::size_t>(f.edge_pairs.size(), 1)};
}

void report(benchmark::State& state, const dem::World3& w) {
    state.counters["grains"] = w.grains().size();
    state.counters["candidates"] = w.candidates().size();
    const dem::FeatureCandidates3& f = w.candidates().features;
    state.counters["candidate_queries"] = static_cast<double>(f.queries.size());
    state.counters["candidate_query_features"] = static_cast<double>(f.ids.size());
    state.counters["candidate_edge_pairs"] = static_cast<double>(f.edge_pairs.size());
    const auto [queries_searched, edge_pairs_searched] = searched_shares(w);
    state.counters["queries_searched"] = queries_searched;
    state.counters["edge_pairs_searched"] = edge_pairs_searched;
    state.counters["rebuilds"] = w.broad_phase_rebuilds();
    const dem::FeatureContacts3 contacts = w.contacts();
    state.counters["feature_pairs"] = contacts.size();
    state.counters["bonded_face_pairs"] = static_cast<double>(
        std::count_if(contacts.key.begin(), contacts.key.end(),
                      [](const auto& k) { return k.kind == dem::FeaturePair::bonded_face; }));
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

void DemStep3DBeam(benchmark::State& state) {
    static const dem::World3 loaded = make_mechsys_beam();
    dem::World3 w = loaded;
    time_steps(state, w);
}

// The same two specimens with their bonded grains searched for feature pairs too.
void DemStep3DCylinderFeaturePairs(benchmark::State& state) {
    static const dem::World3 loaded = make_cylinder(2500, 0.0, 1000, false);
    dem::World3 w = loaded;
    time_steps(state, w);
}

void DemStep3DBeamFeaturePairs(benchmark::State& state) {
    static const dem::World3 loaded = make_mechsys_beam(false);
    dem::World3 w = loaded;
    time_steps(state, w);
}

// The heap is measured after the timed steps, when every list the steps cycle through has
// grown to its size.
void DemStep3DScaling(benchmark::State& state) {
    omp_set_num_threads(1);
    const double before = heap_bytes_in_use();
    dem::World3 w = make_prestrained_cylinder(static_cast<int>(state.range(0)));
    for (auto _ : state)
        w.step();
    const double bytes = heap_bytes_in_use() - before;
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
BENCHMARK(DemStep3DBeam)->Name("DemStep3D/mechsys_beam1250")->Apply(at_one_and_two_threads);
BENCHMARK(DemStep3DCylinderFeaturePairs)
    ->Name("DemStep3D/cylinder2500_feature_pairs")
    ->Apply(at_one_and_two_threads);
BENCHMARK(DemStep3DBeamFeaturePairs)
    ->Name("DemStep3D/mechsys_beam1250_feature_pairs")
    ->Apply(at_one_and_two_threads);
BENCHMARK(DemStep3DScaling)
    ->Name("DemStep3DScaling/cylinder")
    ->ArgName("grains")
    ->Arg(1000)
    ->Arg(4000)
    ->Arg(16000)
    ->Arg(64000)
    ->Arg(100000)
    ->MinTime(5.0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

/// The same at 10^6 grains (about 16 GB, 15 min to build on this machine), three steps: only
/// with THERMODEM_BENCH_LARGE=1 in the environment.
[[maybe_unused]] const bool kLargeScalingRegistered = [] {
    const char* large = std::getenv("THERMODEM_BENCH_LARGE");
    if (!large || std::string(large) != "1") return false;
    benchmark::RegisterBenchmark("DemStep3DScaling/cylinder", DemStep3DScaling)
        ->ArgName("grains")
        ->Arg(1000000)
        ->Iterations(3)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    return true;
}();
