// One material: what every law needs (density, the thermal constants) and the parameters of
// the active contact and bond laws, each read, validated and mixed by its law (dem/laws/).
#pragma once

#include "dem/laws/law_parameters.hpp"
#include "dem/laws/linear_spring_contact.hpp"
#include "dem/laws/strain_bond.hpp"

#include <string>

namespace thermodem::dem {

struct Material {
    std::string name;
    double density = 2650.0;        ///< ρ (kg/m³)
    double thermal_expansion = 0.0; ///< α (1/K), Eq. 8: r = r0 + α L_c ΔT
    double conductivity = 0.0;      ///< k (W/m K), Eq. 10; 0 = not given
    double heat_capacity = 0.0;     ///< c_p (J/kg K), Eq. 10; 0 = not given
    /// The contact law's Params (the default law's defaults until a law reads them).
    LawParameters contact = LinearSpringContact::Params{};
    /// The bond law's Params (the default law's defaults until a law reads them).
    LawParameters bond = StrainBond::Params{};

    /// The contact law's parameters as its own type, e.g. contact_params<LinearSpringContact>().
    template <class Law> typename Law::Params& contact_params() {
        return contact.get<typename Law::Params>();
    }
    template <class Law> typename Law::Params& bond_params() {
        return bond.get<typename Law::Params>();
    }
    template <class Law> const typename Law::Params& contact_params() const {
        return contact.get<typename Law::Params>();
    }
    template <class Law> const typename Law::Params& bond_params() const {
        return bond.get<typename Law::Params>();
    }
};

} // namespace thermodem::dem
