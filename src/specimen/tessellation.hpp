// A planar tessellation: nodes and convex cells (node index lists), optionally tagged with a
// mesh physical group. It is the common input of every specimen generator (square grid, gmsh
// triangle mesh, user .msh file); cells that share an edge (two node indices) become bonded
// grains.
#pragma once

#include "common/vec.hpp"

#include <string>
#include <vector>

namespace thermodem::specimen {

struct Tessellation {
    std::vector<Vec2> nodes;
    std::vector<int> cell_begin{0};  ///< CSR offsets into cell_nodes, size cells + 1
    std::vector<int> cell_nodes;     ///< node indices of all cells, each cell in order
    std::vector<int> cell_group;     ///< physical group index per cell, -1 when none
    std::vector<std::string> groups; ///< physical group names
    std::string source;              ///< where the tessellation came from (for messages)

    int cell_count() const { return static_cast<int>(cell_begin.size()) - 1; }
    void add_cell(const std::vector<int>& node_ids, int group = -1);
    std::vector<Vec2> cell_polygon(int cell) const;
};

/// An edge shared by two cells: the cells and the edge's two node indices.
struct SharedEdge {
    int cell_a;
    int cell_b;
    int node_0;
    int node_1;
};

/// All edges shared by exactly two cells, in a deterministic order (sorted by node pair).
/// Throws InputError when an edge belongs to more than two cells (overlapping cells).
std::vector<SharedEdge> shared_edges(const Tessellation& tess);

} // namespace thermodem::specimen
