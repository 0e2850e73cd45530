// Specimen generation: square grids, gmsh meshes, .msh import, bonding and grain groups.
#include "common/errors.hpp"
#include "geometry/sphero_polygon.hpp"
#include "specimen/gmsh_mesher.hpp"
#include "specimen/grain_groups.hpp"
#include "specimen/specimen_builder.hpp"
#include "specimen/square_grid.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <numbers>

using namespace thermodem;
using namespace thermodem::specimen;

namespace {
double total_cell_area(const Tessellation& t) {
    double a = 0;
    for (int c = 0; c < t.cell_count(); ++c)
        a += std::abs(geometry::signed_area(t.cell_polygon(c)));
    return a;
}
std::string temp_file(const std::string& name, const std::string& text) {
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    const auto path = std::filesystem::temp_directory_path() / (test + "_" + name);
    std::ofstream(path) << text;
    return path.string();
}
} // namespace

TEST(SquareGrid, BondsEveryInteriorFace) {
    const Specimen s = build_specimen(square_grid(5, 4, 0.01), 0.001);
    EXPECT_EQ(s.grains.size(), 20u);
    EXPECT_EQ(s.bonds.size(), 5u * 3 + 4u * 4); // vertical + horizontal interior faces
    for (const GrainShape& g : s.grains) {
        EXPECT_NEAR(g.characteristic_length, 0.005, 1e-15); // half side (paper Eq. 5)
        EXPECT_NEAR(g.area, 0.008 * 0.008 + 4 * 0.008 * 0.001 + std::numbers::pi * 1e-6, 1e-15);
    }
    // Bonded neighbours' cores are exactly r_i + r_j apart along the shared face.
    const BondSeed& b = s.bonds.front();
    const Vec2 d = s.grains[b.grain_b].centroid - s.grains[b.grain_a].centroid;
    EXPECT_NEAR(d.norm(), 0.01, 1e-15);
}

TEST(GmshMesh, RectangleCoversItsAreaWithBondedTriangles) {
    const Tessellation t = mesh_rectangle(0.1, 0.2, 0.01);
    EXPECT_NEAR(total_cell_area(t), 0.02, 1e-12);
    EXPECT_GT(t.cell_count(), 300);
    EXPECT_LT(t.cell_count(), 700);
    const Specimen s = build_specimen(t, 1e-4);
    // Euler: interior edges = (3 F - boundary edges) / 2 for a triangulation.
    int boundary = 0;
    for (int c = 0; c < t.cell_count(); ++c)
        EXPECT_EQ(t.cell_begin[c + 1] - t.cell_begin[c], 3);
    boundary = 3 * t.cell_count() - 2 * static_cast<int>(s.bonds.size());
    EXPECT_NEAR(boundary * 0.01, 0.6, 0.1); // the perimeter, walked with edges of about h
    // Inradius of each triangle is its characteristic length (paper Eq. 7).
    for (const GrainShape& g : s.grains)
        EXPECT_GT(g.characteristic_length, 1e-3);
}

TEST(GmshMesh, DiscAndSquareWithHole) {
    const Tessellation disc = mesh_disc(0.1, 0.01);
    EXPECT_NEAR(total_cell_area(disc), std::numbers::pi * 0.01, 0.005 * std::numbers::pi * 0.01);
    const Tessellation holed = mesh_square_with_hole(0.3, 0.02, 0.01);
    // The hole is a polygon inscribed in the circle: its area is short of π r² by < 5%.
    const double hole = 0.09 - total_cell_area(holed);
    EXPECT_LT(hole, std::numbers::pi * 4e-4);
    EXPECT_GT(hole, 0.95 * std::numbers::pi * 4e-4);
    for (const Vec2& p : holed.nodes)
        EXPECT_GE(p.norm(), 0.02 * (1 - 1e-9));
}

TEST(MshImport, TrianglesQuadsAndPhysicalGroups) {
    // Two quads and two triangles over [0,3]x[0,1], in gmsh's ASCII format 2.2.
    const std::string path = temp_file("thermodem_test.msh", R"($MeshFormat
2.2 0 8
$EndMeshFormat
$PhysicalNames
2
2 1 "left"
2 2 "right"
$EndPhysicalNames
$Nodes
8
1 0 0 0
2 1 0 0
3 2 0 0
4 3 0 0
5 0 1 0
6 1 1 0
7 2 1 0
8 3 1 0
$EndNodes
$Elements
4
1 3 2 1 1 1 2 6 5
2 3 2 1 1 2 3 7 6
3 2 2 2 2 3 4 8
4 2 2 2 2 3 8 7
$EndElements
)");
    const Tessellation t = read_msh(path);
    ASSERT_EQ(t.cell_count(), 4);
    EXPECT_NEAR(total_cell_area(t), 3.0, 1e-12);
    const Specimen s = build_specimen(t, 0.01);
    EXPECT_EQ(s.bonds.size(), 3u);
    GroupSelector right;
    right.kind = GroupSelector::Kind::physical_group;
    right.name = "r";
    right.physical_group = "right";
    EXPECT_EQ(select_grains(s, right).size(), 2u);
    right.physical_group = "middle";
    EXPECT_THROW(select_grains(s, right), InputError);
}

TEST(MshImport, MissingAndCorruptFilesAreClearErrors) {
    try {
        read_msh("/nonexistent/mesh.msh");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/mesh.msh: mesh file not found"),
                  std::string::npos);
    }
    const std::string bad = temp_file("thermodem_corrupt.msh",
                                      "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0\n");
    EXPECT_THROW(read_msh(bad), InputError);
}

TEST(GrainGroups, BandBoxCircleAnnulus) {
    const Specimen s = build_specimen(square_grid(10, 10, 0.01), 0.0005);
    GroupSelector g;
    g.name = "g";
    g.kind = GroupSelector::Kind::band;
    g.side = Side::bottom;
    g.width = 0.002;
    EXPECT_EQ(select_grains(s, g).size(), 10u);
    g.side = Side::right;
    EXPECT_EQ(select_grains(s, g).size(), 10u);
    g.kind = GroupSelector::Kind::box;
    g.box_min = {0.0, 0.0};
    g.box_max = {0.03, 0.02};
    EXPECT_EQ(select_grains(s, g).size(), 6u);
    g.kind = GroupSelector::Kind::circle;
    g.center = {0.05, 0.05};
    g.outer_radius = 0.008; // the four centroids at distance 0.005√2
    EXPECT_EQ(select_grains(s, g).size(), 4u);
    g.kind = GroupSelector::Kind::annulus;
    g.inner_radius = 0.01;
    g.outer_radius = 0.016; // the eight centroids at distance 0.005√10
    EXPECT_EQ(select_grains(s, g).size(), 8u);
    g.inner_radius = 0.5;
    g.outer_radius = 0.6;
    EXPECT_THROW(select_grains(s, g), InputError);
}
