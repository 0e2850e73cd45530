// Strain bond whose compression never breaks it (a tension–shear strength envelope).
//
// Same elastic law as StrainBond (paper Eq. 2, strains defined in strain_bond.hpp):
//   F_n = M_n (A/2) ε_n,   F_t = M_t (A/2) ε_t
// but the breakage criterion counts only opening and sliding:
//   ⟨ε_n⟩/ε_th + |ε_t|/ε_th,t > 1,   ⟨x⟩ = max(x, 0)
// with ε_th the tensile and ε_th,t the shear strain threshold. Rationale: the paper's Eq. 3
// (|ε_n| + |ε_t|)/ε_th > 1 breaks a bond squeezed by ε_th exactly as one pulled by ε_th, so a
// compression test fails by crushing the bonds at the same strain that splits a Brazilian
// disc, which caps σc/σt (docs/validation.md). Cemented grain contacts (Potyondy and Cundall
// 2004's parallel bond; MUSEN's "compressive breakage" off by default) fail in tension and
// shear only; compressive strength then comes from shear failure and friction.
//
// Parameters: StrainBond's (M_n, M_t, ε_th) and ε_th,t bond_shear_strain_threshold (> 0,
// default ε_th); mixed as arithmetic means.
#pragma once

#include "dem/laws/law_parameters.hpp"
#include "dem/laws/strain_bond.hpp"

#include <algorithm>
#include <cmath>

namespace thermodem::dem {

struct TensionShearBond {
    static constexpr const char* keyword = "tension_shear";

    struct Params {
        double normal_modulus = 2e9;           ///< M_n (Pa)
        double tangential_modulus = 4.17e9;    ///< M_t (Pa)
        double strain_threshold = 0.024;       ///< ε_th, tensile
        double shear_strain_threshold = 0.024; ///< ε_th,t
    };

    static Params read(ParameterSource& s) {
        const StrainBond::Params e = StrainBond::read(s);
        return {e.normal_modulus, e.tangential_modulus, e.strain_threshold,
                s.number("bond_shear_strain_threshold", e.strain_threshold, Bounds::positive())};
    }
    static Params mix(const Params& a, const Params& b) {
        return {0.5 * (a.normal_modulus + b.normal_modulus),
                0.5 * (a.tangential_modulus + b.tangential_modulus),
                0.5 * (a.strain_threshold + b.strain_threshold),
                0.5 * (a.shear_strain_threshold + b.shear_strain_threshold)};
    }
    static double normal_modulus(const Params& p) { return p.normal_modulus; }
    static double modulus_bound(const Params& p) {
        return std::max(p.normal_modulus, p.tangential_modulus);
    }

    static BondTraction evaluate(double normal_strain, double tangential_strain, const Params& p) {
        const double opening = std::max(normal_strain, 0.0) / p.strain_threshold;
        return {p.normal_modulus * normal_strain, p.tangential_modulus * tangential_strain,
                opening + std::abs(tangential_strain) / p.shear_strain_threshold, opening};
    }
};

} // namespace thermodem::dem
