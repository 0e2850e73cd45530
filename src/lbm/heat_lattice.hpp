// Heat conduction ρ c_p ∂T/∂t = ∇·(k ∇T) by BGK lattice Boltzmann (paper Eqs. 10–16) on a
// regular lattice of cubic cells of side δx, one node at each cell centre.
//
//   g_q(x + c_q δt, t + δt) = g_q − (g_q − g_q^eq)/τ(x)
//   g_q^eq = w_q T (q ≠ 0),  g_0^eq = (C/C0) T − (1 − w_0) T,   T = (C0/C) Σ_q g_q
//   τ(x) = ½ + (k(x)/C0) δt/(c_s² δx²),   C = ρ c_p of the cell, C0 = min C over the lattice.
// For a homogeneous material (C = C0) this is the paper's scheme (g^eq = w_q T, Eqs. 11–15).
// With heterogeneous ρ c_p the zeroth moment Σ g = (C/C0) T is the cell's energy density,
// so heat is conserved exactly and the flux −k∇T is continuous across material interfaces
// (a conjugate heat-transfer formulation in the spirit of Karani and Huber, PRE 2015).
//
// Populations are stored structure-of-arrays (one array per direction) on a grid padded by one
// ghost layer, in two buffers. One fused pass collides every cell and pushes its populations
// to the neighbours; a second pass over the precomputed boundary links (material cell → ghost
// or void cell) writes the populations that come back in, by the link's condition:
//   insulated:          g_opp = g_q*                      (bounce-back, zero flux)
//   fixed temperature:  g_opp = −g_q* + 2 w_q T_w(t)      (anti-bounce-back, T_w at the wall)
//   fixed flux q_w:     g_opp = g_q* + q_w δt/(C0 δx)     (q_w in W/m², > 0 into the material)
// Walls lie half-way between the last node and the ghost node, i.e. on the faces of the
// domain [origin, origin + n δx], which makes the conditions second-order accurate.
// Heater cells are held at a prescribed temperature (equilibrium populations).
//
// Interfaces (cracks): a face between two material cells a → b (direction q) may carry an
// interface conductance h (W/m²K). After streaming, the two populations that crossed it are
// partly reflected (partial bounce-back):
//   g_q(b) = t g_q*(a) + (1 − t) g_q̄*(b),   g_q̄(a) = t g_q̄*(b) + (1 − t) g_q*(a),
//   t = 1 / (1 + w_q C0 δx / (h δt)).
// The pair's sum is unchanged (heat is conserved exactly, to round-off), the net flux across
// the face is t times that of free streaming, and in steady conduction the temperature jumps
// by ΔT = q/h across the face, exactly for any τ and material on either side (docs/model.md,
// "Heat across cracks", has the derivation). t = 1 is the intact face; h = 0 insulates it.
#pragma once

#include "common/state_io.hpp"
#include "lbm/descriptors.hpp"
#include "lbm/time_function.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace thermodem::lbm {

enum class BoundaryKind { insulated, fixed_temperature, fixed_flux };

struct BoundaryCondition {
    BoundaryKind kind = BoundaryKind::insulated;
    TimeFunction value = TimeFunction::constant(0.0); ///< T_w (°C) or q_w (W/m²)
    std::string name;
};

/// A face between two material cells with a finite interface conductance (a crack).
struct InterfaceLink {
    int cell = 0;             ///< interior index of the cell on one side
    int q = 1;                ///< direction from it to the cell on the other side (1 … Q−1)
    double conductance = 0.0; ///< h (W/m²K) per unit area of the face, >= 0
};

/// Sides of the lattice box: x−, x+, y−, y+, z−, z+.
enum class Side { left, right, bottom, top, back, front };

template <class Desc> class HeatLattice {
  public:
    static constexpr int D = Desc::D;
    static constexpr int Q = Desc::Q;

    /// `cells` per axis (the third is ignored in 2D), node spacing δx (m), time step δt (s).
    HeatLattice(std::array<int, 3> cells, double spacing, std::array<double, 3> origin,
                double time_step, double initial_temperature);

    // --- set-up (before the first step) ---------------------------------------------------
    /// Uniform material: κ = k/(ρ c_p) (m²/s) and ρ c_p (J/m³K).
    void set_uniform_material(double diffusivity, double heat_capacity_per_volume);
    /// Material of one cell (interior index, see cell()): κ (m²/s) and ρ c_p (J/m³K).
    void set_cell_material(int cell, double diffusivity, double heat_capacity_per_volume);
    /// Registers a condition; returns its id.
    int add_condition(BoundaryCondition bc);
    void set_side(Side side, int condition);
    int side_condition(Side side) const { return side_condition_[static_cast<int>(side)]; }
    /// Makes a cell void (no material); links into it use the given condition.
    void set_void(int cell, int condition);
    /// Holds the cell at the prescribed temperature (a heater).
    void set_fixed(int cell, int condition);
    /// Sets the temperature of one cell (equilibrium populations).
    void set_temperature(int cell, double temperature);
    /// Fixes the materials (C0, τ per cell), writes the initial populations and builds the
    /// boundary links. Throws InputError when no material cell remains. Called by the first
    /// step() if not called before; materials cannot change afterwards.
    void finalize();

    // --- interfaces (after finalize; they may change between steps) ------------------------
    /// Replaces the interfaces: each face at most once (from either side), between two
    /// material cells. A conductance so large that t rounds to 1 (infinite, or a crack
    /// closed to rounding) is no interface. Throws std::invalid_argument
    /// for a face off the lattice, at a void cell, listed twice, or h < 0 or NaN.
    void set_interfaces(const std::vector<InterfaceLink>& links);
    /// Faces with an interface (finite h) now.
    int interface_count() const { return static_cast<int>(interfaces_.size()); }

    // --- checkpoints (after finalize) -------------------------------------------------------
    /// The populations and the clock: everything later steps depend on.
    void save(StateSink& sink, const std::string& prefix) const;
    void restore(StateSource& source, const std::string& prefix);

    // --- stepping -------------------------------------------------------------------------
    void step();
    double time() const { return time_; }
    long steps() const { return steps_; }

    // --- read access -------------------------------------------------------------------------
    int cell(int i, int j, int k = 0) const { return (k * n_[1] + j) * n_[0] + i; }
    int cell_count() const { return n_[0] * n_[1] * n_[2]; }
    const std::array<int, 3>& cells() const { return n_; }
    double spacing() const { return dx_; }
    double time_step() const { return dt_; }
    const std::array<double, 3>& origin() const { return origin_; }
    /// Centre of a cell (m).
    std::array<double, 3> centre(int cell) const;
    bool is_void(int cell) const { return void_[cell] != 0; }
    double temperature(int cell) const;
    std::vector<double> temperatures() const;
    /// Relaxation time of a cell (after finalize()).
    double tau(int cell) const { return 1.0 / omega_[padded(cell)]; }
    /// Σ ρ c_p T δx^D over material cells (J, per metre of thickness in 2D).
    double heat_content() const;
    /// Heat that entered through condition `id` in the last step, per unit time and per unit
    /// wall area (W/m²), averaged over that condition's links.
    double mean_flux(int condition) const;
    /// Temperature at a point by multilinear interpolation between cell centres.
    double temperature_at(const std::array<double, 3>& x) const;
    double min_tau() const;
    double max_tau() const;

  private:
    struct Link {
        std::int64_t cell;      ///< padded index of the material cell
        std::int64_t neighbour; ///< padded index of the ghost/void cell it streams into
        int q;                  ///< direction leaving the material cell
        int condition;
    };
    /// A face with an interface: the padded cells on its two sides, the direction a → b and
    /// the reflected fraction 1 − t.
    struct Interface {
        std::int64_t a, b;
        int q;
        double reflected;
    };
    std::int64_t padded(int cell) const;
    void collide_and_stream();
    void apply_interfaces();
    enum class CellData { uniform, indexed, per_cell };
    template <CellData Mode> void stream_rows();
    void index_materials();
    void apply_boundaries();

    std::array<int, 3> n_;
    std::array<int, 3> pn_; ///< padded sizes
    std::array<std::int64_t, Q> offset_;
    double dx_, dt_;
    std::array<double, 3> origin_;
    double initial_temperature_;
    std::array<std::vector<double>, Q> f_, f_next_;
    void write_equilibrium(std::int64_t p, double temperature);

    std::vector<double> conductivity_; ///< k per interior cell (W/mK)
    std::vector<double> capacity_;     ///< ρ c_p per interior cell (J/m³K)
    std::vector<double> initial_;      ///< temperature per interior cell until finalize()
    double c0_ = 0.0;                  ///< reference ρ c_p, min over material cells
    std::vector<double> omega_;        ///< 1/τ per padded cell (0 for ghost and void)
    std::vector<double> ratio_;        ///< C0/C per padded cell
    /// The kernel's view of the cells when there are at most 256 distinct (ω, C0/C) pairs
    /// (a few minerals, void): one byte per padded cell indexing the two small tables, so a
    /// heterogeneous step reads 1 byte of material per cell instead of 16.
    std::vector<std::uint8_t> material_of_cell_;
    std::vector<double> omega_table_, ratio_table_;
    bool indexed_ = false;
    std::vector<std::uint8_t> void_;  ///< per interior cell
    std::vector<int> side_condition_; ///< per Side
    std::vector<int> void_condition_; ///< per interior cell, -1 for material
    std::vector<BoundaryCondition> conditions_;
    std::vector<std::pair<std::int64_t, int>> fixed_; ///< heater cells (padded index, condition)
    std::vector<Link> links_;
    std::vector<Interface> interfaces_; ///< sorted by (a, q)
    std::vector<double> flux_sum_;      ///< per condition, last step (W/m² summed over links)
    std::vector<int> flux_links_;
    bool finalized_ = false;
    bool uniform_ = false; ///< one material everywhere, no void: the kernel reads no per-cell data
    double uniform_omega_ = 0.0;
    double time_ = 0.0;
    long steps_ = 0;
};

/// τ = ½ + κ δt/(c_s² δx²) (κ = k/C0) and its inverse for the time step.
template <class Desc> double relaxation_time(double diffusivity, double dt, double dx) {
    return 0.5 + diffusivity * dt / (Desc::cs2 * dx * dx);
}
template <class Desc> double time_step_for_tau(double tau, double diffusivity, double dx) {
    return (tau - 0.5) * Desc::cs2 * dx * dx / diffusivity;
}

/// The range of τ accepted by scenarios: stable (τ > ½) and accurate.
inline constexpr double kTauMin = 0.51;
inline constexpr double kTauMax = 3.0;

extern template class HeatLattice<D2Q5>;
extern template class HeatLattice<D3Q7>;

} // namespace thermodem::lbm
