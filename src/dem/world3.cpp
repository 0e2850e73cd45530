#include "dem/world3.hpp"

#include "common/errors.hpp"
#include "dem/engine_impl.hpp"
#include "dem/rigid_motion.hpp"
#include "geometry/face_quadrature.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace thermodem::dem {

World3::World3(const specimen::Specimen3& spec, const std::vector<int>& grain_material,
               std::vector<Material> materials, const World3Config& config)
    : Engine(spec.source, spec.grains.size(), grain_material, std::move(materials), config) {
    add_grains(spec, grain_material);
    add_bonds(spec);
    update_geometry();

    double mean_bound = 0.0, mean_radius = 0.0;
    for (int g = 0; g < grains_.size(); ++g) {
        mean_bound += grains_.bound_radius[g] / grains_.size();
        mean_radius += grains_.radius[g] / grains_.size();
    }
    broad_phase_ = BroadPhase3(choose_verlet_skin(mean_bound, mean_radius));
}

void World3::add_grains(const specimen::Specimen3& spec, const std::vector<int>& grain_material) {
    Grains3& g = grains_;
    for (std::size_t i = 0; i < spec.grains.size(); ++i) {
        const specimen::GrainShape3& s = spec.grains[i];
        const Material& m = materials_[grain_material[i]];
        const std::string what = fmt::format("{}: grain {}", spec.source, i);
        double bound = 0.0;
        for (const Vec3& v : s.core.vertices) {
            g.local_vertex.push_back(v);
            bound = std::max(bound, v.norm());
        }
        g.vertex_begin.push_back(static_cast<int>(g.local_vertex.size()));
        for (std::size_t f = 0; f < s.core.faces.size(); ++f) {
            for (int v : s.core.faces[f])
                g.face_vertex.push_back(v);
            g.face_vertex_begin.push_back(static_cast<int>(g.face_vertex.size()));
            g.local_face_normal.push_back(geometry::face_normal(s.core, f));
        }
        g.face_begin.push_back(static_cast<int>(g.local_face_normal.size()));
        std::vector<std::array<int, 2>> edges;
        for (const geometry::PolyhedronEdge& e : geometry::polyhedron_edges(s.core, what)) {
            edges.push_back({e.a, e.b});
            g.edge_face.push_back({e.left, e.right});
        }
        g.edge.insert(g.edge.end(), edges.begin(), edges.end());
        g.edge_begin.push_back(static_cast<int>(g.edge.size()));
        for (const auto& n : vertex_neighbours(static_cast<int>(s.core.vertices.size()), edges))
            g.vertex_neighbours.push_back(n);

        g.position.push_back(s.centroid);
        g.velocity.push_back(Vec3::Zero());
        g.orientation.push_back(s.orientation);
        g.angular_velocity.push_back(Vec3::Zero());
        g.force.push_back(Vec3::Zero());
        g.torque.push_back(Vec3::Zero());
        g.radius.push_back(s.sweep_radius);
        g.rotation.push_back(s.orientation.toRotationMatrix());
        g.travel.push_back(0.0);
        g.mass.push_back(m.density * s.volume);
        g.inertia.push_back(m.density * s.principal_moments);
        g.bound_radius.push_back(bound + s.sweep_radius);
        g.material.push_back(grain_material[i]);
        g.dof_mask.push_back(0);
        g.prescribed_velocity.push_back(Vec3::Zero());
        g.prescribed_angular_velocity.push_back(Vec3::Zero());
    }
    g.world_vertex = g.local_vertex;
    g.world_face_normal = g.local_face_normal;
    platen_wrench_.assign(g.size(), Wrench3{});
}

// Each shared face: its quadrature points moved onto the two cores' face planes (by r_a
// against the normal, r_b along it), kept in the body frames; the rest gap is r_a + r_b.
void World3::add_bonds(const specimen::Specimen3& spec) {
    Bonds3& b = bonds_;
    for (const specimen::BondSeed3& seed : spec.bonds) {
        const int ia = seed.grain_a, ib = seed.grain_b;
        const geometry::FaceQuadrature fq = geometry::face_quadrature(seed.polygon, seed.normal);
        const Mat3& ra = grains_.rotation[ia];
        const Mat3& rb = grains_.rotation[ib];
        const Vec3& n = seed.normal;
        std::array<Vec3, 4> anchor_a, anchor_b;
        for (int q = 0; q < 4; ++q) {
            anchor_a[q] =
                ra.transpose() * (fq.point[q] - grains_.radius[ia] * n - grains_.position[ia]);
            anchor_b[q] =
                rb.transpose() * (fq.point[q] + grains_.radius[ib] * n - grains_.position[ib]);
        }
        b.grain_a.push_back(ia);
        b.grain_b.push_back(ib);
        b.anchor_a.push_back(anchor_a);
        b.anchor_b.push_back(anchor_b);
        b.normal_a.push_back(ra.transpose() * n);
        b.normal_b.push_back(-(rb.transpose() * n));
        b.area.push_back(fq.area);
        for (const Vec3& v : seed.polygon)
            b.face_point.push_back(ra.transpose() * (v - grains_.position[ia]));
        b.face_begin.push_back(static_cast<int>(b.face_point.size()));
        b.inverse_length0.push_back(1.0 / (grains_.radius[ia] + grains_.radius[ib]));
        b.pair_params.push_back(material_pair(ia, ib));
    }
    const std::size_t nb = b.grain_a.size();
    b.broken.assign(nb, 0);
    b.world.assign(nb, {});
    b.point = b.force = zero_quads(nb);
    b.criterion.assign(nb, 0.0);
    b.tensile.assign(nb, 0);
    b.wrench.assign(2 * nb, Wrench3{});
    b.contact.resize(nb);
    just_broken_.assign(nb, 0);
    bonds_intact_ = static_cast<int>(nb);
    build_bond_gather_list();
    for (int k = 0; k < static_cast<int>(nb); ++k)
        bond_of_pair_.push_back(
            {std::min(b.grain_a[k], b.grain_b[k]), std::max(b.grain_a[k], b.grain_b[k]), k});
    std::sort(bond_of_pair_.begin(), bond_of_pair_.end());
}

int World3::add_platen(Platen3 platen, int material) {
    platen.contact = contact_law_->platen(materials_.at(material).contact, platen.surface);
    platen.start_point = platen.point;
    platens_.push_back(std::move(platen));
    return static_cast<int>(platens_.size()) - 1;
}

void World3::break_bond(int b) {
    if (bonds_.broken.at(b)) return;
    bonds_.broken[b] = 1;
    bonds_.wrench[2 * b] = bonds_.wrench[2 * b + 1] = Wrench3{};
    --bonds_intact_;
    build_bond_gather_list();
    list_features_of_broken_bond(b);
}

double World3::stable_time_step(double fraction) const {
    std::vector<double> stiffness(grains_.size(), 0.0);
    double contact = 0.0, modulus = 0.0;
    for (const Material& m : materials_) {
        contact = std::max(contact, contact_law_->stiffness_bound(m.contact));
        modulus = std::max(modulus, bond_law_->modulus_bound(m.bond));
    }
    for (int b = 0; b < bonds_.size(); ++b) {
        const double k = modulus * bonds_.area[b] * bonds_.inverse_length0[b];
        stiffness[bonds_.grain_a[b]] += k;
        stiffness[bonds_.grain_b[b]] += k;
    }
    double dt = std::numeric_limits<double>::infinity();
    for (int g = 0; g < grains_.size(); ++g)
        dt = std::min(dt, fraction * std::sqrt(grains_.mass[g] / (contact + stiffness[g])));
    return dt;
}

// The 3D stages of Engine::step (dem/engine_impl.hpp). ----------------------------------------

void World3::update_geometry() {
    Grains3& g = grains_;
    const int n = g.size();
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) {
        const Mat3 r = g.orientation[i].toRotationMatrix();
        g.rotation[i] = r;
        // A rigid motion moves every point of the convex core by a convex combination of its
        // vertices' displacements: the largest of those bounds them all (the grain's travel,
        // whatever moved it: a step or an edit of its position or orientation).
        double moved2 = 0.0;
        for (int v = g.vertex_begin[i]; v < g.vertex_begin[i + 1]; ++v) {
            const Vec3 w = g.position[i] + r * g.local_vertex[v];
            moved2 = std::max(moved2, (w - g.world_vertex[v]).squaredNorm());
            g.world_vertex[v] = w;
        }
        g.travel[i] += std::sqrt(moved2);
        for (int f = g.face_begin[i]; f < g.face_begin[i + 1]; ++f)
            g.world_face_normal[f] = r * g.local_face_normal[f];
    }
}

void World3::interaction_forces() {
    bond_law_->bonds3(grains_, bonds_, bond_pairs_, just_broken_); // before the contacts
    std::swap(searched_contacts_, previous_searched_contacts_);
    contact_law_->contacts3(grains_, bonds_, candidates_, previous_searched_contacts_,
                            searched_contacts_, contact_pairs_, config_.time_step,
                            contact_scratch_);
    std::swap(platen_contacts_, previous_platen_contacts_);
    contact_law_->platens3(grains_, platens_, previous_platen_contacts_, platen_contacts_,
                           platen_wrench_, config_.time_step, platen_scratch_);
}

// The feature lists of the pairs with an intact bond are not built (with the bonded-face
// contact, they touch at the bond's points while it holds): they are most of the candidate
// pairs of a bonded specimen, and their lists most of its memory. A bond that breaks has its
// pair's list built then (list_features_of_broken_bond).
void World3::rebuild_candidates_if_needed() {
    if (!broad_phase_.needs_rebuild(grains_)) return;
    const auto intact_bond = [&](int a, int b) {
        const int k = config_.bonded_face_contact ? bond_between(a, b) : -1;
        return k >= 0 && !bonds_.broken[k];
    };
    broad_phase_.rebuild(grains_, static_cast<int>(materials_.size()), intact_bond, candidates_);
    attach_bonds_to_candidates();
    build_contact_gather_list();
}

int World3::bond_between(int a, int b) const {
    const std::array<int, 3> lowest{a, b, -1};
    const auto it = std::lower_bound(bond_of_pair_.begin(), bond_of_pair_.end(), lowest);
    return it != bond_of_pair_.end() && (*it)[0] == a && (*it)[1] == b ? (*it)[2] : -1;
}

// A bond whose pair is no candidate now has no contact (its points' history is over: they
// start from zero if the pair comes back, as a pair new to a list does).
void World3::attach_bonds_to_candidates() {
    candidates_.bond.assign(candidates_.size(), -1);
    std::vector<int>& candidate_of_bond = bonds_.contact.candidate;
    std::fill(candidate_of_bond.begin(), candidate_of_bond.end(), -1);
    if (config_.bonded_face_contact)
        for (int c = 0; c < candidates_.size(); ++c) {
            const int k = bond_between(candidates_.grain_a[c], candidates_.grain_b[c]);
            candidates_.bond[c] = k;
            if (k >= 0) candidate_of_bond[k] = c;
        }
    for (int k = 0; k < bonds_.size(); ++k)
        if (candidate_of_bond[k] < 0) bonds_.contact.touching[k] = 0;
}

// The searched list is in candidate order (its keys sorted, the candidates sorted by grain
// pair), and a candidate's contact is either searched or at its bond's points.
FeatureContacts3 World3::contacts() const {
    const FeatureContacts3& searched = searched_contacts_;
    const BondedFaceContacts3& bonded = bonds_.contact;
    FeatureContacts3 all;
    const auto append = [&](const FeatureContacts3::Key& key, const Vec3& spring, const Vec3& point,
                            const Vec3& force) {
        all.key.push_back(key);
        all.spring.push_back(spring);
        all.point.push_back(point);
        all.force.push_back(force);
    };
    int s = 0;
    for (int c = 0; c < candidates_.size(); ++c) {
        const int a = candidates_.grain_a[c], b = candidates_.grain_b[c];
        for (; s < searched.size() && searched.key[s].grain_a == a && searched.key[s].grain_b == b;
             ++s)
            append(searched.key[s], searched.spring[s], searched.point[s], searched.force[s]);
        const int k = candidates_.bond[c];
        if (k < 0 || bonded.candidate[k] != c) continue;
        for (int q = 0; q < 4; ++q)
            if ((bonded.touching[k] >> q) & 1)
                append({a, b, FeaturePair::bonded_face, q, q}, bonded.spring[k][q],
                       bonded.point[k][q], bonded.force[k][q]);
    }
    assert(s == searched.size() && "the searched contacts are in candidate order");
    return all;
}

// The list of a pair built now, at t1, after the broad phase's build at t0. A grain's travel
// only grows between builds, by at least its points' displacement each time, and stays below
// skin/2 (else a rebuild): with m1 and m the two grains' travels summed at t1 and now, their
// points have moved relative to each other by at most m − m1 <= skin − m1 since t1. A feature
// within r_a + r_b now was within r_a + r_b + skin − m1 at t1 (the reach the list is built
// with), and one at distance d1 at t1 is now at least d1 − (m − m1) away: the list keeps
// d1 + m1, which the search compares with r_a + r_b + m as it does a distance of t0.
void World3::list_features_of_broken_bond(int k) {
    const int a = std::min(bonds_.grain_a[k], bonds_.grain_b[k]);
    const int b = std::max(bonds_.grain_a[k], bonds_.grain_b[k]);
    ContactCandidates3& c = candidates_;
    const auto first = std::lower_bound(c.grain_a.begin(), c.grain_a.end(),
                                        a); // sorted by (a, b): a's pairs are contiguous
    int at = static_cast<int>(first - c.grain_a.begin());
    while (at < c.size() && c.grain_a[at] == a && c.grain_b[at] < b)
        ++at;
    if (at == c.size() || c.grain_a[at] != a || c.grain_b[at] != b || c.bond[at] != k) return;
    CandidateRange& range = c.range[at];
    if (range.query_end > range.query_begin || range.edge_end > range.edge_begin) return;
    FeatureCandidates3& f = c.features;
    const double m1 = grains_.travel[a] + grains_.travel[b];
    const std::size_t queries = f.queries.size(), edges = f.edge_pairs.size();
    candidate_features(grains_.core(a), grains_.core(b), std::max(0.0, broad_phase_.skin() - m1),
                       f);
    for (std::size_t q = queries; q < f.queries.size(); ++q)
        f.query_distance[q] += m1;
    for (std::size_t e = edges; e < f.edge_pairs.size(); ++e)
        f.edge_pair_distance[e] += m1;
    range = {static_cast<int>(queries), static_cast<int>(f.queries.size()), static_cast<int>(edges),
             static_cast<int>(f.edge_pairs.size())};
}

void World3::build_contact_gather_list() {
    contact_gather_.build(grains_.size(), [&](auto&& put) {
        for (int c = 0; c < candidates_.size(); ++c) {
            put(candidates_.grain_a[c], 2 * c);
            put(candidates_.grain_b[c], 2 * c + 1);
        }
    });
}

void World3::record_breakage() {
    bool any = false;
    for (int b = 0; b < bonds_.size(); ++b) {
        if (!just_broken_[b]) continue;
        any = true;
        bonds_.broken[b] = 1;
        --bonds_intact_;
        Vec3 centre = Vec3::Zero();
        for (const Vec3& p : bonds_.point[b])
            centre += 0.25 * p;
        const int ia = bonds_.grain_a[b], ib = bonds_.grain_b[b];
        const Vec3 normal =
            (grains_.rotation[ia] * bonds_.normal_a[b] - grains_.rotation[ib] * bonds_.normal_b[b])
                .normalized();
        std::vector<Vec3> polygon;
        for (int k = bonds_.face_begin[b]; k < bonds_.face_begin[b + 1]; ++k)
            polygon.push_back(grains_.position[ia] + grains_.rotation[ia] * bonds_.face_point[k]);
        cracks_.push_back({step_ + 1, time_ + config_.time_step, centre, normal, bonds_.area[b],
                           std::move(polygon),
                           bonds_.tensile[b] ? CrackMode::tensile : CrackMode::shear, ia, ib, b});
        list_features_of_broken_bond(b);
    }
    if (any) build_bond_gather_list();
}

// ---------------------------------------------------------------------------------------------
// Checkpoints. What a step carries to the next: the grains' motion (position, velocity,
// orientation, angular velocity), their sweep and bounding radii, the prescribed degrees of
// freedom, the world vertices and travels (the next step's travel is measured from them, and
// the travels decide the next rebuild), the broad phase (skin, rebuild count, built) with its
// candidate pairs and their feature lists, the searched contacts and platen contacts with their
// springs (found again by key), the contacts at the bonds' points with theirs (Bonds3::contact:
// which points touched, their springs), the bonds' broken flags, the platens (point, velocity), the
// cracks, the counters, the clock and the time step. Saved too, so that a restored world reads as
// the saved one did before its next step: the last step's results (grain forces and torques,
// rotations, bond points/forces/criteria/modes/wrenches, candidate wrenches, contact points and
// forces, platen reactions). Not saved: what the next step rebuilds before reading it (world face
// normals, recomputed from the rotations; the gather lists, from the candidates and bonds; the
// contact lists of the step before, the platen wrenches, just-broken flags, the bonds' world-frame
// state (Bonds3::world) and scratch lists, which the next step overwrites unread) and the set-up
// (specimen, materials, config, platens' geometry and laws), which the restoring world must share.
// ---------------------------------------------------------------------------------------------
namespace {

/// Fixed-size Eigen values (Vec3, Mat3: column-major) as consecutive doubles.
template <class T> std::vector<double> pack(const std::vector<T>& v) {
    constexpr int w = T::SizeAtCompileTime;
    std::vector<double> out;
    out.reserve(w * v.size());
    for (const T& x : v)
        out.insert(out.end(), x.data(), x.data() + w);
    return out;
}
template <class T> std::vector<T> unpack(const std::vector<double>& d) {
    constexpr int w = T::SizeAtCompileTime;
    std::vector<T> out(d.size() / w);
    for (std::size_t i = 0; i < out.size(); ++i)
        out[i] = Eigen::Map<const T>(d.data() + w * i);
    return out;
}
std::vector<double> pack(const std::vector<std::array<Vec3, 4>>& v) {
    std::vector<double> out;
    out.reserve(12 * v.size());
    for (const std::array<Vec3, 4>& a : v)
        for (const Vec3& x : a)
            out.insert(out.end(), x.data(), x.data() + 3);
    return out;
}
std::vector<std::array<Vec3, 4>> unpack_quads(const std::vector<double>& d) {
    std::vector<std::array<Vec3, 4>> out(d.size() / 12);
    for (std::size_t i = 0; i < out.size(); ++i)
        for (int q = 0; q < 4; ++q)
            out[i][q] = Eigen::Map<const Vec3>(d.data() + 12 * i + 3 * q);
    return out;
}
std::vector<double> pack(const std::vector<Eigen::Quaterniond>& v) { // (w, x, y, z)
    std::vector<double> out;
    out.reserve(4 * v.size());
    for (const Eigen::Quaterniond& q : v)
        out.insert(out.end(), {q.w(), q.x(), q.y(), q.z()});
    return out;
}
std::vector<Eigen::Quaterniond> unpack_quaternions(const std::vector<double>& d) {
    std::vector<Eigen::Quaterniond> out;
    out.reserve(d.size() / 4);
    for (std::size_t i = 0; i + 3 < d.size(); i += 4)
        out.emplace_back(d[i], d[i + 1], d[i + 2], d[i + 3]);
    return out;
}
std::vector<double> pack(const std::vector<Wrench3>& v) { // force, torque
    std::vector<double> out;
    out.reserve(6 * v.size());
    for (const Wrench3& w : v)
        out.insert(out.end(), {w.force.x(), w.force.y(), w.force.z(), w.torque.x(), w.torque.y(),
                               w.torque.z()});
    return out;
}
std::vector<Wrench3> unpack_wrenches(const std::vector<double>& d) {
    std::vector<Wrench3> out(d.size() / 6);
    for (std::size_t i = 0; i < out.size(); ++i) {
        out[i].force = Eigen::Map<const Vec3>(d.data() + 6 * i);
        out[i].torque = Eigen::Map<const Vec3>(d.data() + 6 * i + 3);
    }
    return out;
}

void save_contacts(StateSink& sink, const std::string& prefix, const FeatureContacts3& c) {
    std::vector<std::int64_t> key;
    key.reserve(5 * c.key.size());
    for (const FeatureContacts3::Key& k : c.key)
        key.insert(key.end(), {k.grain_a, k.grain_b, static_cast<std::int64_t>(k.kind), k.feature_a,
                               k.feature_b});
    sink.put(prefix + "/key", key);
    sink.put(prefix + "/spring", pack(c.spring));
    sink.put(prefix + "/point", pack(c.point));
    sink.put(prefix + "/force", pack(c.force));
}

/// Reads through a StateSource and checks every length itself (whatever the source checks).
class StateReader {
  public:
    explicit StateReader(StateSource& source) : source_(source) {}

    std::vector<double> reals(const std::string& name, long expected = -1, long multiple = 1) {
        std::vector<double> v = source_.doubles(name, expected);
        check(name, static_cast<long>(v.size()), expected, multiple);
        return v;
    }
    std::vector<std::int64_t> integers(const std::string& name, long expected = -1,
                                       long multiple = 1) {
        std::vector<std::int64_t> v = source_.integers(name, expected);
        check(name, static_cast<long>(v.size()), expected, multiple);
        return v;
    }
    /// `count` values of a fixed-size Eigen type.
    template <class T> std::vector<T> eigen(const std::string& name, long count) {
        return unpack<T>(reals(name, count * T::SizeAtCompileTime));
    }

  private:
    static void check(const std::string& name, long size, long expected, long multiple) {
        if (expected >= 0 && size != expected)
            throw InputError(fmt::format("3D world state: '{}' has {} values, this world needs "
                                         "{} (saved from another specimen?)",
                                         name, size, expected));
        if (size % multiple != 0)
            throw InputError(fmt::format("3D world state: '{}' has {} values, not a multiple "
                                         "of {}",
                                         name, size, multiple));
    }
    StateSource& source_;
};

[[noreturn]] void inconsistent(const std::string& what) {
    throw InputError(fmt::format("3D world state: {} (a damaged or foreign checkpoint)", what));
}

FeatureContacts3 read_contacts(StateReader& in, const std::string& prefix, int grains, int others) {
    const std::vector<std::int64_t> key = in.integers(prefix + "/key", -1, 5);
    const long n = static_cast<long>(key.size() / 5);
    FeatureContacts3 c;
    for (long k = 0; k < n; ++k) {
        const std::int64_t* e = key.data() + 5 * k;
        if (e[0] < 0 || e[0] >= grains || e[1] < 0 || e[1] >= others || e[2] < 0 ||
            e[2] > static_cast<std::int64_t>(FeaturePair::bonded_face))
            inconsistent(
                fmt::format("'{}/key' {} names no grain, platen or feature pair", prefix, k));
        c.key.push_back({static_cast<int>(e[0]), static_cast<int>(e[1]),
                         static_cast<FeaturePair>(e[2]), static_cast<int>(e[3]),
                         static_cast<int>(e[4])});
    }
    c.spring = in.eigen<Vec3>(prefix + "/spring", n);
    c.point = in.eigen<Vec3>(prefix + "/point", n);
    c.force = in.eigen<Vec3>(prefix + "/force", n);
    return c;
}

/// The saved searched contacts are what a step makes: sorted by key, each of a candidate
/// pair, none at a bond's points (those are Bonds3::contact's).
void check_searched_contacts(const FeatureContacts3& contacts, const ContactCandidates3& c) {
    int at = 0; // the candidate of the key, found by a forward walk (both are sorted)
    for (int k = 0; k < contacts.size(); ++k) {
        const FeatureContacts3::Key& key = contacts.key[k];
        if (k > 0 && !(contacts.key[k - 1] < key))
            inconsistent(fmt::format("its contacts are not sorted by key (contact {})", k));
        if (key.kind == FeaturePair::bonded_face)
            inconsistent(fmt::format("contact {} is at a bond's point in the searched list", k));
        while (at < c.size() &&
               std::pair(c.grain_a[at], c.grain_b[at]) < std::pair(key.grain_a, key.grain_b))
            ++at;
        if (at == c.size() || c.grain_a[at] != key.grain_a || c.grain_b[at] != key.grain_b)
            inconsistent(fmt::format("contact {} is of grains {} and {}, not a candidate pair", k,
                                     key.grain_a, key.grain_b));
    }
}

} // namespace

void World3::save(StateSink& sink) const {
    const Grains3& g = grains_;
    sink.put("world3/sizes",
             std::vector<std::int64_t>{g.size(), static_cast<std::int64_t>(g.local_vertex.size()),
                                       static_cast<std::int64_t>(g.local_face_normal.size()),
                                       static_cast<std::int64_t>(g.edge.size()), bonds_.size(),
                                       static_cast<std::int64_t>(bonds_.face_point.size()),
                                       static_cast<std::int64_t>(platens_.size())});
    // checked on restore: the same specimen and materials
    sink.put("grains3/material", widen(g.material));
    sink.put("grains3/mass", g.mass);
    sink.put("grains3/position", pack(g.position));
    sink.put("grains3/velocity", pack(g.velocity));
    sink.put("grains3/orientation", pack(g.orientation));
    sink.put("grains3/angular_velocity", pack(g.angular_velocity));
    sink.put("grains3/force", pack(g.force));
    sink.put("grains3/torque", pack(g.torque));
    sink.put("grains3/radius", g.radius);
    sink.put("grains3/bound_radius", g.bound_radius);
    sink.put("grains3/rotation", pack(g.rotation));
    sink.put("grains3/travel", g.travel);
    sink.put("grains3/world_vertex", pack(g.world_vertex));
    sink.put("grains3/dof_mask", widen(g.dof_mask));
    sink.put("grains3/prescribed_velocity", pack(g.prescribed_velocity));
    sink.put("grains3/prescribed_angular_velocity", pack(g.prescribed_angular_velocity));

    sink.put("bonds3/broken", widen(bonds_.broken));
    sink.put("bonds3/tensile", widen(bonds_.tensile));
    sink.put("bonds3/criterion", bonds_.criterion);
    sink.put("bonds3/point", pack(bonds_.point));
    sink.put("bonds3/force", pack(bonds_.force));
    sink.put("bonds3/wrench", pack(bonds_.wrench));

    const ContactCandidates3& c = candidates_;
    std::vector<std::int64_t> pairs, queries, edge_pairs;
    for (int k = 0; k < c.size(); ++k) {
        const CandidateRange& r = c.range[k];
        pairs.insert(pairs.end(), {c.grain_a[k], c.grain_b[k], c.pair_params[k], r.query_begin,
                                   r.query_end, r.edge_begin, r.edge_end});
    }
    for (const FeatureCandidates3::Query& q : c.features.queries)
        queries.insert(queries.end(),
                       {q.vertex, q.of_a ? 1 : 0, q.begin, q.faces, q.edges, q.vertices});
    for (const std::array<int, 2>& e : c.features.edge_pairs)
        edge_pairs.insert(edge_pairs.end(), {e[0], e[1]});
    sink.put("candidates3/pairs", pairs);
    sink.put("candidates3/queries", queries);
    sink.put("candidates3/ids", widen(c.features.ids));
    sink.put("candidates3/query_distance", c.features.query_distance);
    sink.put("candidates3/edge_pairs", edge_pairs);
    sink.put("candidates3/edge_pair_distance", c.features.edge_pair_distance);
    sink.put("candidates3/wrench", pack(c.wrench));

    save_contacts(sink, "contacts3", searched_contacts_);
    sink.put("bonded_contacts3/touching", widen(bonds_.contact.touching));
    sink.put("bonded_contacts3/spring", pack(bonds_.contact.spring));
    sink.put("bonded_contacts3/point", pack(bonds_.contact.point));
    sink.put("bonded_contacts3/force", pack(bonds_.contact.force));
    save_contacts(sink, "platen_contacts3", platen_contacts_);
    std::vector<Vec3> platen_point, platen_velocity, platen_reaction;
    for (const Platen3& p : platens_) {
        platen_point.push_back(p.point);
        platen_velocity.push_back(p.velocity);
        platen_reaction.push_back(p.reaction);
    }
    sink.put("platens3/point", pack(platen_point));
    sink.put("platens3/velocity", pack(platen_velocity));
    sink.put("platens3/reaction", pack(platen_reaction));

    std::vector<std::int64_t> crack_int, polygon_begin{0};
    std::vector<double> crack_real;
    std::vector<Vec3> polygon;
    for (const Crack3& k : cracks_) {
        crack_int.insert(crack_int.end(),
                         {k.step, static_cast<std::int64_t>(k.mode), k.grain_a, k.grain_b, k.bond});
        crack_real.insert(crack_real.end(), {k.time, k.position.x(), k.position.y(), k.position.z(),
                                             k.normal.x(), k.normal.y(), k.normal.z(), k.area});
        polygon.insert(polygon.end(), k.polygon.begin(), k.polygon.end());
        polygon_begin.push_back(static_cast<std::int64_t>(polygon.size()));
    }
    sink.put("cracks3/integers", crack_int);
    sink.put("cracks3/reals", crack_real);
    sink.put("cracks3/polygon_begin", polygon_begin);
    sink.put("cracks3/polygon", pack(polygon));

    broad_phase_.save(sink);
    sink.put("world3/counters", std::vector<std::int64_t>{step_, bonds_intact_});
    sink.put("world3/time", std::vector<double>{time_, config_.time_step});
    sink.put("world3/guard", guard_.state());
}

void World3::restore(StateSource& source) {
    StateReader in(source);
    const Grains3& here = grains_;
    const long n = here.size();
    const std::vector<std::int64_t> sizes = in.integers("world3/sizes", 7);
    const std::array<std::int64_t, 7> expected{
        n,
        static_cast<std::int64_t>(here.local_vertex.size()),
        static_cast<std::int64_t>(here.local_face_normal.size()),
        static_cast<std::int64_t>(here.edge.size()),
        bonds_.size(),
        static_cast<std::int64_t>(bonds_.face_point.size()),
        static_cast<std::int64_t>(platens_.size())};
    const char* const what[7] = {"grains", "core vertices",      "core faces", "core edges",
                                 "bonds",  "bonded-face points", "platens"};
    for (int k = 0; k < 7; ++k)
        if (sizes[k] != expected[k])
            throw InputError(fmt::format("3D world state: it has {} {}, this world has {}: it "
                                         "was saved from another specimen (or set-up)",
                                         sizes[k], what[k], expected[k]));
    const std::vector<std::int64_t> material = in.integers("grains3/material", n);
    const std::vector<double> mass = in.reals("grains3/mass", n);
    for (long i = 0; i < n; ++i) {
        if (material[i] != here.material[i])
            throw InputError(fmt::format("3D world state: grain {} is of material {} there and "
                                         "{} here (another specimen or material assignment)",
                                         i, material[i], here.material[i]));
        if (mass[i] != here.mass[i])
            throw InputError(fmt::format("3D world state: grain {} has mass {} there and {} here "
                                         "(another specimen or density)",
                                         i, mass[i], here.mass[i]));
    }

    // Everything is read and checked into copies first: a throw leaves this world as it was.
    Grains3 g = grains_;
    const long nv = static_cast<long>(g.local_vertex.size());
    g.position = in.eigen<Vec3>("grains3/position", n);
    g.velocity = in.eigen<Vec3>("grains3/velocity", n);
    g.orientation = unpack_quaternions(in.reals("grains3/orientation", 4 * n));
    g.angular_velocity = in.eigen<Vec3>("grains3/angular_velocity", n);
    g.force = in.eigen<Vec3>("grains3/force", n);
    g.torque = in.eigen<Vec3>("grains3/torque", n);
    g.radius = in.reals("grains3/radius", n);
    g.bound_radius = in.reals("grains3/bound_radius", n);
    g.rotation = in.eigen<Mat3>("grains3/rotation", n);
    g.travel = in.reals("grains3/travel", n);
    g.world_vertex = in.eigen<Vec3>("grains3/world_vertex", nv);
    g.dof_mask = narrow<std::uint8_t>(in.integers("grains3/dof_mask", n));
    g.prescribed_velocity = in.eigen<Vec3>("grains3/prescribed_velocity", n);
    g.prescribed_angular_velocity = in.eigen<Vec3>("grains3/prescribed_angular_velocity", n);
    for (int i = 0; i < g.size(); ++i)
        for (int f = g.face_begin[i]; f < g.face_begin[i + 1]; ++f)
            g.world_face_normal[f] = g.rotation[i] * g.local_face_normal[f];

    Bonds3 b = bonds_;
    const long nb = b.size();
    b.broken = narrow<std::uint8_t>(in.integers("bonds3/broken", nb));
    b.tensile = narrow<std::uint8_t>(in.integers("bonds3/tensile", nb));
    b.criterion = in.reals("bonds3/criterion", nb);
    b.point = unpack_quads(in.reals("bonds3/point", 12 * nb));
    b.force = unpack_quads(in.reals("bonds3/force", 12 * nb));
    b.wrench = unpack_wrenches(in.reals("bonds3/wrench", 12 * nb));
    const std::vector<std::int64_t> touching = in.integers("bonded_contacts3/touching", nb);
    for (long k = 0; k < nb; ++k)
        if (touching[k] < 0 || touching[k] > 0xF)
            inconsistent(fmt::format("bond {} has touching points {}: a bond has four (bits 0 "
                                     "to 3, 0 to 15)",
                                     k, touching[k]));
    b.contact.touching = narrow<std::uint8_t>(touching);
    b.contact.spring = unpack_quads(in.reals("bonded_contacts3/spring", 12 * nb));
    b.contact.point = unpack_quads(in.reals("bonded_contacts3/point", 12 * nb));
    b.contact.force = unpack_quads(in.reals("bonded_contacts3/force", 12 * nb));

    ContactCandidates3 c;
    const std::vector<std::int64_t> pairs = in.integers("candidates3/pairs", -1, 7);
    const std::vector<std::int64_t> queries = in.integers("candidates3/queries", -1, 6);
    c.features.ids = narrow<int>(in.integers("candidates3/ids"));
    const std::vector<std::int64_t> edge_pairs = in.integers("candidates3/edge_pairs", -1, 2);
    const long nq = static_cast<long>(queries.size() / 6);
    const long ne = static_cast<long>(edge_pairs.size() / 2);
    const long nids = static_cast<long>(c.features.ids.size());
    for (long k = 0; k < nq; ++k) {
        const std::int64_t* e = queries.data() + 6 * k;
        if (e[2] < 0 || e[3] < 0 || e[4] < 0 || e[5] < 0 || e[2] + e[3] + e[4] + e[5] > nids)
            inconsistent(fmt::format("candidate query {} reaches past the feature ids", k));
        c.features.queries.push_back({static_cast<int>(e[0]), e[1] != 0, static_cast<int>(e[2]),
                                      static_cast<int>(e[3]), static_cast<int>(e[4]),
                                      static_cast<int>(e[5])});
    }
    for (long k = 0; k < ne; ++k)
        c.features.edge_pairs.push_back(
            {static_cast<int>(edge_pairs[2 * k]), static_cast<int>(edge_pairs[2 * k + 1])});
    c.features.query_distance = in.reals("candidates3/query_distance", nq);
    c.features.edge_pair_distance = in.reals("candidates3/edge_pair_distance", ne);
    for (std::size_t k = 0; k < pairs.size(); k += 7) {
        const std::int64_t* e = pairs.data() + k;
        if (e[0] < 0 || e[0] >= e[1] || e[1] >= n || e[3] < 0 || e[3] > e[4] || e[4] > nq ||
            e[5] < 0 || e[5] > e[6] || e[6] > ne)
            inconsistent(fmt::format("candidate pair {} is out of range", k / 7));
        c.grain_a.push_back(static_cast<int>(e[0]));
        c.grain_b.push_back(static_cast<int>(e[1]));
        c.pair_params.push_back(static_cast<int>(e[2]));
        c.range.push_back({static_cast<int>(e[3]), static_cast<int>(e[4]), static_cast<int>(e[5]),
                           static_cast<int>(e[6])});
    }
    c.wrench = unpack_wrenches(in.reals("candidates3/wrench", 12L * c.size()));
    for (int k = 1; k < c.size(); ++k)
        if (std::pair(c.grain_a[k - 1], c.grain_b[k - 1]) >= std::pair(c.grain_a[k], c.grain_b[k]))
            inconsistent(fmt::format("its candidate pairs are not sorted (pair {})", k));

    const int np = static_cast<int>(platens_.size());
    FeatureContacts3 contacts =
        read_contacts(in, "contacts3", static_cast<int>(n), static_cast<int>(n));
    FeatureContacts3 platen_contacts =
        read_contacts(in, "platen_contacts3", static_cast<int>(n), np);
    check_searched_contacts(contacts, c);
    const std::vector<Vec3> platen_point = in.eigen<Vec3>("platens3/point", np);
    const std::vector<Vec3> platen_velocity = in.eigen<Vec3>("platens3/velocity", np);
    const std::vector<Vec3> platen_reaction = in.eigen<Vec3>("platens3/reaction", np);

    const std::vector<std::int64_t> ci = in.integers("cracks3/integers", -1, 5);
    const long nk = static_cast<long>(ci.size() / 5);
    const std::vector<double> cr = in.reals("cracks3/reals", 8 * nk);
    const std::vector<std::int64_t> polygon_begin = in.integers("cracks3/polygon_begin", nk + 1);
    if (polygon_begin.front() != 0 || polygon_begin.back() < 0)
        inconsistent("its crack polygons do not start at 0");
    const std::vector<double> polygon = in.reals("cracks3/polygon", 3 * polygon_begin.back());
    std::vector<Crack3> cracks;
    for (long k = 0; k < nk; ++k) {
        const std::int64_t* e = ci.data() + 5 * k;
        const double* r = cr.data() + 8 * k;
        if (e[1] < 0 || e[1] > 1 || e[2] < 0 || e[2] >= n || e[3] < 0 || e[3] >= n || e[4] < 0 ||
            e[4] >= nb || polygon_begin[k] < 0 || polygon_begin[k] > polygon_begin[k + 1])
            inconsistent(fmt::format("crack {} is out of range", k));
        Crack3 crack{e[0],
                     r[0],
                     Vec3(r[1], r[2], r[3]),
                     Vec3(r[4], r[5], r[6]),
                     r[7],
                     {},
                     static_cast<CrackMode>(e[1]),
                     static_cast<int>(e[2]),
                     static_cast<int>(e[3]),
                     static_cast<int>(e[4])};
        for (std::int64_t p = polygon_begin[k]; p < polygon_begin[k + 1]; ++p)
            crack.polygon.emplace_back(polygon[3 * p], polygon[3 * p + 1], polygon[3 * p + 2]);
        cracks.push_back(std::move(crack));
    }

    BroadPhase3 broad_phase = broad_phase_;
    broad_phase.restore(source);
    const std::vector<std::int64_t> counters = in.integers("world3/counters", 2);
    const std::vector<double> time = in.reals("world3/time", 2);
    const std::vector<double> guard = in.reals("world3/guard", 2);
    if (counters[1] != std::count(b.broken.begin(), b.broken.end(), 0))
        inconsistent("its count of intact bonds is not that of its broken flags");

    // --- commit ---------------------------------------------------------------------------
    grains_ = std::move(g);
    bonds_ = std::move(b);
    candidates_ = std::move(c);
    searched_contacts_ = std::move(contacts);
    platen_contacts_ = std::move(platen_contacts);
    previous_searched_contacts_.clear();
    previous_platen_contacts_.clear();
    for (int p = 0; p < np; ++p) {
        platens_[p].point = platen_point[p];
        platens_[p].velocity = platen_velocity[p];
        platens_[p].reaction = platen_reaction[p];
    }
    cracks_ = std::move(cracks);
    broad_phase_ = broad_phase;
    config_.verlet_skin = broad_phase_.skin(); // the skin the saved feature lists were built for
    step_ = counters[0];
    bonds_intact_ = static_cast<int>(counters[1]);
    time_ = time[0];
    config_.time_step = time[1];
    guard_.set_state(guard);
    std::fill(just_broken_.begin(), just_broken_.end(), 0);
    attach_bonds_to_candidates();
    build_contact_gather_list();
    build_bond_gather_list();
}

template class Engine<World3, WorldTypes3>;

} // namespace thermodem::dem
