// Between grains and the background heat lattice (paper §2.1.2, last paragraph):
//  - which material each lattice cell is made of (the grain its centre lies in), so that
//    heterogeneous k, ρ, c_p follow the minerals;
//  - the temperature of each grain: the mean over the lattice nodes (cell centres) inside the
//    grain's sphero-polygon; a grain with no node inside takes the temperature interpolated
//    at its centre of mass.
#pragma once

#include "dem/grains.hpp"
#include "lbm/heat_lattice.hpp"

#include <vector>

namespace thermodem::coupling {

using Lattice2D = lbm::HeatLattice<lbm::D2Q5>;

/// Distance from p to the surface of grain g (core polygon ⊕ disc of radius r): ≤ 0 inside,
/// −r at the core (m). Uses the grain's current world vertices.
double grain_surface_distance(const dem::Grains& grains, int g, const Vec2& p);

/// For every lattice cell, the grain whose surface is nearest its centre among the grains
/// within `tolerance` (m) of it (inside counts as distance ≤ 0), or −1 for a cell outside
/// the specimen (a hole, a cell beyond the boundary). The tolerance closes the small gaps
/// the rounded corners of sphero-polygons leave between neighbours.
std::vector<int> cell_owners(const dem::Grains& grains, const Lattice2D& lattice, double tolerance);

/// Grain temperatures from the lattice into grains.temperature (°C): mean over the
/// non-void nodes inside each grain, else multilinear interpolation at its centre. Returns
/// how many grains used the interpolation.
int project_temperatures(dem::Grains& grains, const Lattice2D& lattice);

} // namespace thermodem::coupling
