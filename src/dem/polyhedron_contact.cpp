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

/// Relative margin of the face-plane rejections over r_a + r_b: far above the rounding of a
/// plane distance (≈ 1e-16 of the coordinates) while the sweep radius is above ~1e-6 of the
/// coordinates' magnitude, far below any overlap that carries force.
constexpr double kPlaneMargin = 1e-9;

/// Margin of the quick edge–edge rejection over the parameter range [0, 1]. Its exactness
/// rests on its s and t being the same expressions as geometry::segment_segment's, in this
/// unit compiled without contraction; the margin covers what rounding differences remain
/// (crossing_edges).
constexpr double kParameterMargin = 1e-6;

bool interior(double s) {
    return s > kEndTolerance && s < 1.0 - kEndTolerance;
}

/// Whether the closest points of the edges [p1, q1] and [p2, q2] are interior to both (then
/// `r` holds geometry::segment_segment's result). Its clamps leave an end parameter (0 or 1)
/// whenever the unconstrained minimiser of |p1 + s d1 − p2 − t d2|² is not interior in s, or
/// its t is not: so both are interior exactly when s = (b f − c e)/(a e − b²) and
/// t = (b s + f)/e are, the values segment_segment takes there. Edges it treats as parallel
/// (a e − b² <= 1e-14 a e: it takes s = 0, or clamps t) never cross. Most candidate edge pairs
/// end at the quick test of s and t, made without divisions and branches (s = s_num/denom,
/// t = t_num/(e denom), denom > 0); the few that pass are recomputed by segment_segment itself,
/// so that a pair's points keep its bits.
bool crossing_edges(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2,
                    geometry::SegmentSegmentResult& r) {
    const Vec3 d1 = q1 - p1, d2 = q2 - p2, w = p1 - p2;
    const double a = d1.squaredNorm(), e = d2.squaredNorm();
    if (a <= 0.0 || e <= 0.0) return false;
    const double b = d1.dot(d2), c = d1.dot(w), f = d2.dot(w);
    const double denom = a * e - b * b;
    const double s_num = b * f - c * e, t_num = b * s_num + f * denom;
    // Rejected only clearly outside [0, 1], by far more than the rounding of s and t (the
    // full computation may round otherwise and must not see another pair). Nearly parallel
    // edges too: s_num has the bits segment_segment divides by denom, so the test of s is
    // exact whatever denom, and the roundings of the two t differ by about 1e-16 (|b| + |f|)/e
    // for s in [0, 1], whatever denom.
    constexpr double lo = -kParameterMargin, hi = 1.0 + kParameterMargin;
    const double te = e * denom;
    const bool outside =
        (s_num < lo * denom) | (s_num > hi * denom) | (t_num < lo * te) | (t_num > hi * te);
    if (!(denom > 1e-14 * a * e) | outside) return false;
    r = geometry::segment_segment(p1, q1, p2, q2);
    return interior(r.s) && interior(r.t);
}

/// Feature index lists of the other core that one vertex is searched against.
struct FeatureIds {
    const int* faces;
    int face_count;
    const int* edges;
    int edge_count;
    const int* vertices;
    int vertex_count;
};

/// The vertices, edges and faces of a core that have an active vertex (see culled_features).
struct ActiveFeatures {
    std::vector<int> vertices, edges, faces;
    FeatureIds ids() const {
        return {faces.data(),    static_cast<int>(faces.size()),
                edges.data(),    static_cast<int>(edges.size()),
                vertices.data(), static_cast<int>(vertices.size())};
    }
};

class FeatureSearch {
  public:
    FeatureSearch(const CoreView3& a, const CoreView3& b, std::vector<FeatureContact>& out)
        : a_(a), b_(b), out_(out), reach_(a.radius + b.radius) {}

    /// The search of all features (after the exact culling of culled_features).
    void run() {
        if (!culled_features(a_, b_, reach_, features_a_, features_b_)) return;
        const FeatureIds from_b = features_b_.ids(), from_a = features_a_.ids();
        for (int v : features_a_.vertices)
            vertex_against_core(v, /*vertex_of_a=*/true, from_b);
        for (int v : features_b_.vertices)
            vertex_against_core(v, /*vertex_of_a=*/false, from_a);
        EdgePairBatch batch;
        for (int ea : features_a_.edges)
            for (int eb : features_b_.edges) {
                put(batch, ea, eb, -1);
                if (batch.full()) search_batch(batch, nullptr, 0.0);
            }
        search_batch(batch, nullptr, 0.0);
    }

    /// The search of the candidates of one grain pair only, skipping those whose distance
    /// bound exceeds reach + moved (with the margin of the plane rejections: the search would
    /// round its distance to no less than reach). Each one searched raises its bound to the
    /// separation found now plus `moved`, when that is more (FeatureCandidates3).
    void run(FeatureCandidates3& c, const CandidateRange& range, double moved) {
        const double out_of_reach = listed_search_limit(reach_, moved);
        for (int q = range.query_begin; q < range.query_end; ++q) {
            double& bound = c.query_distance[q];
            if (bound > out_of_reach) continue;
            FeatureCandidates3::Query& query = c.queries[q];
            const int* ids = c.ids.data() + query.begin;
            const double separation =
                vertex_against_core(query.vertex, query.of_a,
                                    {ids, query.faces, ids + query.faces, query.edges,
                                     ids + query.faces + query.edges, query.vertices},
                                    &query);
            bound = std::max(bound, separation + moved);
        }
        EdgePairBatch batch;
        for (int e = range.edge_begin; e < range.edge_end; ++e) {
            if (c.edge_pair_distance[e] > out_of_reach) continue;
            put(batch, c.edge_pairs[e][0], c.edge_pairs[e][1], e);
            if (batch.full()) search_batch(batch, c.edge_pair_distance.data(), moved);
        }
        search_batch(batch, c.edge_pair_distance.data(), moved);
    }

    /// Edge pairs, gathered a batch at a time (structure of arrays), so that their two quick
    /// rejections, which end almost every pair, run in one loop the compiler vectorises
    /// (edge_pair_prefilter); the pairs that pass go on to crossing_edge_pair, in order.
    struct EdgePairBatch {
        static constexpr int capacity = 16;
        int size = 0;
        std::array<int, 2> edges[capacity]; ///< (edge of a, edge of b)
        int listed[capacity];               ///< its index in the candidate lists, or −1
        double x[12][capacity];             ///< p1, q1, p2, q2 (the edges' ends): x, y, z

        bool full() const { return size == capacity; }
    };

    void put(EdgePairBatch& batch, int ea, int eb, int listed) const {
        const int k = batch.size++;
        batch.edges[k] = {ea, eb};
        batch.listed[k] = listed;
        const Vec3* ends[4] = {&a_.vertex[a_.edge[ea][0]], &a_.vertex[a_.edge[ea][1]],
                               &b_.vertex[b_.edge[eb][0]], &b_.vertex[b_.edge[eb][1]]};
        for (int end = 0; end < 4; ++end)
            for (int axis = 0; axis < 3; ++axis)
                batch.x[3 * end + axis][k] = (*ends[end])[axis];
    }

    /// Searches and empties the batch; with `bounds` (the lists' edge_pair_distance), raises
    /// each listed pair's bound to its bounding-box gap plus `moved`, when that is more.
    void search_batch(EdgePairBatch& batch, double* bounds, double moved) {
        double gap[EdgePairBatch::capacity];
        std::int64_t may_touch[EdgePairBatch::capacity]; // as wide as a double: one lane each
        edge_pair_prefilter(batch, reach_, gap, may_touch);
        for (int k = 0; k < batch.size; ++k) {
            if (may_touch[k]) crossing_edge_pair(batch.edges[k][0], batch.edges[k][1]);
            if (bounds) {
                double& bound = bounds[batch.listed[k]];
                bound = std::max(bound, gap[k] + moved);
            }
        }
        batch.size = 0;
    }

    /// For each pair of the batch: a lower bound of the edges' distance (m), the widest gap
    /// between their bounding boxes along an axis, or 0; and whether it may touch, false where
    /// one of two quick rejections ends it: the boxes, one grown by the reach, apart along an
    /// axis (then farther than the reach), or crossing_edges' parameter test (the same
    /// expressions: this unit does not contract a·b + c; exact by the margin, see there).
    static void edge_pair_prefilter(const EdgePairBatch& batch, double reach, double* gap_out,
                                    std::int64_t* may_touch) {
        const auto& x = batch.x;
        constexpr double lo = -kParameterMargin, hi = 1.0 + kParameterMargin;
        for (int k = 0; k < batch.size; ++k) {
            double gap = 0.0, d1[3], d2[3], w[3];
            bool apart = false;
            for (int axis = 0; axis < 3; ++axis) {
                const double p1 = x[axis][k], q1 = x[3 + axis][k];
                const double p2 = x[6 + axis][k], q2 = x[9 + axis][k];
                const double lo_a = std::min(p1, q1), hi_a = std::max(p1, q1);
                const double lo_b = std::min(p2, q2), hi_b = std::max(p2, q2);
                gap = std::max(gap, std::max(lo_b - hi_a, lo_a - hi_b));
                apart |= (hi_a + reach < lo_b) | (hi_b < lo_a - reach);
                d1[axis] = q1 - p1;
                d2[axis] = q2 - p2;
                w[axis] = p1 - p2;
            }
            const double a = d1[0] * d1[0] + d1[1] * d1[1] + d1[2] * d1[2];
            const double e = d2[0] * d2[0] + d2[1] * d2[1] + d2[2] * d2[2];
            const double b = d1[0] * d2[0] + d1[1] * d2[1] + d1[2] * d2[2];
            const double c = d1[0] * w[0] + d1[1] * w[1] + d1[2] * w[2];
            const double f = d2[0] * w[0] + d2[1] * w[1] + d2[2] * w[2];
            const double denom = a * e - b * b;
            const double s_num = b * f - c * e, t_num = b * s_num + f * denom;
            const double te = e * denom;
            const bool outside =
                (s_num < lo * denom) | (s_num > hi * denom) | (t_num < lo * te) | (t_num > hi * te);
            gap_out[k] = gap;
            may_touch[k] = !apart & !outside & (denom > 1e-14 * a * e) & (a > 0.0) & (e > 0.0);
        }
    }

    /// Culling (exact: it skips only what cannot be within `reach`). Along the unit direction
    /// n from b's vertex mean toward a's, every point w of B has w·n <= h_b = max over b's
    /// vertices, so a vertex (or an edge: both its ends) of a with v·n >= h_b + reach is
    /// farther than `reach` from B; likewise for b's against l_a = min over a's vertices. A
    /// vertex of one core within `reach` of the other has its closest point there on a face,
    /// edge or vertex with an active vertex (the point is a convex combination of them), so
    /// only those are kept. For two grains across a bonded face this leaves the features near
    /// that face. Returns false when l_a − h_b >= reach: the pair is apart.
    static bool culled_features(const CoreView3& a, const CoreView3& b, double reach,
                                ActiveFeatures& out_a, ActiveFeatures& out_b) {
        const Vec3 n = centre_direction(a, b);
        const bool culled = n.squaredNorm() > 0.0;
        double h_b = -std::numeric_limits<double>::infinity();
        double l_a = std::numeric_limits<double>::infinity();
        if (culled) {
            for (int w = 0; w < b.vertex_count; ++w)
                h_b = std::max(h_b, b.vertex[w].dot(n));
            for (int v = 0; v < a.vertex_count; ++v)
                l_a = std::min(l_a, a.vertex[v].dot(n));
            if (l_a - h_b >= reach) return false;
        }
        thread_local std::vector<std::uint8_t> active_a, active_b;
        active_a.resize(a.vertex_count);
        active_b.resize(b.vertex_count);
        for (int v = 0; v < a.vertex_count; ++v)
            active_a[v] = !culled || a.vertex[v].dot(n) < h_b + reach;
        for (int w = 0; w < b.vertex_count; ++w)
            active_b[w] = !culled || b.vertex[w].dot(n) > l_a - reach;
        active_features(a, active_a, out_a);
        active_features(b, active_b, out_b);
        return true;
    }

    static thread_local ActiveFeatures features_a_, features_b_;

  private:
    enum class Feature { face = 0, edge = 1, vertex = 2, none = 3 };
    struct Closest {
        double distance = std::numeric_limits<double>::infinity();
        Vec3 point = Vec3::Zero();
        Vec3 normal = Vec3::Zero();
        Feature feature = Feature::none;
        int index = -1;
    };

    static Vec3 centre_direction(const CoreView3& a, const CoreView3& b) {
        Vec3 ca = Vec3::Zero(), cb = Vec3::Zero();
        for (int v = 0; v < a.vertex_count; ++v)
            ca += a.vertex[v];
        for (int v = 0; v < b.vertex_count; ++v)
            cb += b.vertex[v];
        const Vec3 d = ca / a.vertex_count - cb / b.vertex_count;
        const double length = d.norm();
        return length > 0.0 ? Vec3(d / length) : Vec3::Zero();
    }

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

    /// The closest feature of the other core to vertex v among `ids`: the face whose interior
    /// it projects onto from in front, the edge whose interior holds the closest point, or a
    /// vertex; the nearest of these is the closest point of the convex core (none when v is
    /// inside it). Vertex–vertex pairs are taken from a's vertices only (b's would find them
    /// again). Returns a lower bound of p's distance to the other core (m): the largest height
    /// of p over the planes of the faces it saw (the whole convex core lies behind each), 0
    /// when p is behind them all. With a listed `query`, its closest feature
    /// (FeatureCandidates3::Query::closest) is tested first and the search stops there when
    /// it holds the closest point; the feature found is written back.
    double vertex_against_core(int v, bool vertex_of_a, const FeatureIds& ids,
                               FeatureCandidates3::Query* query = nullptr) {
        const CoreView3& own = vertex_of_a ? a_ : b_;
        const CoreView3& other = vertex_of_a ? b_ : a_;
        const Vec3& p = own.vertex[v];
        Closest best;
        if (query && query->closest >= 0) {
            double separation = 0.0;
            if (certified_closest(p, other, *query, best, separation)) {
                add_vertex_pair(v, vertex_of_a, p, best);
                return separation;
            } // `best` is written only when it holds
        }
        const double separation = search_closest(p, other, ids, best);
        if (query) remember_closest(other, best, *query);
        add_vertex_pair(v, vertex_of_a, p, best);
        return separation;
    }

    static void remember_closest(const CoreView3& other, const Closest& best,
                                 FeatureCandidates3::Query& query) {
        query.closest = -1;
        const int code = 4 * best.index + static_cast<int>(best.feature);
        if (best.feature == Feature::face) query.closest = code;
        if (best.feature == Feature::edge && other.edge_face) {
            query.closest = code;
            const auto& [left, right] = other.edge_face[best.index];
            query.closest_adjacent = {left, right, -1};
        }
        if (best.feature == Feature::vertex && other.vertex_neighbours &&
            other.vertex_neighbours[best.index][0] >= 0) {
            query.closest = code;
            query.closest_adjacent = other.vertex_neighbours[best.index];
        }
    }

    /// The search of vertex_against_core over the listed features (`best` starts empty):
    /// returns its lower bound of the distance; `best` is left empty when the vertex is behind
    /// every face plane it saw, or in front of one by r_a + r_b or more.
    double search_closest(const Vec3& p, const CoreView3& other, const FeatureIds& ids,
                          Closest& best) const {
        double separation = 0.0;
        for (int i = 0; i < ids.face_count; ++i) {
            const int f = ids.faces[i];
            const Vec3& n = other.face_normal[f];
            const int* loop = other.face_vertex + other.face_begin[f];
            const int count = other.face_begin[f + 1] - other.face_begin[f];
            const double h = (p - other.vertex[loop[0]]).dot(n);
            if (h <= 0.0) continue;
            // Every point of the convex core lies behind the plane of f, so p is at least h
            // from it and touches nothing at h >= r_a + r_b. The margin keeps the pairs whose
            // distance, measured through another face or an edge, rounds below r_a + r_b
            // (corners of face-on-face contacts, δ ≈ 0): the same pairs as the full search.
            if (h >= reach_ * (1.0 + kPlaneMargin)) return h; // `best` is still empty
            separation = std::max(separation, h);
            if (h >= best.distance || !projects_inside(other, loop, count, n, p)) continue;
            best = {h, p - h * n, n, Feature::face, f};
            // p projects from outside onto the inside of face f: that projection c is the
            // closest point of the convex core (p − c = h n lies in the normal cone at c), so
            // no edge or vertex can be nearer.
            break;
        }
        if (separation == 0.0) return 0.0; // behind every plane it saw (inside, for those)
        for (int i = 0; i < ids.edge_count && best.feature != Feature::face; ++i) {
            const int e = ids.edges[i];
            const auto& [e0, e1] = other.edge[e];
            Vec3 c;
            double s;
            const double d2 =
                geometry::point_segment_squared(p, other.vertex[e0], other.vertex[e1], c, s);
            if (interior(s) && d2 < best.distance * best.distance)
                best = {std::sqrt(d2), c, Vec3::Zero(), Feature::edge, e};
        }
        for (int i = 0; i < ids.vertex_count && best.feature != Feature::face; ++i) {
            const int u = ids.vertices[i];
            const double d2 = (p - other.vertex[u]).squaredNorm();
            if (d2 < best.distance * best.distance)
                best = {std::sqrt(d2), other.vertex[u], Vec3::Zero(), Feature::vertex, u};
        }
        return separation;
    }

    /// Whether the query's closest feature (FeatureCandidates3::Query::closest) of `other` holds
    /// the closest point of the convex core to p (then in `best`, with a lower bound of the
    /// distance in `separation`: the height over the face's plane, or the larger over the edge's
    /// faces). Face f: p lies in front of it and projects inside it (projects_inside's own test),
    /// so p − c = h n is in the normal cone at c. Edge e = (a, b): its closest point c is interior
    /// and p lies on the outer side of e in both of its faces (in each face's loop, the edge test
    /// of projects_inside fails), which puts p − c in the cone of the two face normals, the normal
    /// cone at c. Vertex u: (p − u)·(v − u) <= 0 for each of its three neighbours v, which
    /// puts p − u in the normal cone at u (the separation is then the distance itself, within
    /// the rounding the margin of listed_search_limit covers). Each way the full search finds
    /// the same feature.
    static bool certified_closest(const Vec3& p, const CoreView3& other,
                                  const FeatureCandidates3::Query& query, Closest& best,
                                  double& separation) {
        const int index = query.closest >> 2;
        const Feature kind = static_cast<Feature>(query.closest & 3);
        if (kind == Feature::vertex)
            return certified_vertex(p, other, index, query, best, separation);
        if (kind == Feature::face) {
            const Vec3& n = other.face_normal[index];
            const int* loop = other.face_vertex + other.face_begin[index];
            const int count = other.face_begin[index + 1] - other.face_begin[index];
            const double h = (p - other.vertex[loop[0]]).dot(n);
            if (!(h > 0.0) || !projects_inside(other, loop, count, n, p)) return false;
            best = {h, p - h * n, n, Feature::face, index};
            separation = h;
            return true;
        }
        const auto& [e0, e1] = other.edge[index];
        const Vec3& a = other.vertex[e0];
        const Vec3& b = other.vertex[e1];
        const Vec3& n_left = other.face_normal[query.closest_adjacent[0]];
        const Vec3& n_right = other.face_normal[query.closest_adjacent[1]];
        if ((b - a).cross(p - a).dot(n_left) > 0.0 || (a - b).cross(p - b).dot(n_right) > 0.0)
            return false;
        Vec3 c;
        double s;
        const double d2 = geometry::point_segment_squared(p, a, b, c, s);
        separation = std::max((p - a).dot(n_left), (p - a).dot(n_right));
        if (!interior(s) || !(separation > 0.0)) return false;
        best = {std::sqrt(d2), c, Vec3::Zero(), Feature::edge, index};
        return true;
    }

    static bool certified_vertex(const Vec3& p, const CoreView3& other, int u,
                                 const FeatureCandidates3::Query& query, Closest& best,
                                 double& separation) {
        const Vec3& x = other.vertex[u];
        const Vec3 offset = p - x;
        for (int neighbour : query.closest_adjacent)
            if (offset.dot(other.vertex[neighbour] - x) > 0.0) return false;
        const double d2 = offset.squaredNorm();
        if (!(d2 > 0.0)) return false;
        best = {std::sqrt(d2), x, Vec3::Zero(), Feature::vertex, u};
        separation = best.distance;
        return true;
    }

    /// The pair of vertex v and its closest feature `best`, when within reach (vertex–vertex
    /// pairs from a's vertices only).
    void add_vertex_pair(int v, bool vertex_of_a, const Vec3& p, const Closest& best) {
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

    static bool projects_inside(const CoreView3& core, const int* loop, int count, const Vec3& n,
                                const Vec3& p) {
        for (int i = 0, previous = count - 1; i < count; previous = i++) {
            const Vec3& e0 = core.vertex[loop[previous]];
            const Vec3& e1 = core.vertex[loop[i]];
            if ((e1 - e0).cross(p - e0).dot(n) <= 0.0) return false;
        }
        return true;
    }

    /// Two edges whose closest points are interior to both (edges that cross, seen along the
    /// normal) and nearer than the reach: the samples of a contact patch between its vertices.
    void crossing_edge_pair(int ea, int eb) {
        const auto& [a0, a1] = a_.edge[ea];
        const auto& [b0, b1] = b_.edge[eb];
        geometry::SegmentSegmentResult r{};
        if (!crossing_edges(a_.vertex[a0], a_.vertex[a1], b_.vertex[b0], b_.vertex[b1], r) ||
            r.distance >= reach_ || r.distance <= 0.0)
            return;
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

thread_local ActiveFeatures FeatureSearch::features_a_;
thread_local ActiveFeatures FeatureSearch::features_b_;

/// The distance from p to face f of the core (geometry::point_convex_polygon).
double face_distance(const Vec3& p, const CoreView3& core, int f) {
    const int* loop = core.face_vertex + core.face_begin[f];
    const int count = core.face_begin[f + 1] - core.face_begin[f];
    return geometry::point_convex_polygon(
               p, count, [&](std::size_t i) -> const Vec3& { return core.vertex[loop[i]]; },
               core.face_normal[f])
        .distance;
}

/// The squared distance from p to edge e of the core (geometry::point_segment_squared).
double edge_distance2(const Vec3& p, const CoreView3& core, int e) {
    Vec3 c;
    double s;
    return geometry::point_segment_squared(p, core.vertex[core.edge[e][0]],
                                           core.vertex[core.edge[e][1]], c, s);
}

/// The distance between edge ea of a and edge eb of b (geometry::segment_segment).
double edge_pair_distance(const CoreView3& a, int ea, const CoreView3& b, int eb) {
    return geometry::segment_segment(a.vertex[a.edge[ea][0]], a.vertex[a.edge[ea][1]],
                                     b.vertex[b.edge[eb][0]], b.vertex[b.edge[eb][1]])
        .distance;
}

/// One query of candidate_features: the features of `other` (among the culled ones) within
/// `reach` of p, and in `distance` the nearest one's distance: p's distance to the other core
/// (its closest point lies on a culled feature when it is within reach). Returns false when
/// there are none.
bool vertex_query(const Vec3& p, const CoreView3& other, const ActiveFeatures& features,
                  double reach, std::vector<int>& ids, FeatureCandidates3::Query& query,
                  double& distance) {
    query.begin = static_cast<int>(ids.size());
    query.faces = query.edges = query.vertices = 0;
    double nearest2 = std::numeric_limits<double>::infinity();
    for (int f : features.faces) {
        const double d = face_distance(p, other, f);
        if (d < reach) {
            ids.push_back(f);
            ++query.faces;
            nearest2 = std::min(nearest2, d * d);
        }
    }
    for (int e : features.edges) {
        const double d2 = edge_distance2(p, other, e);
        if (d2 < reach * reach) {
            ids.push_back(e);
            ++query.edges;
            nearest2 = std::min(nearest2, d2);
        }
    }
    for (int u : features.vertices) {
        const double d2 = (p - other.vertex[u]).squaredNorm();
        if (d2 < reach * reach) {
            ids.push_back(u);
            ++query.vertices;
            nearest2 = std::min(nearest2, d2);
        }
    }
    distance = std::sqrt(nearest2);
    if (query.faces + query.edges + query.vertices > 0) return true;
    ids.resize(query.begin);
    return false;
}

} // namespace

std::vector<std::array<int, 3>> vertex_neighbours(int vertex_count,
                                                  const std::vector<std::array<int, 2>>& edges) {
    std::vector<std::array<int, 3>> neighbours(vertex_count, {-1, -1, -1});
    std::vector<int> count(vertex_count, 0);
    for (const auto& [v, w] : edges)
        for (const auto& [from, to] : {std::pair{v, w}, std::pair{w, v}})
            if (count[from]++ < 3) neighbours[from][count[from] - 1] = to;
    for (int v = 0; v < vertex_count; ++v)
        if (count[v] != 3) neighbours[v] = {-1, -1, -1};
    return neighbours;
}

void touching_features(const CoreView3& a, const CoreView3& b, std::vector<FeatureContact>& out) {
    FeatureSearch(a, b, out).run();
}

double listed_search_limit(double reach, double moved) {
    return moved + reach * (1.0 + kPlaneMargin);
}

void touching_features(const CoreView3& a, const CoreView3& b, FeatureCandidates3& c,
                       const CandidateRange& range, double moved,
                       std::vector<FeatureContact>& out) {
    FeatureSearch(a, b, out).run(c, range, moved);
}

void candidate_features(const CoreView3& a, const CoreView3& b, double skin,
                        FeatureCandidates3& out) {
    const double reach = a.radius + b.radius + skin;
    ActiveFeatures& fa = FeatureSearch::features_a_;
    ActiveFeatures& fb = FeatureSearch::features_b_;
    if (!FeatureSearch::culled_features(a, b, reach, fa, fb)) return;
    FeatureCandidates3::Query q;
    double distance = 0.0;
    for (int v : fa.vertices)
        if (vertex_query(a.vertex[v], b, fb, reach, out.ids, q, distance)) {
            q.vertex = v;
            q.of_a = true;
            out.queries.push_back(q);
            out.query_distance.push_back(distance);
        }
    for (int v : fb.vertices)
        if (vertex_query(b.vertex[v], a, fa, reach, out.ids, q, distance)) {
            q.vertex = v;
            q.of_a = false;
            out.queries.push_back(q);
            out.query_distance.push_back(distance);
        }
    for (int ea : fa.edges)
        for (int eb : fb.edges) {
            const double d = edge_pair_distance(a, ea, b, eb);
            if (d < reach) {
                out.edge_pairs.push_back({ea, eb});
                out.edge_pair_distance.push_back(d);
            }
        }
}

namespace {
/// Whether a feature of `other` (among the culled ones) is within `reach` of p: vertex_query's
/// tests, the cheapest first.
bool any_within(const Vec3& p, const CoreView3& other, const ActiveFeatures& features,
                double reach) {
    for (int u : features.vertices)
        if ((p - other.vertex[u]).squaredNorm() < reach * reach) return true;
    for (int e : features.edges)
        if (edge_distance2(p, other, e) < reach * reach) return true;
    for (int f : features.faces)
        if (face_distance(p, other, f) < reach) return true;
    return false;
}
} // namespace

bool has_candidate_features(const CoreView3& a, const CoreView3& b, double skin) {
    const double reach = a.radius + b.radius + skin;
    ActiveFeatures& fa = FeatureSearch::features_a_;
    ActiveFeatures& fb = FeatureSearch::features_b_;
    if (!FeatureSearch::culled_features(a, b, reach, fa, fb)) return false;
    for (int v : fa.vertices)
        if (any_within(a.vertex[v], b, fb, reach)) return true;
    for (int v : fb.vertices)
        if (any_within(b.vertex[v], a, fa, reach)) return true;
    for (int ea : fa.edges)
        for (int eb : fb.edges)
            if (edge_pair_distance(a, ea, b, eb) < reach) return true;
    return false;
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
