#include "specimen/grain_groups.hpp"

#include "common/errors.hpp"

#include "common/strings.hpp"
#include <algorithm>
#include <fmt/format.h>

namespace thermodem::specimen {

namespace {

/// Lowest / highest extent of a grain along axis (core vertices ± r).
double grain_min(const GrainShape& g, int axis) {
    double lo = 1e300;
    for (const Vec2& v : g.core)
        lo = std::min(lo, g.centroid[axis] + v[axis]);
    return lo - g.sweep_radius;
}
double grain_max(const GrainShape& g, int axis) {
    double hi = -1e300;
    for (const Vec2& v : g.core)
        hi = std::max(hi, g.centroid[axis] + v[axis]);
    return hi + g.sweep_radius;
}

bool in_band(const Specimen& spec, const GrainShape& g, Side side, double width) {
    switch (side) {
    case Side::bottom:
        return grain_min(g, 1) <= spec.lower.y() + width;
    case Side::top:
        return grain_max(g, 1) >= spec.upper.y() - width;
    case Side::left:
        return grain_min(g, 0) <= spec.lower.x() + width;
    case Side::right:
        return grain_max(g, 0) >= spec.upper.x() - width;
    }
    return false;
}

} // namespace

std::vector<int> select_grains(const Specimen& spec, const GroupSelector& sel) {
    using Kind = GroupSelector::Kind;
    int group_index = -1;
    if (sel.kind == Kind::physical_group) {
        const auto it =
            std::find(spec.physical_groups.begin(), spec.physical_groups.end(), sel.physical_group);
        if (it == spec.physical_groups.end())
            throw InputError(fmt::format(
                "group '{}': physical group '{}' is not in the mesh; the mesh has {}", sel.name,
                sel.physical_group,
                spec.physical_groups.empty() ? "none" : join(spec.physical_groups, ", ")));
        group_index = static_cast<int>(it - spec.physical_groups.begin());
    }
    std::vector<int> picked;
    for (int i = 0; i < static_cast<int>(spec.grains.size()); ++i) {
        const GrainShape& g = spec.grains[i];
        const double dist = (g.centroid - sel.center).norm();
        bool take = false;
        switch (sel.kind) {
        case Kind::all:
            take = true;
            break;
        case Kind::box:
            take = (g.centroid.array() >= sel.box_min.array()).all() &&
                   (g.centroid.array() <= sel.box_max.array()).all();
            break;
        case Kind::band:
            take = in_band(spec, g, sel.side, sel.width);
            break;
        case Kind::circle:
            take = dist <= sel.outer_radius;
            break;
        case Kind::annulus:
            take = dist >= sel.inner_radius && dist <= sel.outer_radius;
            break;
        case Kind::physical_group:
            take = g.physical_group == group_index;
            break;
        }
        if (take) picked.push_back(i);
    }
    if (picked.empty())
        throw InputError(fmt::format("group '{}': selects no grain; check its region against the "
                                     "specimen's extent [{:g}, {:g}] x [{:g}, {:g}] m",
                                     sel.name, spec.lower.x(), spec.upper.x(), spec.lower.y(),
                                     spec.upper.y()));
    return picked;
}

} // namespace thermodem::specimen
