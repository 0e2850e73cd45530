// Adaptive increments (coupling/increment_halving.hpp): where an increment is halved, and that a
// run resumed after any accepted part has exactly the parts ahead of it that the uninterrupted
// run had.
#include "coupling/increment_halving.hpp"

#include <cstdint>
#include <functional>
#include <gtest/gtest.h>
#include <utility>
#include <vector>

using namespace thermodem;
using Parts = std::vector<std::pair<double, double>>;

namespace {

/// The accepted parts of the increment (start, end], run the way CoupledRun runs them: a part
/// that "breaks a bond" (`cracks`, a deterministic function of the part) and can be halved is
/// redone as its two halves.
void run_parts(const coupling::IncrementHalving& h, double start, double end,
               const std::function<bool(double, double)>& cracks, Parts& accepted) {
    if (h.can_split(start, end) && cracks(start, end)) {
        const double mid = h.midpoint(start, end);
        run_parts(h, start, mid, cracks, accepted);
        run_parts(h, mid, end, cracks, accepted);
        return;
    }
    accepted.emplace_back(start, end);
}

/// A pseudo-random but fixed choice of the parts that break bonds (always the whole increment).
bool some_crack(double start, double end) {
    if (end - start > 100.0) return true;
    std::uint64_t x = static_cast<std::uint64_t>(start * 1000.0) * 0x9E3779B97F4A7C15ull ^
                      static_cast<std::uint64_t>(end * 7919.0);
    x ^= x >> 31;
    x *= 0xBF58476D1CE4E5B9ull;
    return (x >> 40) % 3 != 0;
}

} // namespace

TEST(IncrementHalving, HalvesOnThermalStepsDownToTheSmallestPart) {
    // base increment 150 s, 3 halvings (18.75 s), lattice step 2.5 s
    const coupling::IncrementHalving h(150.0, 3, 2.5);
    EXPECT_DOUBLE_EQ(h.midpoint(0.0, 150.0), 75.0);
    EXPECT_DOUBLE_EQ(h.midpoint(0.0, 37.5), 20.0); // 18.75 s = 7.5 steps, rounded to 8
    EXPECT_TRUE(h.can_split(0.0, 150.0));
    EXPECT_TRUE(h.can_split(0.0, 37.5));
    EXPECT_FALSE(h.can_split(0.0, 20.0)); // below two smallest parts
    Parts all;
    run_parts(
        h, 0.0, 150.0, [](double, double) { return true; }, all);
    ASSERT_EQ(all.size(), 8u); // 2^3 parts, ends on the step grid
    EXPECT_DOUBLE_EQ(all.front().first, 0.0);
    EXPECT_DOUBLE_EQ(all.back().second, 150.0);
    for (std::size_t k = 1; k < all.size(); ++k)
        EXPECT_DOUBLE_EQ(all[k].first, all[k - 1].second);
    const coupling::IncrementHalving never(150.0, 0, 2.5);
    EXPECT_FALSE(never.can_split(0.0, 150.0));
}

// For every part the uninterrupted run accepted, a resume at its end runs exactly the parts
// that followed it, whatever parts broke bonds (continuous time and a lattice clock that
// drifts from the step grid by rounding).
TEST(IncrementHalving, AResumeAfterAnyPartRunsTheRestAsTheUninterruptedRun) {
    const std::vector<std::function<bool(double, double)>> patterns = {
        [](double, double) { return true; }, // every part breaks bonds: 16 smallest parts
        some_crack, [](double a, double) { return a < 1260.0; }, // only the early parts
    };
    for (double step : {0.0, 3.2026})
        for (const auto& cracks : patterns) {
            const coupling::IncrementHalving h(150.0, 4, step);
            const double start = h.on_step(1200.0), end = h.on_step(1350.0);
            Parts full;
            run_parts(h, start, end, cracks, full);
            ASSERT_GE(full.size(), 3u) << "the pattern should halve some parts";
            for (std::size_t k = 0; k < full.size(); ++k) {
                const double clock = full[k].second * (1.0 + 1e-15); // the lattice's summed steps
                Parts resumed;
                for (const auto& [a, b] : h.remaining_parts(start, end, clock))
                    run_parts(h, a, b, cracks, resumed);
                const Parts expected(full.begin() + static_cast<long>(k) + 1, full.end());
                EXPECT_EQ(resumed, expected) << "step " << step << ", resumed after part " << k;
            }
            const Parts whole = h.remaining_parts(start, end, start);
            ASSERT_EQ(whole.size(), 1u);
            EXPECT_EQ(whole.front(), std::make_pair(start, end));
        }
}
