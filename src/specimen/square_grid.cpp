#include "specimen/square_grid.hpp"

#include <fmt/format.h>

namespace thermodem::specimen {

Tessellation square_grid(int nx, int ny, double cell_size, const Vec2& origin) {
    Tessellation t;
    t.source = fmt::format("square grid {}x{}", nx, ny);
    for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i)
            t.nodes.push_back(origin + cell_size * Vec2(i, j));
    const auto node = [nx](int i, int j) { return j * (nx + 1) + i; };
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
            t.add_cell({node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)});
    return t;
}

} // namespace thermodem::specimen
