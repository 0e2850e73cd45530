// The per-interaction force kernels of one 3D step, templated on the law (the 3D form of
// dem/kernels.hpp): grain-pair contacts from their touching feature pairs, platen contacts
// of core vertices, bonds at shared faces.
//
// Determinism. A kernel that makes a variable number of feature pairs gives each OpenMP thread
// one contiguous chunk of its loop (ordered_chunks) and joins the threads' lists in thread
// order: the joined list is in loop order whatever the thread count. Each result the gather
// sums sits in a slot of its own (per candidate, per grain, per bond), so the forces on a
// grain are summed in the same order at 1 or 2 threads: bitwise identical runs.
#pragma once

#include "dem/face_bond3.hpp"
#include "dem/laws/contact_lanes.hpp"
#include "dem/laws/linear_spring_contact.hpp"
#include "dem/platen3.hpp"
#include "dem/polyhedron_contact.hpp"
#include "dem/state3.hpp"

#include <omp.h>

#include <algorithm>
#include <vector>

namespace thermodem::dem {

/// One thread's working lists for the feature kernels (kept between steps for their capacity).
/// Each on cache lines of its own: the threads' list headers (the vectors' end pointers, which
/// every push_back writes) must not share a line.
struct alignas(64) FeatureScratch3 {
    FeatureContacts3 out;
    std::vector<FeatureContact> features;
    std::vector<double> weights;
};

/// Runs body(begin, end, scratch) on the chunk [n t/T, n (t+1)/T) of [0, n) of each thread t
/// of T, then joins the threads' `out` lists into `joined` in thread order: each thread copies
/// its own list to its place (one thread: the list is swapped in).
template <class Body>
void ordered_chunks(int n, std::vector<FeatureScratch3>& scratch, FeatureContacts3& joined,
                    Body body) {
    scratch.resize(static_cast<std::size_t>(omp_get_max_threads()));
    for (FeatureScratch3& s : scratch)
        s.out.clear();
    std::vector<int> offset(scratch.size() + 1, 0);
#pragma omp parallel
    {
        const long t = omp_get_thread_num(), threads = omp_get_num_threads();
        FeatureScratch3& own = scratch[static_cast<std::size_t>(t)];
        body(static_cast<int>(n * t / threads), static_cast<int>(n * (t + 1) / threads), own);
        if (threads == 1) {
            std::swap(joined, own.out);
        } else {
#pragma omp barrier
#pragma omp single
            {
                for (long u = 0; u < threads; ++u)
                    offset[u + 1] = offset[u] + scratch[static_cast<std::size_t>(u)].out.size();
                joined.resize(offset[threads]);
            }
            joined.copy_in(own.out, offset[t]);
        }
    }
}

namespace detail {
inline bool feature_order(const FeatureContact& x, const FeatureContact& y) {
    return std::tie(x.kind, x.feature_a, x.feature_b) < std::tie(y.kind, y.feature_a, y.feature_b);
}

/// The springs of the previous step's contacts (sorted by key), found by a forward walk: a
/// kernel's thread asks for keys in increasing order (its grain pairs or grains in order, their
/// features sorted), so each walk goes on from the last key found; the first is found by a
/// binary search.
class SpringCursor {
  public:
    explicit SpringCursor(const FeatureContacts3& previous) : previous_(previous) {}

    /// The spring saved under `key`, or zero. Keys must come in increasing order.
    Vec3 find(const FeatureContacts3::Key& key) {
        const auto& keys = previous_.key;
        if (!started_) {
            at_ = std::lower_bound(keys.begin(), keys.end(), key);
            started_ = true;
        } else {
            while (at_ != keys.end() && *at_ < key)
                ++at_;
        }
        return at_ != keys.end() && *at_ == key ? previous_.spring[at_ - keys.begin()]
                                                : Vec3::Zero();
    }

  private:
    const FeatureContacts3& previous_;
    std::vector<FeatureContacts3::Key>::const_iterator at_{};
    bool started_ = false;
};

/// The law's force of each feature pair of one grain (or grain pair) weighted by w_k =
/// δ_k/Σδ, summed into the wrenches on a (about x_a) and, when `on_b`, on b. Feature k's
/// spring is `spring_of(k)`, the law updates it, and `record(k, spring, force)` keeps it.
template <class Law, class RelativeVelocity, class SpringOf, class Record>
void weighted_feature_forces(const std::vector<FeatureContact>& features,
                             std::vector<double>& weights, const Vec3& x_a, const Vec3* x_b,
                             const typename Law::Params& p, double m_eff, double dt,
                             RelativeVelocity relative_velocity, SpringOf spring_of, Record record,
                             Wrench3& on_a, Wrench3* on_b) {
    feature_weights(features, weights);
    for (std::size_t k = 0; k < features.size(); ++k) {
        const FeatureContact& fc = features[k];
        Vec3 spring = spring_of(k);
        const ContactKinematics<3> kin{fc.normal, fc.overlap, relative_velocity(fc.point), m_eff,
                                       dt};
        const Vec3 f = weights[k] * Law::evaluate(kin, p, spring).force;
        on_a.force += f;
        on_a.torque += (fc.point - x_a).cross(f);
        if (on_b) {
            on_b->force -= f;
            on_b->torque += (fc.point - *x_b).cross(-f);
        }
        record(k, spring, f);
    }
}

/// weighted_feature_forces for the feature pairs of one grain (or grain pair) in a list: the
/// features come sorted by key, their springs from `springs`; each is appended to `s.out`
/// under its key.
template <class Law, class RelativeVelocity>
void listed_feature_forces(FeatureScratch3& s, int grain_a, int grain_b, const Vec3& x_a,
                           const Vec3* x_b, const typename Law::Params& p, double m_eff, double dt,
                           RelativeVelocity relative_velocity, SpringCursor& springs, Wrench3& on_a,
                           Wrench3* on_b) {
    const auto key = [&](std::size_t k) {
        const FeatureContact& fc = s.features[k];
        return FeatureContacts3::Key{grain_a, grain_b, fc.kind, fc.feature_a, fc.feature_b};
    };
    weighted_feature_forces<Law>(
        s.features, s.weights, x_a, x_b, p, m_eff, dt, relative_velocity,
        [&](std::size_t k) { return springs.find(key(k)); },
        [&](std::size_t k, const Vec3& spring, const Vec3& f) {
            s.out.key.push_back(key(k));
            s.out.spring.push_back(spring);
            s.out.point.push_back(s.features[k].point);
            s.out.force.push_back(f);
        },
        on_a, on_b);
}
} // namespace detail

/// Bond k in the world frame this step (dem/face_bond3.hpp): its anchors on the two cores, its
/// normal from a to b (the mean of the two grains' rotated face normals), rest gap r_a + r_b,
/// 1/L0 and the quadrature weight A/4.
inline FaceBondState3 face_bond_state(const Grains3& g, const Bonds3& b, int k) {
    const int ia = b.grain_a[k], ib = b.grain_b[k];
    const Mat3& ra = g.rotation[ia];
    const Mat3& rb = g.rotation[ib];
    FaceBondState3 s;
    for (int q = 0; q < 4; ++q) {
        s.anchor_a[q] = g.position[ia] + ra * b.anchor_a[k][q];
        s.anchor_b[q] = g.position[ib] + rb * b.anchor_b[k][q];
    }
    s.normal = (ra * b.normal_a[k] - rb * b.normal_b[k]).normalized();
    s.rest_gap = g.radius[ia] + g.radius[ib];
    s.inverse_length0 = b.inverse_length0[k];
    s.weight = 0.25 * b.area[k];
    return s;
}

/// The reduced mass m_a m_b/(m_a + m_b) of grains a and b where the law reads it (0
/// otherwise).
template <class Law>
double effective_mass(const Grains3& g, int a, int b, const typename Law::Params& p) {
    return Law::uses_effective_mass(p) ? g.mass[a] * g.mass[b] / (g.mass[a] + g.mass[b]) : 0.0;
}

namespace detail {
/// The law's forces for four contacts side by side (dem/laws/contact_lanes.hpp), of which the
/// lanes with bit q of `touching` set are used: the law's own lane form where it has one (all
/// four lanes evaluated, the others discarded by the caller), else Law::evaluate for each
/// touching lane only (a law may assume δ > 0; the other lanes' force is zero, their history
/// left as it was).
template <class Law>
VectorLanes4 evaluate_contact_lanes(const ContactLanes4& k, const typename Law::Params& p,
                                    VectorLanes4& history, std::uint8_t touching) {
    if constexpr (requires { Law::evaluate_lanes(k, p, history); }) {
        return Law::evaluate_lanes(k, p, history);
    } else {
        VectorLanes4 force{};
        for (int q = 0; q < 4; ++q) {
            if (!((touching >> q) & 1)) continue;
            Vec3 h = history.at(q);
            const ContactKinematics<3> kin{k.normal, k.overlap[q], k.velocity.at(q),
                                           k.effective_mass, k.dt};
            force.set(q, Law::evaluate(kin, p, h).force);
            history.set(q, h);
        }
        return force;
    }
}

} // namespace detail

/// The contact of candidate grains a and b across their intact bond k, sampled at the bond's
/// four quadrature points (dem/face_bond3.hpp). At point q, with the anchors p_a,q on a's core
/// and p_b,q on b's core and n the bond normal turned to point from b toward a, the two
/// sphero-surfaces overlap by δ_q = r_a + r_b − (p_a,q − p_b,q)·n; the points with δ_q > 0
/// (not δ_q <= 0: a NaN is kept, for the guards to find) touch, at the midpoint of the two surfaces
/// along n. Each touching point's spring is kept in Bonds3::contact (a point that did not touch in
/// the last step starts from zero, as a feature pair new to a list does); the law's forces,
/// weighted by w_q = δ_q/Σδ (the sum over the touching points in the order of q), make the wrenches
/// on a and b. The bond's world-frame state is this step's (Bonds3::world: face_bond_kernel runs
/// before the contacts).
///
/// The four points are evaluated side by side (dem/laws/contact_lanes.hpp), each lane in the
/// arithmetic order of a point-by-point evaluation (the law's lane form gives evaluate()'s
/// bits), and the wrenches sum the touching points in the order of q: the bits of the feature
/// pairs' path (weighted_feature_forces) for the same points.
template <class Law>
void bonded_pair_forces(const Grains3& g, Bonds3& bonds, int k, int a, int b,
                        const typename Law::Params& p, double dt, Wrench3& on_a, Wrench3& on_b) {
    BondedFaceContacts3& bc = bonds.contact;
    const std::uint8_t touched = bc.touching[k];
    bc.touching[k] = 0;
    const FaceBondState3& bond = bonds.world[k];
    const bool same_order = bonds.grain_a[k] == a;
    ContactLanes4 lanes;
    const Vec3 n = lanes.normal = same_order ? Vec3(-bond.normal) : bond.normal;
    const double reach = g.radius[a] + g.radius[b], shift = 0.5 * (g.radius[b] - g.radius[a]);
    VectorLanes4 point;
    for (int q = 0; q < 4; ++q) {
        const Vec3& pa = same_order ? bond.anchor_a[q] : bond.anchor_b[q];
        const Vec3& pb = same_order ? bond.anchor_b[q] : bond.anchor_a[q];
        const double dx = pa.x() - pb.x(), dy = pa.y() - pb.y(), dz = pa.z() - pb.z();
        lanes.overlap[q] = reach - ((dx * n.x() + dy * n.y()) + dz * n.z());
        point.x[q] = 0.5 * (pa.x() + pb.x()) + shift * n.x();
        point.y[q] = 0.5 * (pa.y() + pb.y()) + shift * n.y();
        point.z[q] = 0.5 * (pa.z() + pb.z()) + shift * n.z();
    }
    std::uint8_t touching = 0;
    double total = 0.0; // Σδ over the touching points, in the order of q
    for (int q = 0; q < 4; ++q) {
        if (lanes.overlap[q] <= 0.0) continue;
        touching |= static_cast<std::uint8_t>(1 << q);
        total += lanes.overlap[q];
    }
    if (!touching) return;
    // v_a + ω_a × (x − x_a) − (v_b + ω_b × (x − x_b)) at each point
    const VectorLanes4 arm_a = minus_lanes(point, g.position[a]);
    const VectorLanes4 arm_b = minus_lanes(point, g.position[b]);
    const VectorLanes4 spin_a = cross_lanes(broadcast_lanes(g.angular_velocity[a]), arm_a);
    const VectorLanes4 spin_b = cross_lanes(broadcast_lanes(g.angular_velocity[b]), arm_b);
    const Vec3 &va = g.velocity[a], &vb = g.velocity[b];
    for (int q = 0; q < 4; ++q) {
        lanes.velocity.x[q] = (va.x() + spin_a.x[q]) - (vb.x() + spin_b.x[q]);
        lanes.velocity.y[q] = (va.y() + spin_a.y[q]) - (vb.y() + spin_b.y[q]);
        lanes.velocity.z[q] = (va.z() + spin_a.z[q]) - (vb.z() + spin_b.z[q]);
    }
    lanes.effective_mass = effective_mass<Law>(g, a, b, p);
    lanes.dt = dt;
    VectorLanes4 spring;
    for (int q = 0; q < 4; ++q)
        spring.set(q, (touched >> q) & 1 ? bc.spring[k][q] : Vec3(Vec3::Zero()));
    const VectorLanes4 law_force = detail::evaluate_contact_lanes<Law>(lanes, p, spring, touching);
    VectorLanes4 force;
    for (int q = 0; q < 4; ++q) {
        const double w = lanes.overlap[q] / total;
        force.x[q] = w * law_force.x[q];
        force.y[q] = w * law_force.y[q];
        force.z[q] = w * law_force.z[q];
    }
    const VectorLanes4 torque_a = cross_lanes(arm_a, force);
    const VectorLanes4 torque_b = cross_lanes(arm_b, negated_lanes(force));
    bc.touching[k] = touching;
    for (int q = 0; q < 4; ++q) {
        if (!((touching >> q) & 1)) continue;
        const Vec3 f = force.at(q);
        on_a.force += f;
        on_a.torque += torque_a.at(q);
        on_b.force -= f;
        on_b.torque += torque_b.at(q);
        bc.spring[k][q] = spring.at(q);
        bc.point[k][q] = point.at(q);
        bc.force[k][q] = f;
    }
}

/// Contacts of the candidate grain pairs. A pair with an intact bond (ContactCandidates3::bond)
/// touches across its bonded face only, at the bond's quadrature points (bonded_pair_forces,
/// their history in Bonds3::contact); any other pair whose bounding spheres overlap is searched
/// for touching feature pairs (dem/polyhedron_contact.hpp), listed in `current` with their
/// springs, found in `previous`. Each pair's force from the law, weighted by w_k = δ_k/Σδ,
/// makes the pair's wrenches. The points of a bond broken before this step are cleared.
template <class Law>
void feature_contact_kernel(const Grains3& g, Bonds3& bonds, ContactCandidates3& candidates,
                            const FeatureContacts3& previous, FeatureContacts3& current,
                            const std::vector<typename Law::Params>& params, double dt,
                            std::vector<FeatureScratch3>& scratch) {
    ordered_chunks(
        candidates.size(), scratch, current, [&](int begin, int end, FeatureScratch3& s) {
            detail::SpringCursor springs(previous);
            for (int c = begin; c < end; ++c) {
                const int a = candidates.grain_a[c], b = candidates.grain_b[c];
                const typename Law::Params& p = params[candidates.pair_params[c]];
                Wrench3 on_a, on_b;
                const int bond = candidates.bond[c];
                if (bond >= 0 && !bonds.broken[bond]) {
                    bonded_pair_forces<Law>(g, bonds, bond, a, b, p, dt, on_a, on_b);
                } else {
                    if (bond >= 0) bonds.contact.touching[bond] = 0;
                    const double reach = g.bound_radius[a] + g.bound_radius[b];
                    if ((g.position[a] - g.position[b]).squaredNorm() < reach * reach) {
                        s.features.clear();
                        touching_features(g.core(a), g.core(b), candidates.features,
                                          candidates.range[c], g.travel[a] + g.travel[b],
                                          s.features);
                        if (!s.features.empty()) {
                            std::sort(s.features.begin(), s.features.end(), detail::feature_order);
                            const auto relative = [&](const Vec3& x) {
                                return Vec3(g.point_velocity(a, x) - g.point_velocity(b, x));
                            };
                            detail::listed_feature_forces<Law>(s, a, b, g.position[a],
                                                               &g.position[b], p,
                                                               effective_mass<Law>(g, a, b, p), dt,
                                                               relative, springs, on_a, &on_b);
                        }
                    }
                }
                candidates.wrench[2 * c] = on_a;
                candidates.wrench[2 * c + 1] = on_b;
            }
        });
}

/// Platen contacts: every core vertex closer to a platen than the grain's sweep radius r is a
/// vertex–face pair (δ = r − d, normal the platen's, point midway between the platen and the
/// grain's surface, as for grain pairs), weighted
/// per grain and platen like the grain pairs. Writes each grain's platen wrench and each
/// platen's reaction (the sum of the forces on the grains, negated, in list order).
template <class Law>
void platen_kernel3(const Grains3& g, std::vector<Platen3>& platens,
                    const FeatureContacts3& previous, FeatureContacts3& current,
                    std::vector<Wrench3>& platen_wrench, double dt,
                    std::vector<FeatureScratch3>& scratch) {
    using Params = typename Law::Params;
    const int np = static_cast<int>(platens.size());
    ordered_chunks(g.size(), scratch, current, [&](int begin, int end, FeatureScratch3& s) {
        detail::SpringCursor springs(previous);
        for (int i = begin; i < end; ++i) {
            Wrench3 on;
            for (int p = 0; p < np; ++p) {
                const Platen3& platen = platens[p];
                if (platen.distance(g.position[i]) >= g.bound_radius[i]) continue;
                s.features.clear();
                const int v0 = g.vertex_begin[i];
                for (int v = v0; v < g.vertex_begin[i + 1]; ++v) {
                    const double d = platen.distance(g.world_vertex[v]);
                    if (d < g.radius[i]) // point midway between platen and sphero-surface
                        s.features.push_back(
                            {FeaturePair::vertex_face, v - v0, 0,
                             g.world_vertex[v] - 0.5 * (d + g.radius[i]) * platen.normal,
                             platen.normal, g.radius[i] - d});
                }
                if (s.features.empty()) continue;
                const Params& params = platen.contact.get<Params>();
                const auto relative = [&](const Vec3& x) {
                    return Vec3(g.point_velocity(i, x) - platen.velocity);
                };
                detail::listed_feature_forces<Law>(s, i, p, g.position[i], nullptr, params,
                                                   g.mass[i], dt, relative, springs, on, nullptr);
            }
            platen_wrench[i] = on;
        }
    });
    for (Platen3& platen : platens)
        platen.reaction = Vec3::Zero();
    for (int k = 0; k < current.size(); ++k)
        platens[current.key[k].grain_b].reaction -= current.force[k];
}

/// Bonds at shared faces: the bond law at the face's four quadrature points
/// (dem/face_bond3.hpp); each intact bond's world-frame state is kept in Bonds3::world for
/// the contacts of the same step. `just_broken[b]` is set to 1 for a bond that breaks in this step
/// (its wrenches are zero); Bonds3::tensile says how it broke.
template <class Law>
void face_bond_kernel(const Grains3& g, Bonds3& b, const std::vector<typename Law::Params>& params,
                      std::vector<std::uint8_t>& just_broken) {
    const int n = b.size();
#pragma omp parallel for schedule(static)
    for (int k = 0; k < n; ++k) {
        just_broken[k] = 0;
        if (b.broken[k]) continue;
        const int ia = b.grain_a[k], ib = b.grain_b[k];
        const FaceBondState3& s = b.world[k] = face_bond_state(g, b, k);
        const FaceBondResult3 r =
            evaluate_face_bond<Law>(s, g.position[ia], g.position[ib], params[b.pair_params[k]]);
        b.point[k] = r.point;
        b.criterion[k] = r.criterion;
        if (r.criterion > 1.0) {
            just_broken[k] = 1;
            b.tensile[k] = r.tensile;
            b.force[k].fill(Vec3::Zero());
            b.wrench[2 * k] = b.wrench[2 * k + 1] = Wrench3{};
            continue;
        }
        b.force[k] = r.force;
        b.wrench[2 * k] = r.on_a;
        b.wrench[2 * k + 1] = r.on_b;
    }
}

} // namespace thermodem::dem
