// Strain-based cohesive bond (paper Eqs. 2–3, rest state following thermal expansion, Eq. 9).
//
// At each of the two Gauss points of the shared face (s = ±L/(2√3) from its midpoint, so the
// two-point rule integrates a linear traction over the face exactly):
//   g   = gap vector between the two grains' core anchor points                   (m)
//   ε_n = (g·n − (r_a + r_b)) / L0,   ε_t = (g·t) / L0,   L0 = r_a0 + r_b0         (–)
//   F_n = M_n (A/2) ε_n,   F_t = M_t (A/2) ε_t     (pulling the faces back together) (N)
// The rest gap r_a + r_b follows the current sweep radii, so free thermal expansion is
// stress-free. The bond breaks for ever when (|ε_n| + |ε_t|)/ε_th > 1 at either Gauss point.
//
// Parameters ([[material]] keys, all > 0 and required): M_n bond_normal_modulus_Pa, M_t
// bond_tangential_modulus_Pa, ε_th bond_strain_threshold. Two materials bonded: the arithmetic
// mean of each. No history per bond beyond its broken flag (kept by the kernel).
#pragma once

#include "dem/laws/law_parameters.hpp"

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

/// The parameters of the strain bonds with one threshold (StrainBond, MechSysBond).
struct StrainBondParameters {
    struct Params {
        double normal_modulus = 2e9;        ///< M_n (Pa)
        double tangential_modulus = 4.17e9; ///< M_t (Pa)
        double strain_threshold = 0.024;    ///< ε_th
    };

    static Params read(ParameterSource& s) {
        Params p;
        p.normal_modulus = s.number("bond_normal_modulus_Pa", Bounds::positive());
        p.tangential_modulus = s.number("bond_tangential_modulus_Pa", Bounds::positive());
        p.strain_threshold = s.number("bond_strain_threshold", Bounds::positive());
        return p;
    }
    static Params mix(const Params& a, const Params& b) {
        return {0.5 * (a.normal_modulus + b.normal_modulus),
                0.5 * (a.tangential_modulus + b.tangential_modulus),
                0.5 * (a.strain_threshold + b.strain_threshold)};
    }
    /// The bond's normal stiffness per unit area and strain, M_n (Pa): k_n = M_n A / L0.
    static double normal_modulus(const Params& p) { return p.normal_modulus; }
    /// Upper bound of its moduli (Pa), for the critical time step.
    static double modulus_bound(const Params& p) {
        return std::max(p.normal_modulus, p.tangential_modulus);
    }
};

struct StrainBond : StrainBondParameters {
    static constexpr const char* keyword = "strain_threshold";

    static BondTraction evaluate(double normal_strain, double tangential_strain, const Params& p) {
        return {p.normal_modulus * normal_strain, p.tangential_modulus * tangential_strain,
                (std::abs(normal_strain) + std::abs(tangential_strain)) / p.strain_threshold,
                std::max(normal_strain, 0.0) / p.strain_threshold};
    }
};

} // namespace thermodem::dem
