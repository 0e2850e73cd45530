#include "specimen/square_grid.hpp"

#include "common/errors.hpp"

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

Tessellation3D cubic_grid(int nx, int ny, int nz, double cell_size, const Vec3& origin) {
    if (nx < 1 || ny < 1 || nz < 1 || !(cell_size > 0.0))
        throw InputError(fmt::format("cubic grid {}x{}x{} of side {}: counts must be >= 1 and "
                                     "the side > 0",
                                     nx, ny, nz, cell_size));
    Tessellation3D t;
    t.source = fmt::format("cubic grid {}x{}x{}", nx, ny, nz);
    const auto node = [&](int i, int j, int k) { return i + (nx + 1) * (j + (ny + 1) * k); };
    // The unit cube's corners (bit 0: x, bit 1: y, bit 2: z) and its faces, counter-clockwise
    // seen from outside: −x, +x, −y, +y, −z, +z.
    static const std::vector<std::vector<int>> faces = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                                        {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    std::vector<std::vector<int>> cell_nodes;
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                geometry::ConvexPolyhedron cube;
                std::vector<int> nodes;
                for (int c = 0; c < 8; ++c) {
                    const int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
                    cube.vertices.push_back(origin + cell_size * Vec3(i + di, j + dj, k + dk));
                    nodes.push_back(node(i + di, j + dj, k + dk));
                }
                cube.faces = faces;
                cube.face_plane.assign(6, -1);
                t.add_cell(std::move(cube));
                cell_nodes.push_back(std::move(nodes));
            }
    link_faces_by_nodes(t, cell_nodes);
    return t;
}

} // namespace thermodem::specimen
