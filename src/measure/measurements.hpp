// Measurements of a DEM world: platen stress and strain, Love–Weber stresses, crack counts,
// kinetic energy and the unbalanced-force ratio. Sign conventions: Love–Weber stress is
// tension-positive (continuum convention); platen stress and axial strain are
// compression-positive (the rock-testing convention).
#pragma once

#include <utility>

#include "dem/world.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace thermodem::measure {

struct PlatenReading {
    std::string name;
    double normal_force; ///< force pressing the platen, along -normal (N), compression > 0
    double stress;       ///< normal_force / (loaded length × thickness) (Pa)
    double displacement; ///< distance moved along its normal since the start (m)
};

struct Snapshot {
    long step;
    double time;                   ///< (s)
    double kinetic_energy;         ///< Σ ½mv² + ½Iω² (J)
    double unbalanced_force_ratio; ///< mean |F_net| of free grains / mean |interaction force|
    int contacts_touching;
    int bonds_intact;
    int cracks_tensile;
    int cracks_shear;
    Mat2 mean_stress; ///< volume average of the stresses of grains without prescribed motion
                      ///< (a held grain's support reaction is not an interaction) (Pa), tension > 0
    double largest_grain_stress; ///< largest |principal stress| of a grain without prescribed
                                 ///< motion (Pa)
    std::vector<PlatenReading> platens;
    double axial_strain; ///< between the first two platens, compression > 0; NaN if none
};

Snapshot snapshot(const dem::World& world);

struct ForceBalance {
    double mean_unbalanced;  ///< mean |net force| over the free degrees of freedom of grains (N)
    double mean_interaction; ///< mean |force| over touching contacts and intact bonds (N)
};
ForceBalance force_balance(const dem::World& world);

/// Best-fit homogeneous strain ε = ½(F + Fᵀ) − I of the map X → x = F X + c that takes the
/// reference grain centres to the current ones (least squares; needs D + 1 grains not on one
/// line or plane). In 2D and 3D.
template <int D>
Eigen::Matrix<double, D, D> affine_strain(const std::vector<Vec<D>>& reference,
                                          const std::vector<Vec<D>>& current) {
    using Mat = Eigen::Matrix<double, D, D>;
    // Least squares x = F X + c: with X, x centred on their means, F = (Σ x Xᵀ)(Σ X Xᵀ)⁻¹.
    const std::size_t n = reference.size();
    Vec<D> mean_ref = Vec<D>::Zero(), mean_cur = Vec<D>::Zero();
    for (std::size_t i = 0; i < n; ++i) {
        mean_ref += reference[i] / static_cast<double>(n);
        mean_cur += current[i] / static_cast<double>(n);
    }
    Mat xX = Mat::Zero(), XX = Mat::Zero();
    for (std::size_t i = 0; i < n; ++i) {
        const Vec<D> X = reference[i] - mean_ref, x = current[i] - mean_cur;
        xX += x * X.transpose();
        XX += X * X.transpose();
    }
    const Mat F = xX * XX.inverse();
    return 0.5 * (F + F.transpose()) - Mat::Identity();
}
// Compiled once, in measurements.cpp.
extern template Mat2 affine_strain<2>(const std::vector<Vec2>&, const std::vector<Vec2>&);
extern template Mat3 affine_strain<3>(const std::vector<Vec3>&, const std::vector<Vec3>&);

/// The box (m) around the grains' outer boundaries: world core vertices ± their sweep radius
/// (where a laboratory test's platens meet a specimen that is no longer the tessellation's).
std::pair<Vec2, Vec2> specimen_box(const dem::World& world);

/// Sum of the interaction forces on the given grains (N): for a prescribed boundary group, the
/// force the rest of the specimen exerts on it (the opposite of the support's reaction).
Vec2 group_force(const dem::World& world, const std::vector<int>& grains);

/// max(|σ1|, |σ2|) of a symmetric 2 x 2 stress (Pa).
inline double largest_principal_magnitude(const Mat2& s) {
    const double mean = 0.5 * (s(0, 0) + s(1, 1));
    const double radius = std::hypot(0.5 * (s(0, 0) - s(1, 1)), s(0, 1));
    return std::abs(mean) + radius;
}

/// Love–Weber stress of each grain, σ = (1/V) Σ_c (x_c − x) ⊗ f_c over its contacts, bonds and
/// platen contacts, with V = A_cell t, A_cell the grain's tessellation cell in the reference
/// state (its share of the specimen, pores included, so that volume averages are averages over
/// the specimen; nominal stresses, like the platens' and the boundary groups')
/// (Pa, tension positive).
std::vector<Mat2> grain_stresses(const dem::World& world);

/// Tensile strength of a Brazilian disc (paper Eq. 27): σt = 2 F_max / (π D t), with F_max the
/// peak platen force (N), D the disc's diameter (m) and t its thickness (m); result in Pa.
inline double brazilian_tensile_strength(double peak_force, double diameter, double thickness) {
    return 2.0 * peak_force / (3.14159265358979323846 * diameter * thickness);
}

} // namespace thermodem::measure
