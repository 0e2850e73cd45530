// Strain-based cohesive bond (paper Eqs. 2–3, rest state following thermal expansion, Eq. 9).
//
// At each of the two Gauss points of the shared face (s = ±L/(2√3) from its midpoint, so the
// two-point rule integrates a linear traction over the face exactly):
//   g   = gap vector between the two grains' core anchor points                   (m)
//   ε_n = (g·n − (r_a + r_b)) / L0,   ε_t = (g·t) / L0,   L0 = r_a0 + r_b0         (–)
//   F_n = M_n (A/2) ε_n,   F_t = M_t (A/2) ε_t     (pulling the faces back together) (N)
// The rest gap r_a + r_b follows the current sweep radii, so free thermal expansion is
// stress-free. The bond breaks for ever when (|ε_n| + |ε_t|)/ε_th > 1 at either Gauss point.
#pragma once

#include "dem/laws/contact_params.hpp"

#include <algorithm>
#include <cmath>

namespace thermodem::dem {

/// What a bond law returns at one Gauss point.
struct BondTraction {
    double normal;     ///< σ_n (Pa), positive in tension
    double tangential; ///< τ (Pa)
    double criterion;  ///< the law's breakage measure; the bond breaks when > 1
    double opening;    ///< the part of `criterion` that opening (ε_n > 0) makes: a bond that
                       ///< fails with opening >= criterion / 2 leaves a tensile crack
};

/// Where and how a bond failed, by its law's criterion (dem/kernels.hpp, bond_failure).
struct BondFailure {
    int gauss_point; ///< the Gauss point with the larger criterion
    bool tensile;    ///< opening made at least half the criterion there
};

struct StrainBond {
    static constexpr const char* keyword = "strain_threshold";

    static BondTraction evaluate(double normal_strain, double tangential_strain,
                                 const BondParams& p) {
        return {p.normal_modulus * normal_strain, p.tangential_modulus * tangential_strain,
                (std::abs(normal_strain) + std::abs(tangential_strain)) / p.strain_threshold,
                std::max(normal_strain, 0.0) / p.strain_threshold};
    }
};

} // namespace thermodem::dem
