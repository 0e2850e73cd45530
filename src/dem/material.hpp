// Mechanical parameters of one material (SI units). Thermal ones join in the coupling work.
#pragma once

#include <string>

namespace thermodem::dem {

struct Material {
    std::string name;
    double density = 2650.0;                   ///< ρ (kg/m³)
    double contact_normal_stiffness = 1e8;     ///< K_n (N/m), Eq. 1
    double contact_tangential_stiffness = 1e8; ///< K_t (N/m), Eq. 1
    double friction_coefficient = 0.5;         ///< μ, Coulomb limit |F_t| <= μ F_n
    double contact_damping_ratio = 0.0;        ///< ζ of viscous contact damping (0 = none)
    double bond_normal_modulus = 2e9;          ///< M_n (Pa), Eq. 2
    double bond_tangential_modulus = 4.17e9;   ///< M_t (Pa), Eq. 2
    double bond_strain_threshold = 0.024;      ///< ε_th, Eq. 3
};

} // namespace thermodem::dem
