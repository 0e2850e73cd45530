// The paper's bond as its code, MechSys (Galindo-Torres; BInteracton in lib/dem/interacton.h),
// implements it: a bond that carries no compression and is tested at the face centre.
//
// With the strains of strain_bond.hpp averaged over the two Gauss points (the strains at the
// face centre, where MechSys measures them):
//   F_n = M_n A ⟨ε̄_n⟩,   F_t = M_t A ε̄_t,   ⟨x⟩ = max(x, 0)                      (N)
// applied half at each Gauss point (a single force at the face centre: the bond resists no
// relative rotation), and it breaks for ever when
//   (⟨ε̄_n⟩ + |ε̄_t|)/ε_th > 1                                              (paper Eq. 3)
// Compression between the bonded grains goes through their contacts only (their rims start
// exactly touching: the cores are r_a + r_b apart); a relative rotation does not enter the breakage
// test (MechSys weights the twist angle by 0). thermodem's default laws (strain_threshold,
// tension_shear) evaluate the traction at each Gauss point instead, so that the bond also carries
// compression and bending.
//
// Parameters: those of StrainBond (M_n, M_t, ε_th; the same keys, mixed the same way).
#pragma once

#include "dem/laws/strain_bond.hpp"

#include <algorithm>
#include <cmath>

namespace thermodem::dem {

struct MechSysBond : StrainBondParameters {
    static constexpr const char* keyword = "mechsys";
    /// The kernel passes both Gauss points the mean of their strains.
    static constexpr bool at_face_centre = true;

    static BondTraction evaluate(double normal_strain, double tangential_strain, const Params& p) {
        const double opening = std::max(normal_strain, 0.0);
        return {p.normal_modulus * opening, p.tangential_modulus * tangential_strain,
                (opening + std::abs(tangential_strain)) / p.strain_threshold,
                opening / p.strain_threshold};
    }
};

/// True for a law that is evaluated with the face-centre strains (both Gauss points averaged).
template <class Law> constexpr bool evaluated_at_face_centre = requires {
    requires Law::at_face_centre;
};

} // namespace thermodem::dem
