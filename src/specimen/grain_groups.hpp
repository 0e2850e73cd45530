// Named groups of grains for boundary conditions and measurements, selected by geometry
// (box, band along a side of the specimen, circle, annulus) or by mesh physical group.
#pragma once

#include "specimen/specimen_builder.hpp"

#include <string>
#include <vector>

namespace thermodem::specimen {

enum class Side { bottom, top, left, right };

struct GroupSelector {
    enum class Kind { box, band, circle, annulus, physical_group, all } kind = Kind::all;
    std::string name;   ///< the group's name (for messages)
    Vec2 box_min{0, 0}; ///< box: grains whose centroid lies in [min, max]
    Vec2 box_max{0, 0};
    Side side = Side::bottom; ///< band: grains any part of which lies within width of the side
    double width = 0.0;
    Vec2 center{0, 0}; ///< circle / annulus: centroid distance from center
    double inner_radius = 0.0;
    double outer_radius = 0.0;
    std::string physical_group; ///< physical_group: cells tagged with this name in the mesh
};

/// Indices of the grains the selector picks, ascending. Throws InputError when the group is
/// empty or names a physical group the mesh does not have.
std::vector<int> select_grains(const Specimen& spec, const GroupSelector& sel);

} // namespace thermodem::specimen
