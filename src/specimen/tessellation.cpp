#include "specimen/tessellation.hpp"

#include "common/errors.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <tuple>

namespace thermodem::specimen {

void Tessellation::add_cell(const std::vector<int>& node_ids, int group) {
    cell_nodes.insert(cell_nodes.end(), node_ids.begin(), node_ids.end());
    cell_begin.push_back(static_cast<int>(cell_nodes.size()));
    cell_group.push_back(group);
}

std::vector<Vec2> Tessellation::cell_polygon(int cell) const {
    std::vector<Vec2> poly;
    for (int k = cell_begin[cell]; k < cell_begin[cell + 1]; ++k)
        poly.push_back(nodes[cell_nodes[k]]);
    return poly;
}

std::vector<SharedEdge> shared_edges(const Tessellation& tess) {
    struct EdgeRef {
        int lo, hi, cell;
    };
    std::vector<EdgeRef> refs;
    refs.reserve(tess.cell_nodes.size());
    for (int c = 0; c < tess.cell_count(); ++c) {
        const int begin = tess.cell_begin[c], end = tess.cell_begin[c + 1];
        for (int k = begin; k < end; ++k) {
            const int a = tess.cell_nodes[k];
            const int b = tess.cell_nodes[k + 1 < end ? k + 1 : begin];
            refs.push_back({std::min(a, b), std::max(a, b), c});
        }
    }
    std::sort(refs.begin(), refs.end(), [](const EdgeRef& x, const EdgeRef& y) {
        return std::tie(x.lo, x.hi, x.cell) < std::tie(y.lo, y.hi, y.cell);
    });
    std::vector<SharedEdge> shared;
    for (std::size_t i = 0; i < refs.size();) {
        std::size_t j = i;
        while (j < refs.size() && refs[j].lo == refs[i].lo && refs[j].hi == refs[i].hi)
            ++j;
        if (j - i > 2)
            throw InputError(fmt::format(
                "{}: edge between nodes {} and {} belongs to {} cells (cells overlap); a "
                "tessellation edge may be shared by at most two cells",
                tess.source, refs[i].lo, refs[i].hi, j - i));
        if (j - i == 2) shared.push_back({refs[i].cell, refs[i + 1].cell, refs[i].lo, refs[i].hi});
        i = j;
    }
    return shared;
}

} // namespace thermodem::specimen
