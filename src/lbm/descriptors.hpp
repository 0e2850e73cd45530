// Lattice descriptors of the heat solver: D2Q5 and D3Q7 (paper Eqs. 12–14).
//
// Equilibrium g_q^eq = w_q T; the lattice sound speed squared c_s² = Σ_q w_q c_qx² sets the
// diffusivity of the BGK scheme, κ = c_s² (τ − ½) δx²/δt, so
//   τ = ½ + κ δt / (c_s² δx²):  D2Q5 (c_s² = 1/3): τ = ½ + 3κδt/δx²;  D3Q7 (c_s² = 1/4): Eq. 14.
#pragma once

#include <array>

namespace thermodem::lbm {

struct D2Q5 {
    static constexpr int D = 2;
    static constexpr int Q = 5;
    static constexpr const char* name = "D2Q5";
    static constexpr double cs2 = 1.0 / 3.0;
    static constexpr std::array<double, Q> w = {1.0 / 3, 1.0 / 6, 1.0 / 6, 1.0 / 6, 1.0 / 6};
    static constexpr std::array<std::array<int, 3>, Q> c = {
        {{0, 0, 0}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}}};
    static constexpr std::array<int, Q> opposite = {0, 2, 1, 4, 3};
};

struct D3Q7 {
    static constexpr int D = 3;
    static constexpr int Q = 7;
    static constexpr const char* name = "D3Q7";
    static constexpr double cs2 = 1.0 / 4.0;
    static constexpr std::array<double, Q> w = {1.0 / 4, 1.0 / 8, 1.0 / 8, 1.0 / 8,
                                                1.0 / 8, 1.0 / 8, 1.0 / 8};
    static constexpr std::array<std::array<int, 3>, Q> c = {
        {{0, 0, 0}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}};
    static constexpr std::array<int, Q> opposite = {0, 2, 1, 4, 3, 6, 5};
};

} // namespace thermodem::lbm
