#pragma once

namespace thermodem::dem {

/// Parameters of the contact between two materials (or a grain and a platen).
struct ContactParams {
    double normal_stiffness;     ///< K_n (N/m)
    double tangential_stiffness; ///< K_t (N/m)
    double friction;             ///< μ
    double damping_ratio;        ///< ζ, viscous damping γ = 2ζ√(m_eff K)
};

/// Parameters of the bond between two materials.
struct BondParams {
    double normal_modulus;         ///< M_n (Pa)
    double tangential_modulus;     ///< M_t (Pa)
    double strain_threshold;       ///< ε_th (tensile threshold of the tension_shear law)
    double shear_strain_threshold; ///< ε_th,t (tension_shear law only)
};

} // namespace thermodem::dem
