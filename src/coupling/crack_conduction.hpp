// Heat across the cracks: a broken bond is an air gap between its two grains, and the lattice
// faces between their cells carry its interface conductance (lbm::HeatLattice::set_interfaces).
//
//   aperture   w = g·n − (r_a + r_b)  at the bond's face, linear between its two Gauss points
//              (g the gap between the two grains' core anchors, n the bond normal; m)
//   open       w > 0:  h = min(k_gap / w, h_c)                                    (W/m²K)
//   closed     w <= 0: h = h_c  (a crack closed under compression: contact conductance)
//   lattice face of direction c_q:  h_face = h |n·c_q|
// k_gap is the gap's conductivity (air 0.026 W/mK); h_c the closed crack's contact
// conductance, constant (infinite by default: a closed crack conducts like intact rock). The
// factor |n·c_q| makes a staircase of lattice faces along an oblique crack carry the crack's
// conductance per unit crack area (Σ |n·c_q| h_face over a unit length of crack = h). The
// lattice puts h in series with the rock on both sides, so a face never conducts more than
// intact rock and tends to it as w → 0.
//
// Which faces: those between a cell owned by grain a and a cell owned by grain b (the owners
// of coupling::cell_owners, fixed at the start), for every bond (a, b). Bonds never broken,
// and grains that touch without a bond, leave their faces intact.
#pragma once

#include "coupling/grain_lattice_map.hpp"
#include "dem/bonds.hpp"
#include "dem/index_csr.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <vector>

namespace thermodem::coupling {

/// The crack's conductance law ([thermal.cracks]).
struct CrackConductance {
    double gap_conductivity = 0.026;                                      ///< k_gap (W/mK): air
    double contact_conductance = std::numeric_limits<double>::infinity(); ///< h_c (W/m²K)

    /// h(w) (W/m²K) of a crack of aperture w (m).
    double conductance(double aperture) const {
        if (!(aperture > 0.0)) return contact_conductance;
        return std::min(gap_conductivity / aperture, contact_conductance);
    }
};

/// The lattice faces across each bond's face, and their conductances as the bonds break.
class CrackFaces {
  public:
    /// `owner`: the grain of each lattice cell (−1: none), as built by cell_owners. Faces at
    /// void cells (holes, regions made void) are left out.
    CrackFaces(const dem::Bonds& bonds, const std::vector<int>& owner, const Lattice2D& lattice);

    /// The interfaces of the broken bonds at the grains' current positions (faces of infinite
    /// conductance are left out: they are intact).
    std::vector<lbm::InterfaceLink> interfaces(const dem::Grains& grains, const dem::Bonds& bonds,
                                               const CrackConductance& law) const;

    /// Lattice faces across bond k's face.
    int faces_of(int bond) const { return faces_.begin[bond + 1] - faces_.begin[bond]; }

  private:
    struct Face {
        int cell;   ///< the cell on the −side
        int q;      ///< positive direction to the other cell
        Vec2 point; ///< the face's centre (m)
    };
    dem::IndexCsr faces_; ///< per bond, indices into face_
    std::vector<Face> face_;
};

/// Bond k's faces now, at its two Gauss points.
struct BondOpening {
    std::array<double, 2> aperture; ///< g·n − (r_a + r_b) (m): > 0 open
    std::array<Vec2, 2> point;      ///< midway between the two anchors (m)
    Vec2 normal;                    ///< from grain a to grain b
};
BondOpening bond_opening(const dem::Grains& grains, const dem::Bonds& bonds, int k);

} // namespace thermodem::coupling
