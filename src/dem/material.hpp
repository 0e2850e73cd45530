// Mechanical and thermal parameters of one material (SI units).
#pragma once

#include <string>

namespace thermodem::dem {

struct Material {
    std::string name;
    double density = 2650.0;                    ///< ρ (kg/m³)
    double contact_normal_stiffness = 1e8;      ///< K_n (N/m), Eq. 1
    double contact_tangential_stiffness = 1e8;  ///< K_t (N/m), Eq. 1
    double friction_coefficient = 0.5;          ///< μ, Coulomb limit |F_t| <= μ F_n
    double contact_damping_ratio = 0.0;         ///< ζ of viscous contact damping (0 = none)
    double bond_normal_modulus = 2e9;           ///< M_n (Pa), Eq. 2
    double bond_tangential_modulus = 4.17e9;    ///< M_t (Pa), Eq. 2
    double bond_strain_threshold = 0.024;       ///< ε_th, Eq. 3
    double bond_shear_strain_threshold = 0.024; ///< ε_th,t (bond law tension_shear only)
    double thermal_expansion = 0.0;             ///< α (1/K), Eq. 8: r = r0 + α L_c ΔT
    double conductivity = 0.0;                  ///< k (W/m K), Eq. 10; 0 = not given
    double heat_capacity = 0.0;                 ///< c_p (J/kg K), Eq. 10; 0 = not given
};

} // namespace thermodem::dem
