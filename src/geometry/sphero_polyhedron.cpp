#include "geometry/sphero_polyhedron.hpp"

#include "common/errors.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <numbers>
#include <utility>
#include <voro++/voro++.hh>

namespace thermodem::geometry {

namespace {

/// Volume, first moment S = ∫ x dV and second moment C = ∫ x xᵀ dV of a solid (about the
/// origin of its coordinates).
struct Moments {
    double volume = 0.0;
    Vec3 first = Vec3::Zero();
    Mat3 second = Mat3::Zero();

    void add(const Moments& o) {
        volume += o.volume;
        first += o.first;
        second += o.second;
    }
};

Mat3 symmetric_product(const Vec3& a, const Vec3& b) {
    return a * b.transpose() + b * a.transpose();
}

/// A k-simplex with vertices x_0..x_k and measure m: ∫ x dm = m s/(k+1) and
/// ∫ x xᵀ dm = m/((k+1)(k+2)) (Σ x_i x_iᵀ + s sᵀ), s = Σ x_i.
template <std::size_t K>
void add_simplex(Moments& m, double measure, const std::array<Vec3, K>& x) {
    Vec3 s = Vec3::Zero();
    Mat3 outer = Mat3::Zero();
    for (const Vec3& xi : x) {
        s += xi;
        outer += xi * xi.transpose();
    }
    const double k1 = static_cast<double>(K);
    m.volume += measure;
    m.first += measure * s / k1;
    m.second += measure / (k1 * (k1 + 1.0)) * (outer + s * s.transpose());
}

/// The core: tetrahedra from the origin (inside the core) to each face's fan of triangles.
Moments core_moments(const ConvexPolyhedron& p) {
    Moments m;
    for (const auto& face : p.faces)
        for (std::size_t i = 1; i + 1 < face.size(); ++i) {
            const Vec3& a = p.vertices[face[0]];
            const Vec3& b = p.vertices[face[i]];
            const Vec3& c = p.vertices[face[i + 1]];
            add_simplex<4>(m, a.dot(b.cross(c)) / 6.0, {Vec3::Zero(), a, b, c});
        }
    return m;
}

/// Area moments of a planar face: A, S_F = ∫ x dA, C_F = ∫ x xᵀ dA (fan of triangles).
Moments face_area_moments(const ConvexPolyhedron& p, const std::vector<int>& face) {
    Moments m;
    const Vec3& a = p.vertices[face[0]];
    for (std::size_t i = 1; i + 1 < face.size(); ++i) {
        const Vec3& b = p.vertices[face[i]];
        const Vec3& c = p.vertices[face[i + 1]];
        add_simplex<3>(m, 0.5 * (b - a).cross(c - a).norm(), {a, b, c});
    }
    return m;
}

/// The slab {x + h n : x ∈ F, 0 ≤ h ≤ r} over a face F of outward normal n:
/// V = A r, S = r S_F + r²/2 A n, C = r C_F + r²/2 (S_F nᵀ + n S_Fᵀ) + r³/3 A n nᵀ.
Moments slab_moments(const Moments& face, const Vec3& n, double r) {
    Moments m;
    m.volume = face.volume * r;
    m.first = r * face.first + 0.5 * r * r * face.volume * n;
    m.second = r * face.second + 0.5 * r * r * symmetric_product(face.first, n) +
               r * r * r / 3.0 * face.volume * n * n.transpose();
    return m;
}

/// The cylindrical wedge {a + s t + ρ u(φ)} along the edge a → a + L t, 0 ≤ ρ ≤ r, between the
/// normals n1 and n2 of its two faces: u(φ) = cos φ n1 + sin φ m, 0 ≤ φ ≤ β = ∠(n1, n2),
/// dV = ρ dρ dφ ds. With U1 = ∫u dφ = sin β n1 + (1 − cos β) m and U2 = ∫u uᵀ dφ:
/// V = L r² β/2, Y = ∫ y dV = L²/2 r²β/2 t + L r³/3 U1 (y = x − a),
/// ∫ y yᵀ dV = L³/3 r²β/2 t tᵀ + L²/2 r³/3 (t U1ᵀ + U1 tᵀ) + L r⁴/4 U2.
Moments wedge_moments(const Vec3& a, const Vec3& b, const Vec3& n1, const Vec3& n2, double r) {
    Moments m;
    const double length = (b - a).norm();
    const double beta = std::atan2(n1.cross(n2).norm(), n1.dot(n2));
    if (length <= 0.0 || beta <= 1e-14) return m;
    const Vec3 t = (b - a) / length;
    const Vec3 mm = (n2 - n1.dot(n2) * n1).normalized();
    const double sb = std::sin(beta), cb = std::cos(beta), s2b = std::sin(2.0 * beta);
    const Vec3 u1 = sb * n1 + (1.0 - cb) * mm;
    const Mat3 u2 = (0.5 * beta + 0.25 * s2b) * n1 * n1.transpose() +
                    (0.5 * beta - 0.25 * s2b) * mm * mm.transpose() +
                    0.5 * sb * sb * symmetric_product(n1, mm);
    const double area = 0.5 * r * r * beta; // cross-section of the wedge
    const Vec3 y = 0.5 * length * length * area * t + length * r * r * r / 3.0 * u1;
    const Mat3 yy = length * length * length / 3.0 * area * t * t.transpose() +
                    0.5 * length * length * r * r * r / 3.0 * symmetric_product(t, u1) +
                    0.25 * length * r * r * r * r * u2;
    m.volume = length * area;
    m.first = m.volume * a + y;
    m.second = m.volume * a * a.transpose() + symmetric_product(a, y) + yy;
    return m;
}

/// The ball sector {v + ρ u : u ∈ normal cone of v, 0 ≤ ρ ≤ r}, dV = ρ² dρ dΩ:
/// V = r³/3 Ω, S = V v + r⁴/4 W1, C = V v vᵀ + r⁴/4 (v W1ᵀ + W1 vᵀ) + r⁵/5 W2.
Moments sector_moments(const Vec3& v, const std::vector<Vec3>& cone_normals, double r) {
    const SphericalPolygonIntegrals s = spherical_polygon_integrals(cone_normals);
    Moments m;
    const double r3 = r * r * r, r4 = r3 * r, r5 = r4 * r;
    m.volume = r3 / 3.0 * s.solid_angle;
    m.first = m.volume * v + 0.25 * r4 * s.first;
    m.second = m.volume * v * v.transpose() + 0.25 * r4 * symmetric_product(v, s.first) +
               0.2 * r5 * s.second;
    return m;
}

/// The outward normals of the faces around each vertex, counter-clockwise seen from outside
/// (sorted by angle about their mean direction: the normal cone of a convex polyhedron's
/// vertex is pointed, so the order is the cone's).
std::vector<std::vector<Vec3>> vertex_normal_cones(const ConvexPolyhedron& p,
                                                   const std::vector<Vec3>& normals) {
    std::vector<std::vector<Vec3>> cones(p.vertices.size());
    for (std::size_t f = 0; f < p.faces.size(); ++f)
        for (int v : p.faces[f])
            cones[v].push_back(normals[f]);
    for (auto& cone : cones) {
        if (cone.size() < 3) continue;
        Vec3 axis = Vec3::Zero();
        for (const Vec3& n : cone)
            axis += n;
        axis.normalize();
        const Vec3 e1 = axis.unitOrthogonal();
        const Vec3 e2 = axis.cross(e1);
        std::sort(cone.begin(), cone.end(), [&](const Vec3& a, const Vec3& b) {
            return std::atan2(a.dot(e2), a.dot(e1)) < std::atan2(b.dot(e2), b.dot(e1));
        });
    }
    return cones;
}

Vec3 vertex_mean(const ConvexPolyhedron& p) {
    Vec3 c = Vec3::Zero();
    for (const Vec3& v : p.vertices)
        c += v;
    return c / static_cast<double>(p.vertices.size());
}

} // namespace

void orient_faces_outward(ConvexPolyhedron& p) {
    const Vec3 inside = vertex_mean(p);
    for (std::size_t f = 0; f < p.faces.size(); ++f)
        if (face_normal(p, f).dot(face_centroid(p, f) - inside) < 0.0)
            std::reverse(p.faces[f].begin(), p.faces[f].end());
}

SphericalPolygonIntegrals spherical_polygon_integrals(const std::vector<Vec3>& n) {
    SphericalPolygonIntegrals s;
    const std::size_t k = n.size();
    for (std::size_t i = 1; i + 1 < k; ++i) {
        const Vec3 &a = n[0], &b = n[i], &c = n[i + 1];
        s.solid_angle += 2.0 * std::atan2(a.dot(b.cross(c)), 1.0 + a.dot(b) + b.dot(c) + c.dot(a));
    }
    Mat3 harmonic = Mat3::Zero();
    for (std::size_t i = 0; i < k; ++i) {
        const Vec3& p = n[i];
        const Vec3& q = n[(i + 1) % k];
        const Vec3 pq = p.cross(q);
        const double theta = std::atan2(pq.norm(), p.dot(q));
        if (theta <= 1e-14) continue;
        const Vec3 m = pq.normalized();
        const Vec3 w = std::sin(theta) * p + (1.0 - std::cos(theta)) * m.cross(p);
        s.first += 0.5 * theta * m;
        harmonic += symmetric_product(m, w) / 6.0;
    }
    s.second = s.solid_angle / 3.0 * Mat3::Identity() + harmonic;
    return s;
}

Vec3 face_normal(const ConvexPolyhedron& p, std::size_t f) {
    // Relative to the face's first vertex: absolute positions far from the origin would lose
    // the normal of a tiny face to rounding (a 1e-18 m² face 2 cm away: 1e-2 off).
    const auto& face = p.faces[f];
    const Vec3& o = p.vertices[face[0]];
    Vec3 n = Vec3::Zero();
    for (std::size_t i = 1; i + 1 < face.size(); ++i)
        n += (p.vertices[face[i]] - o).cross(p.vertices[face[i + 1]] - o);
    return n.normalized();
}

double face_area(const ConvexPolyhedron& p, std::size_t f) {
    return face_area_moments(p, p.faces[f]).volume;
}

Vec3 face_centroid(const ConvexPolyhedron& p, std::size_t f) {
    const Moments m = face_area_moments(p, p.faces[f]);
    return m.first / m.volume;
}

std::vector<HalfSpace> face_planes(const ConvexPolyhedron& p) {
    std::vector<HalfSpace> planes;
    for (std::size_t f = 0; f < p.faces.size(); ++f) {
        const Vec3 n = face_normal(p, f);
        planes.push_back({n, n.dot(face_centroid(p, f))});
    }
    return planes;
}

std::vector<PolyhedronEdge> polyhedron_edges(const ConvexPolyhedron& p, const std::string& what) {
    std::map<std::pair<int, int>, int> directed;
    for (std::size_t f = 0; f < p.faces.size(); ++f) {
        const auto& face = p.faces[f];
        for (std::size_t i = 0; i < face.size(); ++i) {
            const std::pair<int, int> e{face[i], face[(i + 1) % face.size()]};
            if (!directed.emplace(e, static_cast<int>(f)).second)
                throw InputError(fmt::format("{}: edge {}–{} appears twice in the same "
                                             "direction (faces not consistently oriented)",
                                             what, e.first, e.second));
        }
    }
    std::vector<PolyhedronEdge> edges;
    for (const auto& [e, f] : directed) {
        const auto twin = directed.find({e.second, e.first});
        if (twin == directed.end())
            throw InputError(fmt::format("{}: edge {}–{} belongs to one face only (the surface "
                                         "is not closed)",
                                         what, e.first, e.second));
        if (e.first < e.second) edges.push_back({e.first, e.second, f, twin->second});
    }
    return edges;
}

double volume(const ConvexPolyhedron& p) {
    const Vec3 ref = vertex_mean(p);
    ConvexPolyhedron local = p;
    for (Vec3& v : local.vertices)
        v -= ref;
    return core_moments(local).volume;
}

double surface_area(const ConvexPolyhedron& p) {
    double area = 0.0;
    for (std::size_t f = 0; f < p.faces.size(); ++f)
        area += face_area(p, f);
    return area;
}

double bounding_size(const ConvexPolyhedron& p) {
    Vec3 lo = p.vertices.front(), hi = p.vertices.front();
    for (const Vec3& v : p.vertices) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
    }
    return (hi - lo).maxCoeff();
}

ConvexPolyhedron intersect_half_spaces(const std::vector<HalfSpace>& planes, const Vec3& lo,
                                       const Vec3& hi, const std::string& what) {
    const Vec3 origin = 0.5 * (lo + hi);
    const double scale = (hi - lo).maxCoeff();
    if (!(scale > 0.0) || !(hi - lo).allFinite())
        throw InputError(fmt::format("{}: empty or non-finite bounding box", what));
    const Vec3 half = 0.5 * (hi - lo) / scale;
    voro::voronoicell_neighbor cell;
    cell.init(-half.x(), half.x(), -half.y(), half.y(), -half.z(), half.z());
    bool alive = true;
    for (std::size_t k = 0; k < planes.size() && alive; ++k) {
        const Vec3 n = planes[k].normal.normalized();
        const double e = (planes[k].offset - n.dot(origin)) / scale;
        if (!n.allFinite() || !std::isfinite(e))
            throw InputError(fmt::format("{}: half-space {} is not finite", what, k));
        alive = cell.nplane(n.x(), n.y(), n.z(), 2.0 * e, static_cast<int>(k));
    }
    const double box_volume = (2.0 * half).prod();
    if (!alive || !(cell.volume() > 1e-12 * box_volume))
        throw InputError(fmt::format("{}: the half-spaces leave nothing of positive volume", what));

    std::vector<double> xyz;
    std::vector<int> loops, neighbours;
    cell.vertices(xyz);
    cell.face_vertices(loops);
    cell.neighbors(neighbours);
    ConvexPolyhedron p;
    for (std::size_t i = 0; i + 2 < xyz.size(); i += 3)
        p.vertices.push_back(origin + scale * Vec3(xyz[i], xyz[i + 1], xyz[i + 2]));
    for (std::size_t i = 0; i < loops.size(); i += loops[i] + 1)
        p.faces.emplace_back(loops.begin() + i + 1, loops.begin() + i + 1 + loops[i]);
    for (int id : neighbours)
        p.face_plane.push_back(id >= 0 ? id : -1);
    orient_faces_outward(p);
    return p;
}

ConvexPolyhedron checked_convex_polyhedron(ConvexPolyhedron p, const std::string& what) {
    if (p.vertices.size() < 4)
        throw InputError(fmt::format("{}: a polyhedron needs at least 4 vertices, got {}", what,
                                     p.vertices.size()));
    for (const Vec3& v : p.vertices)
        if (!v.allFinite()) throw InputError(fmt::format("{}: vertex is not finite", what));
    const double size = bounding_size(p);
    if (!(size > 0.0)) throw InputError(fmt::format("{}: degenerate cell (zero size)", what));
    for (std::size_t f = 0; f < p.faces.size(); ++f) {
        if (p.faces[f].size() < 3)
            throw InputError(fmt::format("{}: face {} has {} vertices (at least 3)", what, f,
                                         p.faces[f].size()));
        for (int v : p.faces[f])
            if (v < 0 || v >= static_cast<int>(p.vertices.size()))
                throw InputError(fmt::format("{}: face {} names vertex {} of {}", what, f, v,
                                             p.vertices.size()));
    }
    orient_faces_outward(p);
    // Planarity and convexity to 1e-7 of the cell's size: voro++'s vertices of nearly
    // cospherical seeds carry rounding of that order (measured: one face of a 10^5-cell
    // cylinder 5.9e-9 of its cell's size off its plane); a warped face is far beyond it (the
    // mesh readers check their faces to 1e-9 first).
    const double tolerance = 1e-7 * size;
    for (std::size_t f = 0; f < p.faces.size(); ++f) {
        const Vec3 n = face_normal(p, f);
        if (!n.allFinite())
            throw InputError(fmt::format("{}: face {} has no area (degenerate)", what, f));
        const Vec3 c = face_centroid(p, f);
        for (int v : p.faces[f])
            if (std::abs(n.dot(p.vertices[v] - c)) > tolerance)
                throw InputError(fmt::format("{}: face {} is not planar", what, f));
        for (std::size_t v = 0; v < p.vertices.size(); ++v)
            if (n.dot(p.vertices[v] - c) > tolerance)
                throw InputError(fmt::format("{}: not convex (vertex {} lies outside the plane "
                                             "of face {})",
                                             what, v, f));
    }
    polyhedron_edges(p, what);
    if (!(volume(p) > 1e-12 * size * size * size))
        throw InputError(fmt::format("{}: degenerate cell (no volume)", what));
    p.face_plane.assign(p.faces.size(), -1);
    return p;
}

ConvexPolyhedron erode(const ConvexPolyhedron& cell, double r, const std::string& what) {
    if (!(r >= 0.0)) throw InputError(fmt::format("{}: sweep radius must be >= 0", what));
    std::vector<HalfSpace> planes = face_planes(cell);
    for (HalfSpace& h : planes)
        h.offset -= r;
    Vec3 lo = cell.vertices.front(), hi = cell.vertices.front();
    for (const Vec3& v : cell.vertices) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
    }
    const Vec3 margin = Vec3::Constant(1e-3 * (hi - lo).maxCoeff());
    try {
        ConvexPolyhedron core = intersect_half_spaces(planes, lo - margin, hi + margin, what);
        if (volume(core) > 1e-8 * volume(cell)) return core;
    } catch (const InputError&) {
    }
    throw InputError(fmt::format("{}: sweep radius {:.4g} m leaves no core (the cell's inradius "
                                 "is smaller); use a smaller sweep radius or larger cells",
                                 what, r));
}

MassProperties3 sphero_polyhedron_mass(const ConvexPolyhedron& core, double r) {
    // Everything relative to the vertex mean: the moments of a grain far from the origin
    // would otherwise lose their digits when shifted to the centroid.
    const Vec3 ref = vertex_mean(core);
    ConvexPolyhedron local = core;
    for (Vec3& v : local.vertices)
        v -= ref;
    Moments total = core_moments(local);
    if (r > 0.0) {
        std::vector<Vec3> normals;
        for (std::size_t f = 0; f < local.faces.size(); ++f) {
            normals.push_back(face_normal(local, f));
            total.add(slab_moments(face_area_moments(local, local.faces[f]), normals[f], r));
        }
        for (const PolyhedronEdge& e : polyhedron_edges(local))
            total.add(wedge_moments(local.vertices[e.a], local.vertices[e.b], normals[e.left],
                                    normals[e.right], r));
        const auto cones = vertex_normal_cones(local, normals);
        for (std::size_t v = 0; v < local.vertices.size(); ++v)
            if (cones[v].size() >= 3) total.add(sector_moments(local.vertices[v], cones[v], r));
    }
    MassProperties3 mp;
    mp.volume = total.volume;
    const Vec3 c = total.first / total.volume;
    mp.centroid = ref + c;
    const Mat3 central = total.second - total.volume * c * c.transpose();
    mp.inertia = central.trace() * Mat3::Identity() - central;
    return mp;
}

PrincipalInertia principal_inertia(const Mat3& inertia) {
    const Eigen::SelfAdjointEigenSolver<Mat3> solver(0.5 * (inertia + inertia.transpose()));
    PrincipalInertia p{solver.eigenvalues(), solver.eigenvectors()};
    if (p.axes.determinant() < 0.0) p.axes.col(2) = -p.axes.col(2);
    return p;
}

} // namespace thermodem::geometry
