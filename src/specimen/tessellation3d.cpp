#include "specimen/tessellation3d.hpp"

#include "common/errors.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <fmt/format.h>
#include <tuple>

namespace thermodem::specimen {

namespace {

/// The faces of cell c whose neighbour is `other`.
std::vector<int> faces_toward(const Tessellation3D& t, int c, int other) {
    std::vector<int> found;
    const std::vector<int>& nb = t.face_neighbor[c];
    for (std::size_t f = 0; f < nb.size(); ++f)
        if (nb[f] == other) found.push_back(static_cast<int>(f));
    return found;
}

/// Largest distance from a point of `from` to the nearest point of `to`.
double one_sided_distance(const std::vector<Vec3>& from, const std::vector<Vec3>& to) {
    double worst = 0.0;
    for (const Vec3& p : from) {
        double nearest = 1e300;
        for (const Vec3& q : to)
            nearest = std::min(nearest, (p - q).norm());
        worst = std::max(worst, nearest);
    }
    return worst;
}

/// A face of no extent: all its vertices within `tolerance` of their mean (the face of a
/// Voronoi vertex that voro++ split into a tiny face in one cell and kept whole in the other).
bool is_point_face(const std::vector<Vec3>& poly, double tolerance) {
    Vec3 mean = Vec3::Zero();
    for (const Vec3& p : poly)
        mean += p;
    mean /= static_cast<double>(poly.size());
    return one_sided_distance(poly, {mean}) <= tolerance;
}

/// How far the shared face of two cells may differ between them: 1e-6 of the larger cell's
/// size. voro++ computes each cell alone, and a vertex of nearly cospherical seeds comes out
/// a little differently in each, the worse the more cells (measured: 4.8e-11 m, 3e-8 of the
/// cells' size, once in a 10^5-cell cylinder; 1.39e-10 m, 1.9e-7, in a 10^6-cell one);
/// conforming meshes share their nodes and match exactly. A bond made from either face is the
/// same to 1e-6 of a grain, far below any strain a bond law resolves.
double pair_tolerance(const Tessellation3D& t, int a, int b) {
    return 1e-6 *
           std::max(geometry::bounding_size(t.cells[a]), geometry::bounding_size(t.cells[b]));
}

/// The face of b toward a (−1 when b has none: allowed only for a point face of a).
int matching_face(const Tessellation3D& t, int a, int fa, int b) {
    const std::vector<int> back = faces_toward(t, b, a);
    if (back.size() > 1 || faces_toward(t, a, b).size() > 1)
        throw InputError(fmt::format("{}: cells {} and {} share more than one face (cells of a "
                                     "tessellation meet in one planar face at most)",
                                     t.source, a, b));
    if (!back.empty()) return back.front();
    if (is_point_face(face_polygon(t.cells[a], fa), pair_tolerance(t, a, b))) return -1;
    throw InputError(fmt::format("{}: face {} of cell {} lies against cell {}, which has no face "
                                 "against cell {} (non-conforming tessellation)",
                                 t.source, fa, a, b, a));
}

void check_coincident(const Tessellation3D& t, int a, int fa, int b, int fb) {
    const std::vector<Vec3> pa = face_polygon(t.cells[a], fa), pb = face_polygon(t.cells[b], fb);
    const double gap = polygon_gap(pa, pb);
    if (gap > pair_tolerance(t, a, b))
        throw InputError(fmt::format("{}: the shared face of cells {} and {} differs between them "
                                     "by {:.3g} m (non-conforming tessellation: neighbouring "
                                     "cells must have identical faces)",
                                     t.source, a, b, gap));
}

} // namespace

std::vector<Vec3> face_polygon(const geometry::ConvexPolyhedron& p, int f) {
    std::vector<Vec3> poly;
    for (int v : p.faces[f])
        poly.push_back(p.vertices[v]);
    return poly;
}

double polygon_gap(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
    return std::max(one_sided_distance(a, b), one_sided_distance(b, a));
}

void Tessellation3D::add_cell(geometry::ConvexPolyhedron cell, int group) {
    face_neighbor.emplace_back(cell.faces.size(), kOuterBoundary);
    cells.push_back(std::move(cell));
    cell_group.push_back(group);
}

std::vector<SharedFace3D> shared_faces(const Tessellation3D& t) {
    std::vector<SharedFace3D> shared;
    for (int a = 0; a < t.cell_count(); ++a) {
        const std::vector<int>& nb = t.face_neighbor[a];
        for (std::size_t f = 0; f < nb.size(); ++f) {
            const int b = nb[f], fa = static_cast<int>(f);
            if (b < 0) continue;
            if (b == a || b >= t.cell_count())
                throw InputError(fmt::format("{}: face {} of cell {} names neighbour {} (of {} "
                                             "cells)",
                                             t.source, fa, a, b, t.cell_count()));
            // checked both ways; listed from the lower cell's side
            const int fb = matching_face(t, a, fa, b);
            if (b < a || fb < 0) continue;
            check_coincident(t, a, fa, b, fb);
            const geometry::ConvexPolyhedron& cell = t.cells[a];
            shared.push_back({a, b, fa, fb, face_polygon(cell, fa), geometry::face_normal(cell, f),
                              geometry::face_area(cell, f), geometry::face_centroid(cell, f)});
        }
    }
    std::sort(shared.begin(), shared.end(), [](const SharedFace3D& x, const SharedFace3D& y) {
        return std::tie(x.cell_a, x.cell_b) < std::tie(y.cell_a, y.cell_b);
    });
    return shared;
}

void link_faces_by_nodes(Tessellation3D& t, const std::vector<std::vector<int>>& cell_nodes) {
    struct FaceRef {
        std::vector<int> key; // the face's global nodes, sorted
        int cell, face;
    };
    std::vector<FaceRef> refs;
    for (int c = 0; c < t.cell_count(); ++c)
        for (std::size_t f = 0; f < t.cells[c].faces.size(); ++f) {
            std::vector<int> key;
            for (int v : t.cells[c].faces[f])
                key.push_back(cell_nodes[c][v]);
            std::sort(key.begin(), key.end());
            refs.push_back({std::move(key), c, static_cast<int>(f)});
        }
    std::sort(refs.begin(), refs.end(), [](const FaceRef& x, const FaceRef& y) {
        return std::tie(x.key, x.cell, x.face) < std::tie(y.key, y.cell, y.face);
    });
    for (std::size_t i = 0; i < refs.size();) {
        std::size_t j = i;
        while (j < refs.size() && refs[j].key == refs[i].key)
            ++j;
        if (j - i > 2) {
            std::string nodes;
            for (int n : refs[i].key)
                nodes += fmt::format(" {}", n);
            throw InputError(fmt::format("{}: the face with nodes{} belongs to {} cells (elements "
                                         "overlap); a face may be shared by at most two cells",
                                         t.source, nodes, j - i));
        }
        if (j - i == 2) {
            t.face_neighbor[refs[i].cell][refs[i].face] = refs[i + 1].cell;
            t.face_neighbor[refs[i + 1].cell][refs[i + 1].face] = refs[i].cell;
        }
        i = j;
    }
}

} // namespace thermodem::specimen
