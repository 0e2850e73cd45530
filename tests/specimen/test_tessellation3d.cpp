// 3D tessellations: Voronoi cells and gmsh meshes fill their solid, are convex and conform to
// their neighbours (every shared face once, identical from both sides), a seed fixes the
// specimen, Lloyd evens the cells, and .msh files are read back or refused with a reason.
#include "common/errors.hpp"
#include "specimen/gmsh_mesher3d.hpp"
#include "specimen/specimen_builder3d.hpp"
#include "specimen/voronoi3d.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <gmsh.h>
#include <gtest/gtest.h>
#include <map>
#include <numbers>
#include <set>
#include <unistd.h>

using namespace thermodem;
using namespace thermodem::specimen;

namespace {

constexpr double kPi = std::numbers::pi;

double total_volume(const Tessellation3D& t) {
    double v = 0.0;
    for (const auto& c : t.cells)
        v += geometry::volume(c);
    return v;
}

std::vector<double> cell_volumes(const Tessellation3D& t) {
    std::vector<double> v;
    for (const auto& c : t.cells)
        v.push_back(geometry::volume(c));
    return v;
}

/// Coefficient of variation (std/mean) of the cell volumes.
double volume_spread(const Tessellation3D& t) {
    const std::vector<double> v = cell_volumes(t);
    double mean = 0.0, var = 0.0;
    for (double x : v)
        mean += x / v.size();
    for (double x : v)
        var += (x - mean) * (x - mean) / v.size();
    return std::sqrt(var) / mean;
}

/// What the conformity checks measured (the worst over all shared faces).
struct Conformity {
    std::size_t shared = 0;
    double gap = 0.0;             ///< polygon gap / cell size
    double normal_sum = 0.0;      ///< |n_a + n_b|
    double normal_rim = 0.0;      ///< |n_a + n_b| √A / d: how far the tilt moves the face's rim
    double area_abs = 0.0;        ///< |A_a − A_b| / d²
    double area_diff_large = 0.0; ///< |A_a − A_b| / A_a on faces over 1e-6 d²
};

/// Every shared face listed once, with the faces of both cells coincident; every face that
/// names a neighbour is one of them (a point face aside); no face is used twice.
Conformity check_conformity(const Tessellation3D& t, double grain_size) {
    const std::vector<SharedFace3D> shared = shared_faces(t);
    Conformity c;
    c.shared = shared.size();
    std::set<std::pair<int, int>> pairs, used_faces;
    for (const SharedFace3D& s : shared) {
        EXPECT_LT(s.cell_a, s.cell_b);
        EXPECT_TRUE(pairs.insert({s.cell_a, s.cell_b}).second) << "pair listed twice";
        EXPECT_TRUE(used_faces.insert({s.cell_a, s.face_a}).second);
        EXPECT_TRUE(used_faces.insert({s.cell_b, s.face_b}).second);
        const auto& a = t.cells[s.cell_a];
        const auto& b = t.cells[s.cell_b];
        const double size = std::max(geometry::bounding_size(a), geometry::bounding_size(b));
        c.gap = std::max(c.gap,
                         polygon_gap(face_polygon(a, s.face_a), face_polygon(b, s.face_b)) / size);
        const Vec3 na = geometry::face_normal(a, s.face_a), nb = geometry::face_normal(b, s.face_b);
        c.normal_sum = std::max(c.normal_sum, (na + nb).norm());
        c.normal_rim = std::max(c.normal_rim, (na + nb).norm() * std::sqrt(s.area) / grain_size);
        const double area_b = geometry::face_area(b, s.face_b);
        c.area_abs = std::max(c.area_abs, std::abs(s.area - area_b) / (grain_size * grain_size));
        if (s.area > 1e-6 * grain_size * grain_size)
            c.area_diff_large = std::max(c.area_diff_large, std::abs(s.area - area_b) / s.area);
        EXPECT_EQ(s.normal, na);
        EXPECT_EQ(s.area, geometry::face_area(a, s.face_a));
        EXPECT_EQ(s.polygon.size(), a.faces[s.face_a].size());
    }
    // The faces of cells that name a neighbour are the shared ones, both sides.
    std::size_t naming = 0;
    for (int i = 0; i < t.cell_count(); ++i)
        for (int n : t.face_neighbor[i])
            naming += n >= 0;
    EXPECT_EQ(naming, 2 * shared.size());
    return c;
}

/// The two cells' copies of a face agree to rounding. Each Voronoi cell's vertices are
/// computed on its own (gmsh's cells share nodes: agreement to 4e-16), so a tiny face's normal
/// and area are only as good as its vertices over its size. Measured worst over the Voronoi
/// tests: vertices 5.6e-13 of the cell size apart, normals opposite to 6.6e-11 (the rim tilted
/// by 5.8e-15 d), areas equal to 1.2e-11 on faces over 1e-6 d² and to 4.7e-15 d² on all
/// (1.7e-10 relative on a face of 4e-10 d²).
void expect_conforming(const Conformity& c) {
    EXPECT_LT(c.gap, 1e-11);
    EXPECT_LT(c.normal_sum, 1e-9);
    EXPECT_LT(c.normal_rim, 1e-13);
    EXPECT_LT(c.area_diff_large, 1e-10);
    EXPECT_LT(c.area_abs, 1e-13);
}

/// Every cell convex (the geometry's check) and erodible by r.
void expect_convex_and_erodible(const Tessellation3D& t, double r) {
    for (int i = 0; i < t.cell_count(); ++i) {
        EXPECT_NO_THROW(geometry::checked_convex_polyhedron(t.cells[i], "cell"));
        EXPECT_NO_THROW(geometry::erode(t.cells[i], r, "cell")) << "cell " << i;
    }
}

/// Faces with the given neighbour code.
std::vector<std::pair<int, int>> faces_with(const Tessellation3D& t, int code) {
    std::vector<std::pair<int, int>> faces;
    for (int i = 0; i < t.cell_count(); ++i)
        for (std::size_t f = 0; f < t.face_neighbor[i].size(); ++f)
            if (t.face_neighbor[i][f] == code) faces.push_back({i, static_cast<int>(f)});
    return faces;
}

/// The largest distance of an outer face's vertices from the nearest wall of the domain.
double outer_faces_off_walls(const Tessellation3D& t, const Domain3D& d) {
    double worst = 0.0;
    for (const auto& [c, f] : faces_with(t, kOuterBoundary))
        for (int v : t.cells[c].faces[f]) {
            double nearest = 1e300;
            for (const geometry::HalfSpace& h : d.planes)
                nearest =
                    std::min(nearest, std::abs(h.offset - h.normal.dot(t.cells[c].vertices[v])));
            worst = std::max(worst, nearest);
        }
    return worst;
}

double axis_distance(const Vec3& p) {
    return std::hypot(p.x(), p.y());
}

/// The borehole's wall as the cells make it.
struct HoleWall {
    double min_rho = 1e300;    ///< smallest distance of any cell vertex from the axis
    double max_rho = 0.0;      ///< largest distance of a hole face's vertex from the axis
    double tangent_area = 0.0; ///< area of the hole faces on planes tangent to the borehole
    double area = 0.0;         ///< area of all hole faces
    std::size_t faces = 0;
};

HoleWall hole_wall(const Tessellation3D& t, double a) {
    HoleWall w;
    for (const auto& c : t.cells)
        for (const Vec3& v : c.vertices)
            w.min_rho = std::min(w.min_rho, axis_distance(v));
    for (const auto& [c, f] : faces_with(t, kHoleBoundary)) {
        const auto& p = t.cells[c];
        ++w.faces;
        const Vec3 n = geometry::face_normal(p, f); // points into the hole
        const Vec3 x = geometry::face_centroid(p, f);
        const double area = geometry::face_area(p, f);
        w.area += area;
        if (std::abs(-n.dot(x) - a) < 1e-9 * a && std::abs(n.z()) < 1e-9) w.tangent_area += area;
        for (int v : p.faces[f])
            w.max_rho = std::max(w.max_rho, axis_distance(p.vertices[v]));
    }
    return w;
}

/// A fresh folder for this test's files.
std::filesystem::path temp_folder() {
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    const auto dir = std::filesystem::temp_directory_path() /
                     ("thermodem_3d_" + test + "_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    return dir;
}

std::string write_text(const std::filesystem::path& dir, const std::string& name,
                       const std::string& text) {
    const auto path = dir / name;
    std::ofstream(path) << text;
    return path.string();
}

std::string error_of(const std::string& path) {
    try {
        read_msh3d(path);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

/// The longest edge of the faces with the given neighbour code.
double longest_edge(const Tessellation3D& t, int code) {
    double h = 0.0;
    for (const auto& [c, f] : faces_with(t, code)) {
        const auto& face = t.cells[c].faces[f];
        for (std::size_t i = 0; i < face.size(); ++i)
            h = std::max(
                h, (t.cells[c].vertices[face[i]] - t.cells[c].vertices[face[(i + 1) % face.size()]])
                       .norm());
    }
    return h;
}

} // namespace

// --- shared faces -----------------------------------------------------------------------------

namespace {

geometry::ConvexPolyhedron cube(const Vec3& lo, double side) {
    return geometry::intersect_half_spaces({}, lo, lo + Vec3::Constant(side), "cube");
}

/// The face of p whose outward normal is n.
int face_along(const geometry::ConvexPolyhedron& p, const Vec3& n) {
    for (std::size_t f = 0; f < p.faces.size(); ++f)
        if ((geometry::face_normal(p, f) - n).norm() < 1e-12) return static_cast<int>(f);
    return -1;
}

/// Two unit cubes side by side along x (the second moved by `shift`), face-linked.
Tessellation3D two_cubes(const Vec3& shift) {
    Tessellation3D t;
    t.source = "two cubes";
    t.add_cell(cube(Vec3::Zero(), 1.0));
    t.add_cell(cube(Vec3(1, 0, 0) + shift, 1.0));
    t.face_neighbor[0][face_along(t.cells[0], Vec3::UnitX())] = 1;
    t.face_neighbor[1][face_along(t.cells[1], -Vec3::UnitX())] = 0;
    return t;
}

std::string shared_faces_error(const Tessellation3D& t) {
    try {
        shared_faces(t);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST(SharedFaces3D, OneFaceFromTheLowerCellAndMismatchesRefused) {
    const std::vector<SharedFace3D> s = shared_faces(two_cubes(Vec3::Zero()));
    ASSERT_EQ(s.size(), 1u);
    EXPECT_EQ(s[0].cell_a, 0);
    EXPECT_EQ(s[0].cell_b, 1);
    EXPECT_EQ(s[0].normal, Vec3::UnitX());
    EXPECT_NEAR(s[0].area, 1.0, 1e-15);
    EXPECT_NEAR((s[0].centroid - Vec3(1, 0.5, 0.5)).norm(), 0.0, 1e-15);
    ASSERT_EQ(s[0].polygon.size(), 4u);
    for (const Vec3& v : s[0].polygon)
        EXPECT_EQ(v.x(), 1.0);
    // Counter-clockwise seen from cell a's outside (+x).
    EXPECT_GT((s[0].polygon[1] - s[0].polygon[0]).cross(s[0].polygon[2] - s[0].polygon[1]).x(),
              0.0);
    // A neighbour moved off the face, a one-sided neighbour, two faces toward one cell.
    EXPECT_NE(shared_faces_error(two_cubes(Vec3(0, 0.5, 0))).find("differs"), std::string::npos);
    // The tolerance, 1e-6 of the cells' size (√3 here): 1e-5 off refused, 3e-7 (voro++'s
    // rounding of a nearly degenerate vertex in a 10^6-cell cylinder, relative) accepted.
    EXPECT_NE(shared_faces_error(two_cubes(Vec3(0, 1e-5, 0))).find("differs"), std::string::npos);
    EXPECT_EQ(shared_faces_error(two_cubes(Vec3(0, 3e-7, 0))), "");
    Tessellation3D one_sided = two_cubes(Vec3::Zero());
    one_sided.face_neighbor[1].assign(6, kOuterBoundary);
    EXPECT_NE(shared_faces_error(one_sided).find("non-conforming"), std::string::npos);
    Tessellation3D twice = two_cubes(Vec3::Zero());
    twice.face_neighbor[0][face_along(twice.cells[0], Vec3::UnitY())] = 1;
    EXPECT_NE(shared_faces_error(twice).find("more than one face"), std::string::npos);
}

TEST(SharedFaces3D, PolygonGapIsTheFarthestVertexBothWays) {
    const std::vector<Vec3> square{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    EXPECT_EQ(polygon_gap(square, {square.rbegin(), square.rend()}), 0.0); // any vertex order
    std::vector<Vec3> moved = square;
    moved[2].z() = 0.25; // one vertex 0.25 off its counterpart
    EXPECT_EQ(polygon_gap(square, moved), 0.25);
    EXPECT_EQ(polygon_gap(moved, square), 0.25);
    // A missing vertex counts from the side that has it: (0, 1, 0) is 1 from the triangle.
    const std::vector<Vec3> triangle{square[0], square[1], square[2]};
    EXPECT_EQ(polygon_gap(square, triangle), 1.0);
    EXPECT_EQ(polygon_gap(triangle, square), 1.0);
}

// --- Voronoi ----------------------------------------------------------------------------------

TEST(Voronoi3D, BoxCellsTileTheBoxAndConform) {
    const double d = 0.005;
    const Tessellation3D t = voronoi_tessellation3d(box_domain(0.05, 0.04, 0.03), {d, 0.0, 2, 7});
    // N = round(V / (π d³/6)) = 917 cells whose volumes sum to the box's (measured: 5879 shared
    // faces, 12.8 per cell, the boundary cells having fewer neighbours).
    EXPECT_EQ(t.cell_count(), std::lround(0.05 * 0.04 * 0.03 / (kPi * d * d * d / 6)));
    EXPECT_NEAR(total_volume(t) / (0.05 * 0.04 * 0.03), 1.0, 1e-10);
    const Conformity c = check_conformity(t, d);
    expect_conforming(c);
    EXPECT_LT(outer_faces_off_walls(t, box_domain(0.05, 0.04, 0.03)), 1e-15);
    expect_convex_and_erodible(t, 0.02 * d);
}

TEST(Voronoi3D, CylinderIsThePrismOfItsFacets) {
    const double R = 0.025, H = 0.1, d = 0.006, segment = 0.002;
    const Domain3D dom = cylinder_domain(R, H, segment);
    const Tessellation3D t = voronoi_tessellation3d(dom, {d, 0.0, 2, 3});
    const int n = static_cast<int>(std::ceil(2 * kPi * R / segment)); // 79 facets
    const double prism = 0.5 * n * R * R * std::sin(2 * kPi / n) * H;
    EXPECT_NEAR(total_volume(t) / prism, 1.0, 1e-10);
    // The inscribed prism is below π R² H by 1 − sin x / x ≤ x²/6, x = 2π/n (0.10539% and
    // 0.10543%).
    const double deficit = 1.0 - total_volume(t) / (kPi * R * R * H);
    const double x = 2 * kPi / n;
    EXPECT_GT(deficit, 0.0);
    EXPECT_LE(deficit, x * x / 6);
    const Conformity c = check_conformity(t, d);
    expect_conforming(c);
    EXPECT_LT(outer_faces_off_walls(t, dom), 1e-15);
    expect_convex_and_erodible(t, 0.02 * d);
}

TEST(Voronoi3D, BrazilianDisc) {
    const double R = 0.025, th = 0.01, d = 0.004;
    const Domain3D dom = disc_domain(R, th, 0.002);
    const Tessellation3D t = voronoi_tessellation3d(dom, {d, 0.0, 2, 5});
    EXPECT_NEAR(total_volume(t) / dom.volume, 1.0, 1e-10);
    expect_conforming(check_conformity(t, d));
    expect_convex_and_erodible(t, 0.02 * d);
}

TEST(Voronoi3D, BoreholeInABoxIsRoundAndConforms) {
    const double a = 0.006, d = 0.004, H = 0.03;
    const Domain3D dom = box_with_borehole_domain(0.06, 0.06, H, a);
    const Tessellation3D t = voronoi_tessellation3d(dom, {d, 0.0, 2, 11});
    const HoleWall w = hole_wall(t, a);
    // No cell enters the hole; most of its wall lies on planes tangent to it (the bisectors of
    // a seed and its mirror), the rest close outside it (measured: 87% of the wall's area,
    // vertices at most 0.15 d outside; over 20 seeds at a = 1.5 d: at least 81%, 0.33 d).
    EXPECT_GE(w.min_rho, a * (1 - 1e-12));
    EXPECT_GT(w.tangent_area / w.area, 0.75);
    EXPECT_LT(w.max_rho - a, 0.4 * d);
    // So the solid is the box minus a polyhedron between the cylinders of radius a and max_rho.
    const double v = total_volume(t);
    const double box = 0.06 * 0.06 * H;
    EXPECT_LE(v, box - kPi * a * a * H);
    EXPECT_GE(v, box - kPi * w.max_rho * w.max_rho * H);
    EXPECT_LT(outer_faces_off_walls(t, dom), 1e-15);
    expect_conforming(check_conformity(t, d));
    expect_convex_and_erodible(t, 0.02 * d);
}

TEST(Voronoi3D, BoreholeInACylinder) {
    const double R = 0.025, H = 0.05, a = 0.005, d = 0.004;
    const Domain3D dom = cylinder_with_borehole_domain(R, H, a, 0.002);
    const Tessellation3D t = voronoi_tessellation3d(dom, {d, 0.0, 3, 2});
    const HoleWall w = hole_wall(t, a);
    // Measured: 85% of the wall's area tangent, vertices at most 0.18 d outside.
    EXPECT_GE(w.min_rho, a * (1 - 1e-12));
    EXPECT_GT(w.tangent_area / w.area, 0.7);
    EXPECT_LT(w.max_rho - a, 0.4 * d);
    EXPECT_LT(outer_faces_off_walls(t, dom), 1e-15);
    expect_conforming(check_conformity(t, d));
    expect_convex_and_erodible(t, 0.02 * d);
}

TEST(Voronoi3D, SeedFixesTheCells) {
    const Domain3D dom = box_domain(0.02, 0.02, 0.02);
    const Tessellation3D a = voronoi_tessellation3d(dom, {0.004, 0.2, 1, 42});
    const Tessellation3D b = voronoi_tessellation3d(dom, {0.004, 0.2, 1, 42});
    const Tessellation3D c = voronoi_tessellation3d(dom, {0.004, 0.2, 1, 43});
    ASSERT_EQ(a.cell_count(), b.cell_count());
    for (int i = 0; i < a.cell_count(); ++i) {
        EXPECT_EQ(a.cells[i].vertices, b.cells[i].vertices);
        EXPECT_EQ(a.cells[i].faces, b.cells[i].faces);
        EXPECT_EQ(a.face_neighbor[i], b.face_neighbor[i]);
    }
    ASSERT_EQ(a.cell_count(), c.cell_count());
    EXPECT_NE(a.cells[0].vertices, c.cells[0].vertices);
}

// build_specimen3 numbers the grains along the Z-order curve of the cells' centres, whatever
// the tessellation: consecutive grains are neighbours or near, where the order in which the
// Voronoi seeds were placed (random in space) would put them 0.66 L ≈ 6.6 d apart (the mean
// distance of two random points of a cube of side L). Measured: 1910 Voronoi cells 1.20 d
// apart on average (d their grain size; 6.4 d in the tessellation's order), gmsh tetrahedra of
// a box 0.92 h (h the element size; 5.7 h in gmsh's order); the bonds are the same shared
// faces, between the renumbered grains, sorted by them.
double mean_step_between_cells(const Tessellation3D& t) {
    const auto centre = [&](int i) {
        Vec3 c = Vec3::Zero();
        for (const Vec3& v : t.cells[i].vertices)
            c += v;
        return Vec3(c / static_cast<double>(t.cells[i].vertices.size()));
    };
    double total = 0.0;
    for (int i = 1; i < t.cell_count(); ++i)
        total += (centre(i) - centre(i - 1)).norm();
    return total / (t.cell_count() - 1);
}

double mean_step_between_grains(const Specimen3& spec) {
    double total = 0.0;
    for (std::size_t i = 1; i < spec.grains.size(); ++i)
        total += (spec.grains[i].centroid - spec.grains[i - 1].centroid).norm();
    return total / static_cast<double>(spec.grains.size() - 1);
}

void expect_bonds_between_touching_grains(const Tessellation3D& t, const Specimen3& spec) {
    EXPECT_EQ(spec.bonds.size(), shared_faces(t).size());
    for (std::size_t k = 0; k < spec.bonds.size(); ++k) {
        const BondSeed3& b = spec.bonds[k];
        Vec3 centre = Vec3::Zero();
        for (const Vec3& v : b.polygon)
            centre += v / static_cast<double>(b.polygon.size());
        // the face lies between its two grains: a's centroid behind it, b's in front
        EXPECT_LT((spec.grains[b.grain_a].centroid - centre).dot(b.normal), 0.0) << k;
        EXPECT_GT((spec.grains[b.grain_b].centroid - centre).dot(b.normal), 0.0) << k;
        if (k > 0) {
            EXPECT_LE(std::minmax(spec.bonds[k - 1].grain_a, spec.bonds[k - 1].grain_b),
                      std::minmax(b.grain_a, b.grain_b));
        }
    }
}

TEST(Specimen3, GrainsAreNumberedAlongTheZCurveOfAnyTessellation) {
    const double d = 0.004, side = 0.04;
    const Tessellation3D voronoi =
        voronoi_tessellation3d(box_domain(side, side, side), {d, 0.0, 1, 5});
    ASSERT_GT(voronoi.cell_count(), 1500);
    const Specimen3 cells = build_specimen3(voronoi, 0.02 * d);
    EXPECT_GT(mean_step_between_cells(voronoi), 3 * d) << "the tessellation's own order";
    EXPECT_LT(mean_step_between_grains(cells), 1.6 * d);
    expect_bonds_between_touching_grains(voronoi, cells);

    const double h = 0.004;
    const Tessellation3D tetrahedra = mesh_box3d(0.04, 0.04, 0.02, h);
    ASSERT_GT(tetrahedra.cell_count(), 1000);
    const Specimen3 tets = build_specimen3(tetrahedra, 0.02 * h);
    EXPECT_GT(mean_step_between_cells(tetrahedra), 3 * h) << "the mesh's own order";
    EXPECT_LT(mean_step_between_grains(tets), 1.6 * h);
    expect_bonds_between_touching_grains(tetrahedra, tets);
}

TEST(Voronoi3D, LloydEvensTheCells) {
    const Domain3D dom = box_domain(0.04, 0.04, 0.04);
    const double raw = volume_spread(voronoi_tessellation3d(dom, {0.004, 0.0, 0, 9}));
    const double relaxed = volume_spread(voronoi_tessellation3d(dom, {0.004, 0.0, 5, 9}));
    EXPECT_LT(relaxed, 0.7 * raw); // measured: 0.256 → 0.124
}

TEST(Voronoi3D, MeanGrainSizeIsTheTarget) {
    const double d = 0.004;
    const Tessellation3D t =
        voronoi_tessellation3d(cylinder_domain(0.025, 0.05, 0.001), {d, 0.0, 3, 1});
    const GrainSizeStatistics g = grain_size_statistics3d(cell_volumes(t));
    // The mean equivalent diameter is a little below the diameter of the mean volume (Jensen)
    // and the prism is 0.03% short of the cylinder: measured −0.23%.
    EXPECT_NEAR(g.mean / d, 1.0, 0.01);
}

TEST(Voronoi3D, RefusesWhatDoesNotFit) {
    EXPECT_THROW(voronoi_tessellation3d(box_domain(0.01, 0.01, 0.01), {0.01, 0.0, 0, 1}),
                 InputError);
    EXPECT_THROW(voronoi_tessellation3d(box_domain(0.01, 0.01, 0.01), {0.0, 0.0, 0, 1}),
                 InputError);
    EXPECT_THROW(box_with_borehole_domain(0.02, 0.02, 0.02, 0.01), InputError);
    EXPECT_THROW(cylinder_domain(0.01, -1.0, 0.001), InputError);
    // A borehole thinner than the grains: too few seeds near it have mirrors.
    try {
        voronoi_tessellation3d(box_with_borehole_domain(0.04, 0.04, 0.02, 0.003),
                               {0.004, 0.0, 0, 1});
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("at least the grain size"), std::string::npos)
            << e.what();
    }
}

// --- gmsh meshes ------------------------------------------------------------------------------

TEST(GmshMesh3D, BoxTetrahedraFillTheBoxAndConform) {
    const Tessellation3D t = mesh_box3d(0.03, 0.02, 0.01, 0.004);
    EXPECT_NEAR(total_volume(t) / (0.03 * 0.02 * 0.01), 1.0, 1e-10);
    const Conformity c = check_conformity(t, 0.004);
    expect_conforming(c);
    // 4 faces per tetrahedron: each interior face twice, the rest on the box's sides.
    const std::size_t outer = faces_with(t, kOuterBoundary).size();
    EXPECT_EQ(4 * static_cast<std::size_t>(t.cell_count()), 2 * c.shared + outer);
    EXPECT_LT(outer_faces_off_walls(t, box_domain(0.03, 0.02, 0.01)), 1e-15);
}

TEST(GmshMesh3D, CylinderIsInscribed) {
    const double R = 0.01, H = 0.02, h = 0.003;
    const Tessellation3D t = mesh_cylinder3d(R, H, h);
    // Nodes on the circle: the mesh is inside the cylinder, short of it by at most the lateral
    // area × the sagitta of its longest surface edge, h²/(8R): a fraction (h/R)²/4 (measured:
    // 1.08% against 5.7%).
    const double hmax = longest_edge(t, kOuterBoundary);
    const double deficit = 1.0 - total_volume(t) / (kPi * R * R * H);
    EXPECT_GT(deficit, 0.0);
    EXPECT_LT(deficit, hmax * hmax / (4 * R * R));
    expect_conforming(check_conformity(t, h));
}

TEST(GmshMesh3D, DiscAndBoreholes) {
    const Tessellation3D disc = mesh_disc3d(0.01, 0.004, 0.002);
    EXPECT_NEAR(total_volume(disc) / (kPi * 1e-4 * 0.004), 1.0, 0.01);
    expect_conforming(check_conformity(disc, 0.002));

    const double a = 0.003, H = 0.01, h = 0.002;
    const Tessellation3D box = mesh_box_with_borehole3d(0.02, 0.02, H, a, h);
    // The hole's mesh is inscribed in it: the solid is a little larger than the CAD solid.
    const double excess = total_volume(box) - (0.02 * 0.02 * H - kPi * a * a * H);
    const double hmax = longest_edge(box, kOuterBoundary);
    EXPECT_GT(excess, 0.0);
    EXPECT_LT(excess, 2 * kPi * a * H * hmax * hmax / (8 * a));
    expect_conforming(check_conformity(box, h));
    for (const auto& c : box.cells)
        for (const Vec3& v : c.vertices)
            EXPECT_GE(axis_distance(v), a * (1 - 1e-9));

    const Tessellation3D cyl = mesh_cylinder_with_borehole3d(0.01, H, a, h);
    EXPECT_NEAR(total_volume(cyl) / (kPi * (1e-4 - a * a) * H), 1.0, 0.02);
    expect_conforming(check_conformity(cyl, h));
}

// --- .msh import ------------------------------------------------------------------------------

TEST(ReadMsh3D, RoundTripKeepsCellsAndPhysicalVolumes) {
    const auto dir = temp_folder();
    const std::string tets = (dir / "two_volumes.msh").string();
    const std::string hexes = (dir / "hexes.msh").string();
    gmsh::initialize(0, nullptr, false);
    gmsh::option::setNumber("General.Terminal", 0);
    // Two boxes side by side, glued (fragment), each a physical volume.
    gmsh::model::add("two");
    gmsh::model::occ::addBox(0, 0, 0, 0.01, 0.01, 0.01, 1);
    gmsh::model::occ::addBox(0.01, 0, 0, 0.01, 0.01, 0.01, 2);
    gmsh::vectorpair out;
    std::vector<gmsh::vectorpair> map;
    gmsh::model::occ::fragment({{3, 1}}, {{3, 2}}, out, map);
    gmsh::model::occ::synchronize();
    gmsh::model::setPhysicalName(3, gmsh::model::addPhysicalGroup(3, {1}), "granite");
    gmsh::model::setPhysicalName(3, gmsh::model::addPhysicalGroup(3, {2}), "quartz");
    gmsh::option::setNumber("Mesh.MeshSizeMax", 0.004);
    gmsh::model::mesh::generate(3);
    gmsh::write(tets);
    // A transfinite box recombined into hexahedra.
    gmsh::model::add("hex");
    gmsh::model::occ::addBox(0, 0, 0, 0.03, 0.02, 0.02);
    gmsh::model::occ::synchronize();
    gmsh::option::setNumber("Mesh.MeshSizeMax", 0.01);
    gmsh::model::mesh::setTransfiniteAutomatic();
    gmsh::option::setNumber("Mesh.RecombineAll", 1);
    gmsh::model::mesh::generate(3);
    gmsh::write(hexes);
    gmsh::finalize();

    const Tessellation3D t = read_msh3d(tets);
    EXPECT_EQ(t.groups, (std::vector<std::string>{"granite", "quartz"}));
    EXPECT_NEAR(total_volume(t), 2e-6, 1e-16);
    double in_quartz = 0.0;
    for (int c = 0; c < t.cell_count(); ++c) {
        ASSERT_GE(t.cell_group[c], 0);
        if (t.cell_group[c] == 1) in_quartz += geometry::volume(t.cells[c]);
    }
    EXPECT_NEAR(in_quartz, 1e-6, 1e-16);
    const Conformity c = check_conformity(t, 0.004); // across the two volumes too
    expect_conforming(c);
    EXPECT_EQ(4 * static_cast<std::size_t>(t.cell_count()),
              2 * c.shared + faces_with(t, kOuterBoundary).size());

    const Tessellation3D h = read_msh3d(hexes);
    EXPECT_NEAR(total_volume(h), 0.03 * 0.02 * 0.02, 1e-16);
    for (const auto& cell : h.cells)
        EXPECT_EQ(cell.faces.size(), 6u);
    expect_conforming(check_conformity(h, 0.01));
    std::filesystem::remove_all(dir);
}

namespace {

/// A .msh file in format 2.2 with the given nodes (tag x y z) and one element line per entry.
std::string msh22(const std::vector<std::string>& nodes, const std::vector<std::string>& elements) {
    std::string s =
        "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n" + std::to_string(nodes.size()) + "\n";
    for (const auto& n : nodes)
        s += n + "\n";
    s += "$EndNodes\n$Elements\n" + std::to_string(elements.size()) + "\n";
    for (const auto& e : elements)
        s += e + "\n";
    return s + "$EndElements\n";
}

const std::vector<std::string> kUnitCube{"1 0 0 0", "2 1 0 0", "3 1 1 0", "4 0 1 0",
                                         "5 0 0 1", "6 1 0 1", "7 1 1 1", "8 0 1 1"};

} // namespace

TEST(ReadMsh3D, RefusesBadFilesWithAReason) {
    const auto dir = temp_folder();
    const auto expect_error = [&](const std::string& name, const std::string& text,
                                  const std::string& part) {
        const std::string message = error_of(write_text(dir, name, text));
        EXPECT_NE(message.find(part), std::string::npos) << name << ": " << message;
        EXPECT_NE(message.find(name), std::string::npos) << message;
    };
    EXPECT_NE(error_of("/nonexistent/mesh.msh").find("/nonexistent/mesh.msh: mesh file not found"),
              std::string::npos);
    // A valid tetrahedron and a hexahedron first, so the files below fail for one reason only.
    EXPECT_NO_THROW(
        read_msh3d(write_text(dir, "good.msh", msh22(kUnitCube, {"1 4 2 1 1 1 2 4 5"}))));
    EXPECT_NO_THROW(
        read_msh3d(write_text(dir, "hex.msh", msh22(kUnitCube, {"1 5 2 1 1 1 2 3 4 5 6 7 8"}))));
    expect_error("surface.msh", msh22(kUnitCube, {"1 2 2 1 1 1 2 3"}), "no 3D elements");
    expect_error("inverted.msh", msh22(kUnitCube, {"1 4 2 1 1 1 4 2 5"}), "inverted");
    expect_error("flat.msh", msh22(kUnitCube, {"1 4 2 1 1 1 2 3 4"}), "degenerate");
    std::vector<std::string> warped = kUnitCube;
    warped[6] = "7 1 1 1.2"; // the top face's corner lifted
    expect_error("warped.msh", msh22(warped, {"1 5 2 1 1 1 2 3 4 5 6 7 8"}), "not planar");
    expect_error("tangled.msh", msh22(kUnitCube, {"1 5 2 1 1 1 2 3 4 5 6 8 7"}), "hexahedron");
    // Three tetrahedra on one triangle: two on one side overlap.
    const std::vector<std::string> nodes{"1 0 0 0", "2 1 0 0",  "3 0 1 0",
                                         "4 0 0 1", "5 0 0 -1", "6 0.2 0.2 1"};
    expect_error("overlap.msh",
                 msh22(nodes, {"1 4 2 1 1 1 2 3 4", "2 4 2 1 1 1 3 2 5", "3 4 2 1 1 1 2 3 6"}),
                 "belongs to 3 cells");
    expect_error("garbage.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\nx\n$EndNodes\n",
                 "gmsh cannot read this mesh file");
    std::filesystem::remove_all(dir);
}

TEST(ReadMsh3D, RefusesHigherOrderElements) {
    const auto dir = temp_folder();
    const std::string path = (dir / "second_order.msh").string();
    gmsh::initialize(0, nullptr, false);
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::model::add("p2");
    gmsh::model::occ::addBox(0, 0, 0, 1, 1, 1);
    gmsh::model::occ::synchronize();
    gmsh::model::mesh::generate(3);
    gmsh::model::mesh::setOrder(2);
    gmsh::write(path);
    gmsh::finalize();
    const std::string message = error_of(path);
    EXPECT_NE(message.find("not supported"), std::string::npos) << message;
    EXPECT_NE(message.find("first order"), std::string::npos) << message;
    std::filesystem::remove_all(dir);
}
