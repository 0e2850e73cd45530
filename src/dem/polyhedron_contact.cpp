#include "dem/polyhedron_contact.hpp"

#include "geometry/distance3.hpp"

#include <cmath>
#include <limits>

namespace thermodem::dem {

namespace {

/// Segment parameters this close to an end belong to the end's vertex (its pair), so that a
/// crossing at a corner is not found twice through rounding.
constexpr double kEndTolerance = 1e-9;

bool interior(double s) {
    return s > kEndTolerance && s < 1.0 - kEndTolerance;
}

class FeatureSearch {
  public:
    FeatureSearch(const CoreView3& a, const CoreView3& b, std::vector<FeatureContact>& out)
        : a_(a), b_(b), out_(out), reach_(a.radius + b.radius) {}

    void run() {
        for (int v = 0; v < a_.vertex_count; ++v)
            vertex_against_core(v, /*vertex_of_a=*/true);
        for (int v = 0; v < b_.vertex_count; ++v)
            vertex_against_core(v, /*vertex_of_a=*/false);
        for (int ea = 0; ea < a_.edge_count; ++ea)
            for (int eb = 0; eb < b_.edge_count; ++eb)
                edge_edge(ea, eb);
    }

  private:
    /// The closest feature of the other core to vertex v: the face whose interior it projects
    /// onto from in front, the edge whose interior holds the closest point, or a vertex; the
    /// nearest of these is the closest point of the convex core (none when v is inside it).
    /// Vertex–vertex pairs are taken from a's vertices only (b's would find them again).
    void vertex_against_core(int v, bool vertex_of_a) {
        const CoreView3& own = vertex_of_a ? a_ : b_;
        const CoreView3& other = vertex_of_a ? b_ : a_;
        const Vec3& p = own.vertex[v];
        Closest best;
        bool inside = true;
        for (int f = 0; f < other.face_count; ++f) {
            const Vec3& n = other.face_normal[f];
            const int* loop = other.face_vertex + other.face_begin[f];
            const int count = other.face_begin[f + 1] - other.face_begin[f];
            const double h = (p - other.vertex[loop[0]]).dot(n);
            if (h <= 0.0) continue;
            inside = false;
            if (h >= best.distance || !projects_inside(other, loop, count, n, p)) continue;
            best = {h, p - h * n, n, Feature::face, f};
        }
        if (inside) return;
        for (int e = 0; e < other.edge_count; ++e) {
            const auto& [e0, e1] = other.edge[e];
            Vec3 c;
            double s;
            const double d2 =
                geometry::point_segment_squared(p, other.vertex[e0], other.vertex[e1], c, s);
            if (interior(s) && d2 < best.distance * best.distance)
                best = {std::sqrt(d2), c, Vec3::Zero(), Feature::edge, e};
        }
        for (int u = 0; u < other.vertex_count; ++u) {
            const double d2 = (p - other.vertex[u]).squaredNorm();
            if (d2 < best.distance * best.distance)
                best = {std::sqrt(d2), other.vertex[u], Vec3::Zero(), Feature::vertex, u};
        }
        if (best.feature == Feature::none || best.distance >= reach_ || best.distance <= 0.0)
            return;
        if (best.feature == Feature::vertex && !vertex_of_a) return;
        const Vec3 n =
            best.feature == Feature::face ? best.normal : (p - best.point) / best.distance;
        static constexpr FeaturePair from_a[] = {FeaturePair::vertex_face, FeaturePair::vertex_edge,
                                                 FeaturePair::vertex_vertex};
        static constexpr FeaturePair from_b[] = {FeaturePair::face_vertex, FeaturePair::edge_vertex,
                                                 FeaturePair::vertex_vertex};
        const int kind = static_cast<int>(best.feature);
        if (vertex_of_a)
            add(from_a[kind], v, best.index, p, best.point, n, best.distance);
        else
            add(from_b[kind], best.index, v, best.point, p, -n, best.distance);
    }

    enum class Feature { face = 0, edge = 1, vertex = 2, none = 3 };
    struct Closest {
        double distance = std::numeric_limits<double>::infinity();
        Vec3 point = Vec3::Zero();
        Vec3 normal = Vec3::Zero();
        Feature feature = Feature::none;
        int index = -1;
    };

    static bool projects_inside(const CoreView3& core, const int* loop, int count, const Vec3& n,
                                const Vec3& p) {
        for (int i = 0; i < count; ++i) {
            const Vec3& e0 = core.vertex[loop[i]];
            const Vec3& e1 = core.vertex[loop[(i + 1) % count]];
            if ((e1 - e0).cross(p - e0).dot(n) <= 0.0) return false;
        }
        return true;
    }

    /// Two edges whose closest points are interior to both (edges that cross, seen along the
    /// normal): the samples of a contact patch between its vertices.
    void edge_edge(int ea, int eb) {
        const auto& [a0, a1] = a_.edge[ea];
        const auto& [b0, b1] = b_.edge[eb];
        const auto r =
            geometry::segment_segment(a_.vertex[a0], a_.vertex[a1], b_.vertex[b0], b_.vertex[b1]);
        if (!interior(r.s) || !interior(r.t) || r.distance >= reach_ || r.distance <= 0.0) return;
        add(FeaturePair::edge_edge, ea, eb, r.c1, r.c2, (r.c1 - r.c2) / r.distance, r.distance);
    }

    void add(FeaturePair kind, int fa, int fb, const Vec3& ca, const Vec3& cb, const Vec3& n,
             double d) {
        FeatureContact c;
        c.kind = kind;
        c.feature_a = fa;
        c.feature_b = fb;
        c.normal = n;
        c.overlap = reach_ - d;
        c.point = 0.5 * (ca + cb) + 0.5 * (b_.radius - a_.radius) * n;
        out_.push_back(c);
    }

    const CoreView3& a_;
    const CoreView3& b_;
    std::vector<FeatureContact>& out_;
    double reach_;
};

} // namespace

void touching_features(const CoreView3& a, const CoreView3& b, std::vector<FeatureContact>& out) {
    FeatureSearch(a, b, out).run();
}

void feature_weights(const std::vector<FeatureContact>& features, std::vector<double>& weights) {
    double total = 0.0;
    for (const FeatureContact& f : features)
        total += f.overlap;
    weights.clear();
    for (const FeatureContact& f : features)
        weights.push_back(f.overlap / total);
}

} // namespace thermodem::dem
