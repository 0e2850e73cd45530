#include "dem/polyhedron_contact.hpp"

#include "geometry/distance3.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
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

    /// Culling first (exact: it skips only what cannot touch). Along the unit direction n
    /// from b's vertex mean toward a's, every point w of B has w·n <= h_b = max over b's
    /// vertices, so a vertex (or an edge: both its ends) of a with v·n >= h_b + r_a + r_b is
    /// farther than r_a + r_b from B; likewise for b's against l_a = min over a's vertices. For
    /// two grains across a bonded face this leaves the vertices near that face, and a pair
    /// with l_a − h_b >= r_a + r_b is apart.
    void run() {
        const Vec3 n = centre_direction();
        thread_local std::vector<std::uint8_t> active_a, active_b;
        const bool culled = n.squaredNorm() > 0.0;
        double h_b = -std::numeric_limits<double>::infinity();
        double l_a = std::numeric_limits<double>::infinity();
        if (culled) {
            for (int w = 0; w < b_.vertex_count; ++w)
                h_b = std::max(h_b, b_.vertex[w].dot(n));
            for (int v = 0; v < a_.vertex_count; ++v)
                l_a = std::min(l_a, a_.vertex[v].dot(n));
            if (l_a - h_b >= reach_) return;
        }
        active_a.resize(a_.vertex_count);
        active_b.resize(b_.vertex_count);
        for (int v = 0; v < a_.vertex_count; ++v)
            active_a[v] = !culled || a_.vertex[v].dot(n) < h_b + reach_;
        for (int w = 0; w < b_.vertex_count; ++w)
            active_b[w] = !culled || b_.vertex[w].dot(n) > l_a - reach_;

        active_features(a_, active_a, features_a_);
        active_features(b_, active_b, features_b_);
        for (int v : features_a_.vertices)
            vertex_against_core(v, /*vertex_of_a=*/true);
        for (int v : features_b_.vertices)
            vertex_against_core(v, /*vertex_of_a=*/false);
        for (int ea : features_a_.edges)
            for (int eb : features_b_.edges)
                edge_edge(ea, eb);
    }

  private:
    Vec3 centre_direction() const {
        Vec3 ca = Vec3::Zero(), cb = Vec3::Zero();
        for (int v = 0; v < a_.vertex_count; ++v)
            ca += a_.vertex[v];
        for (int v = 0; v < b_.vertex_count; ++v)
            cb += b_.vertex[v];
        const Vec3 d = ca / a_.vertex_count - cb / b_.vertex_count;
        const double length = d.norm();
        return length > 0.0 ? Vec3(d / length) : Vec3::Zero();
    }

    /// The vertices, edges and faces of a core that have an active vertex: the only ones
    /// that can hold a point within r_a + r_b of the other core. A vertex of one core within
    /// that reach of the other has its closest point there, on a face, edge or vertex with an
    /// active vertex (the point is a convex combination of them); so the search below looks
    /// at these only, and finds the same closest feature as a search of all.
    struct ActiveFeatures {
        std::vector<int> vertices, edges, faces;
    };
    static void active_features(const CoreView3& core, const std::vector<std::uint8_t>& active,
                                ActiveFeatures& out) {
        out.vertices.clear();
        out.edges.clear();
        out.faces.clear();
        for (int v = 0; v < core.vertex_count; ++v)
            if (active[v]) out.vertices.push_back(v);
        for (int e = 0; e < core.edge_count; ++e)
            if (active[core.edge[e][0]] || active[core.edge[e][1]]) out.edges.push_back(e);
        for (int f = 0; f < core.face_count; ++f)
            for (int k = core.face_begin[f]; k < core.face_begin[f + 1]; ++k)
                if (active[core.face_vertex[k]]) {
                    out.faces.push_back(f);
                    break;
                }
    }

    /// The closest feature of the other core to vertex v: the face whose interior it projects
    /// onto from in front, the edge whose interior holds the closest point, or a vertex; the
    /// nearest of these is the closest point of the convex core (none when v is inside it).
    /// Vertex–vertex pairs are taken from a's vertices only (b's would find them again).
    void vertex_against_core(int v, bool vertex_of_a) {
        const CoreView3& own = vertex_of_a ? a_ : b_;
        const CoreView3& other = vertex_of_a ? b_ : a_;
        const ActiveFeatures& candidates = vertex_of_a ? features_b_ : features_a_;
        const Vec3& p = own.vertex[v];
        Closest best;
        bool inside = true;
        for (int f : candidates.faces) {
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
        for (int e : candidates.edges) {
            const auto& [e0, e1] = other.edge[e];
            Vec3 c;
            double s;
            const double d2 =
                geometry::point_segment_squared(p, other.vertex[e0], other.vertex[e1], c, s);
            if (interior(s) && d2 < best.distance * best.distance)
                best = {std::sqrt(d2), c, Vec3::Zero(), Feature::edge, e};
        }
        for (int u : candidates.vertices) {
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
    // one search per thread at a time: the lists keep their capacity between searches
    static thread_local ActiveFeatures features_a_, features_b_;
};

thread_local FeatureSearch::ActiveFeatures FeatureSearch::features_a_;
thread_local FeatureSearch::ActiveFeatures FeatureSearch::features_b_;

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
