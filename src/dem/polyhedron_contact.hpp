// Contact between two sphero-polyhedra (3D): the touching feature pairs of their cores and how
// their forces make one contact.
//
// Feature pairs. Two convex cores A and B at distance d apart touch, as sphero-polyhedra, where
// d < r_a + r_b. As in 2D, every core vertex of either grain finds the closest point of the
// other core (the nearest of: its projection onto a face it lies in front of and inside,
// the closest interior point of an edge, a vertex): a vertex–face, vertex–edge or
// vertex–vertex pair (face–vertex, edge–vertex from b's vertices; vertex–vertex from a's only,
// as b's vertex would find the same pair). Between the vertices of a patch, edges cross: every
// two edges whose closest points are interior to both and nearer than r_a + r_b are an
// edge–edge pair. The normal n points from B toward A (the face normal, or
// (c_a − c_b)/|c_a − c_b|) and the overlap is δ = r_a + r_b − d. A vertex inside the other core
// gives no pair (World3 has no guard for it yet: the pair is lost silently). Before the search, a
// slab test along the line between the two cores' vertex means skips the vertices and edges that
// cannot be within r_a + r_b of the other core (exact: it drops no pair), and a pair separated
// along that line by more than r_a + r_b is found apart at once.
//
// One contact per grain pair. Two convex sphero-polyhedra overlap in one convex patch, and the
// feature pairs only sample it: a cube flat on a face touches by 4 vertex–face pairs when
// aligned with a larger face and by 4 face–vertex plus 8 edge–edge pairs when turned 45° on an
// equal face. Summing the law's force of every pair (MechSys) makes the contact stiffness
// depend on that count. Here each pair's force (the contact law at its own overlap δ_k, with its
// own tangential spring) is weighted by w_k = δ_k/Σ_j δ_j, so the pair's total normal force is
// K_n Σδ_k²/Σδ_k: K_n δ for a flat patch whatever the number of pairs (a uniform δ), K_n δ for a
// single corner, continuous when a pair starts or stops touching (it enters with δ = 0), and
// applied nearer the deeper pairs, so a tilted face feels a restoring moment.
#pragma once

#include "common/vec.hpp"

#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <vector>

namespace thermodem::dem {

/// One grain's core as the 3D contact search reads it: world-frame vertices, faces (CSR of
/// local vertex indices, counter-clockwise seen from outside) with unit outward normals, edges.
struct CoreView3 {
    const Vec3* vertex;
    int vertex_count;
    const int* face_begin; ///< size face_count + 1
    const int* face_vertex;
    const Vec3* face_normal;
    int face_count;
    const std::array<int, 2>* edge;
    int edge_count;
    double radius; ///< sweep radius r (m)
    /// Per edge (a, b): the face whose loop runs a → b, then the one whose loop runs b → a
    /// (geometry::PolyhedronEdge's left and right). Null: the search certifies no edge
    /// (FeatureCandidates3::Query::closest).
    const std::array<int, 2>* edge_face = nullptr;
    /// Per vertex: its three neighbours (the other ends of its edges), or −1s when it has more
    /// than three edges (vertex_neighbours). Null: the search certifies no vertex.
    const std::array<int, 3>* vertex_neighbours = nullptr;
};

/// Per vertex of a core with `vertex_count` vertices and these edges: its three neighbours, or
/// −1s for a vertex with more than three edges (CoreView3::vertex_neighbours).
std::vector<std::array<int, 3>> vertex_neighbours(int vertex_count,
                                                  const std::vector<std::array<int, 2>>& edges);

enum class FeaturePair : std::uint8_t {
    vertex_face,
    face_vertex,
    edge_edge,
    vertex_edge,
    edge_vertex,
    vertex_vertex,
    /// A quadrature point of an intact bond's face (feature_a = feature_b = the point's
    /// index 0–3): the contact of two bonded grains while their bond holds (kernels3.hpp).
    bonded_face
};

struct FeatureContact {
    FeaturePair kind;
    int feature_a;  ///< vertex, edge or face index of grain a (local); a bond's point index
    int feature_b;  ///< of grain b
    Vec3 point;     ///< midway between the two sphero-surfaces along the normal (m)
    Vec3 normal;    ///< unit, from b toward a: the direction of the force on a
    double overlap; ///< δ = r_a + r_b − d > 0 (m)
};

/// Appends the touching feature pairs of a and b to `out`, in a fixed order (a's vertices, b's
/// vertices, then edge pairs by index).
void touching_features(const CoreView3& a, const CoreView3& b, std::vector<FeatureContact>& out);

/// The features of two cores that can touch while neither grain's points move by more than
/// skin/2 (a feature-level Verlet list, built with the broad phase): per core vertex within
/// r_a + r_b + skin of the other core, the other's faces, edges and vertices within that reach
/// (a query), and the edge pairs within it. Searching only these finds the same closest
/// features, and so the same pairs, as touching_features: a feature within r_a + r_b now was
/// within r_a + r_b + skin when the lists were built.
///
/// Each query and edge pair also keeps a bound D of its distance: at the build, the vertex's
/// distance to the other core or the edges' distance. No point of a core moves farther than its
/// grain's travel (RigidBodies::travel, reset at the build), so a distance d measured when the
/// two travels summed to m1 has shrunk by at most m − m1 when they sum to m: with D = d + m1,
/// a query or edge pair whose D exceeds r_a + r_b + m cannot touch and is skipped without
/// reading its geometry (exact: it gives no pair now). Each search of one raises its D to the
/// lower bound of its distance that the search found plus the travels then, when that is more
/// (a vertex's height over the other core's face planes, two edges' bounding-box gap): a near
/// miss is skipped again until the grains have moved by its gap, as the 2D contact kernel
/// skips its pairs found apart. In a slowly loaded specimen, most of the lists are such near
/// misses.
struct FeatureCandidates3 {
    struct Query {
        int vertex; ///< of grain a when of_a, else of grain b
        bool of_a;
        int begin; ///< its features: faces, then edges, then vertices, at ids[begin...]
        int faces, edges, vertices;
        /// The other core's feature that held the vertex's closest point at its last search:
        /// 4f for face f, 4e + 1 for edge e, 4u + 2 for vertex u; −1 when none is kept (not
        /// searched yet, nothing found, or a vertex with more than three edges). The next
        /// search tests it first (a certificate, as the 2D kernel walks from its last edge):
        /// the closest point is that face's projection when the vertex lies in front of the
        /// face and projects inside it; that edge's closest point when it is interior and the
        /// vertex lies outside both faces of the edge across it; that vertex when the vertex's
        /// offset from it makes no acute angle with any of its edges (p − c in the normal cone
        /// at c, each time); then no other feature is nearer and the search stops. The pairs
        /// do not depend on it. The distance bound a search raises may (a certified vertex
        /// raises it to its distance, the full search to its largest face height; either is a
        /// lower bound, and the bounds only decide what is skipped, exactly). A checkpoint
        /// does not keep it, so a restored world's bounds can differ in their bits from the
        /// original's until the next rebuild of the lists, its pairs and results not.
        int closest = -1;
        /// Of a closest edge its two faces (CoreView3::edge_face), of a closest vertex its
        /// three neighbours, kept here so that the test reads no other array.
        std::array<int, 3> closest_adjacent{-1, -1, -1};
    };
    std::vector<Query> queries;
    std::vector<double> query_distance; ///< per query: D of its vertex to the core (m)
    std::vector<int> ids;
    std::vector<std::array<int, 2>> edge_pairs; ///< (edge of a, edge of b)
    std::vector<double> edge_pair_distance;     ///< per edge pair: D of the edges (m)

    void clear() {
        queries.clear();
        query_distance.clear();
        ids.clear();
        edge_pairs.clear();
        edge_pair_distance.clear();
    }
};

/// Appends the candidates of a and b for the reach r_a + r_b + skin to `out` (queries in the
/// order of touching_features: a's vertices, then b's; edge pairs by index).
void candidate_features(const CoreView3& a, const CoreView3& b, double skin,
                        FeatureCandidates3& out);

/// Whether candidate_features(a, b, skin, ...) would list anything (the same tests, stopped at
/// the first feature within reach): the pair is a candidate.
bool has_candidate_features(const CoreView3& a, const CoreView3& b, double skin);

/// A grain pair's part of a FeatureCandidates3: queries[query_begin, query_end), edge_pairs
/// [edge_begin, edge_end).
struct CandidateRange {
    int query_begin, query_end, edge_begin, edge_end;
};

/// The build distance beyond which touching_features skips a listed query or edge pair of two
/// cores `moved` (m) apart from their build positions at most: reach + moved, reach = r_a + r_b,
/// with the margin of the plane rejections (the search would round the distance of such a pair
/// to no less than reach).
double listed_search_limit(double reach, double moved);

/// touching_features restricted to the candidates: the same pairs in the same order while the
/// candidates are valid. `moved` (m) bounds how far the two cores' points have moved since the
/// build (travel_a + travel_b): the queries and edge pairs it cannot have brought within reach
/// are skipped, and the bounds of those searched raised (FeatureCandidates3).
void touching_features(const CoreView3& a, const CoreView3& b, FeatureCandidates3& c,
                       const CandidateRange& range, double moved, std::vector<FeatureContact>& out);

/// The weights w_k = δ_k/Σ_j δ_j of the feature pairs of one grain pair (see above).
void feature_weights(const std::vector<FeatureContact>& features, std::vector<double>& weights);

} // namespace thermodem::dem
