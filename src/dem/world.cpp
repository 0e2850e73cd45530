#include "dem/world.hpp"

#include "common/errors.hpp"
#include "dem/engine_impl.hpp"
#include "dem/rigid_motion.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>

namespace thermodem::dem {

World::World(const specimen::Specimen& spec, const std::vector<int>& grain_material,
             std::vector<Material> materials, const WorldConfig& config)
    : Engine(spec.source, spec.grains.size(), grain_material, std::move(materials), config),
      broad_phase_(0.0) {
    platen_params_ = contact_law_->platen_table(platens_); // none yet

    const int n = static_cast<int>(spec.grains.size());
    const double t = config_.thickness;
    double mean_bound = 0.0, mean_radius = 0.0;
    for (int g = 0; g < n; ++g) {
        const specimen::GrainShape& s = spec.grains[g];
        const Material& m = materials_[grain_material[g]];
        double bound = 0.0;
        const int nv = static_cast<int>(s.core.size());
        for (int k = 0; k < nv; ++k) {
            const Vec2& v = s.core[k];
            grains_.local_vertex.push_back(v);
            grains_.edge_inverse_length.push_back(1.0 / (s.core[(k + 1) % nv] - v).norm());
            bound = std::max(bound, v.norm());
        }
        grains_.vertex_begin.push_back(static_cast<int>(grains_.local_vertex.size()));
        grains_.position.push_back(s.centroid);
        grains_.velocity.push_back(Vec2::Zero());
        grains_.orientation.push_back(0.0);
        grains_.angular_velocity.push_back(0.0);
        grains_.force.push_back(Vec2::Zero());
        grains_.torque.push_back(0.0);
        grains_.radius.push_back(s.sweep_radius);
        grains_.radius0.push_back(s.sweep_radius);
        grains_.mass.push_back(m.density * t * s.area);
        grains_.inertia.push_back(m.density * t * s.polar_moment);
        grains_.area.push_back(s.area);
        grains_.cell_area.push_back(s.cell_area);
        grains_.char_length.push_back(s.characteristic_length);
        grains_.bound_radius.push_back(bound);
        grains_.material.push_back(grain_material[g]);
        grains_.dof_mask.push_back(kFree);
        grains_.prescribed_velocity.push_back(Vec2::Zero());
        grains_.prescribed_angular_velocity.push_back(0.0);
        mean_bound += bound / n;
        mean_radius += s.sweep_radius / n;
    }
    grains_.local_vertex0 = grains_.local_vertex;
    grains_.edge_inverse_length0 = grains_.edge_inverse_length;
    grains_.bound_radius0 = grains_.bound_radius;
    grains_.inertia0 = grains_.inertia;
    grains_.scale.assign(grains_.size(), 1.0);
    grains_.world_vertex = grains_.local_vertex;
    grains_.rotation.assign(grains_.size(), Vec2(1.0, 0.0));
    grains_.travel.assign(grains_.size(), 0.0);
    update_geometry(); // angle 0: body frame + centre, valid before the first step

    const double gauss = 0.5 / std::sqrt(3.0); // Gauss points at s = ±L/(2√3) from the midpoint
    for (const specimen::BondSeed& seed : spec.bonds) {
        const int a = seed.grain_a, b = seed.grain_b;
        const Vec2 face = seed.p1 - seed.p0;
        const Vec2 mid = 0.5 * (seed.p0 + seed.p1);
        Vec2 normal = perp(face).normalized();
        if (normal.dot(grains_.position[b] - grains_.position[a]) < 0.0) normal = -normal;
        std::array<Vec2, 2> anchor_a, anchor_b;
        for (int q = 0; q < 2; ++q) {
            const Vec2 g = mid + (q == 0 ? -gauss : gauss) * face;
            anchor_a[q] = g - grains_.radius[a] * normal - grains_.position[a];
            anchor_b[q] = g + grains_.radius[b] * normal - grains_.position[b];
        }
        bonds_.grain_a.push_back(a);
        bonds_.grain_b.push_back(b);
        bonds_.anchor_a.push_back(anchor_a);
        bonds_.anchor_b.push_back(anchor_b);
        bonds_.anchor0_a.push_back(anchor_a);
        bonds_.anchor0_b.push_back(anchor_b);
        bonds_.normal_a.push_back(normal);
        bonds_.normal_b.push_back(-normal);
        bonds_.area.push_back(face.norm() * t);
        bonds_.length0.push_back(grains_.radius[a] + grains_.radius[b]);
        bonds_.inverse_length0.push_back(1.0 / bonds_.length0.back());
        bonds_.pair_params.push_back(material_pair(a, b));
    }
    const int nb = bonds_.size();
    bonds_.broken.assign(nb, 0);
    bonds_.point.assign(nb, {Vec2::Zero(), Vec2::Zero()});
    bonds_.force.assign(nb, {Vec2::Zero(), Vec2::Zero()});
    bonds_.normal_strain.assign(nb, {0.0, 0.0});
    bonds_.tangential_strain.assign(nb, {0.0, 0.0});
    bonds_.wrench.assign(2 * static_cast<std::size_t>(nb), Wrench{});
    just_broken_.assign(nb, 0);
    bonds_intact_ = nb;

    broad_phase_ = BroadPhase(choose_verlet_skin(mean_bound, mean_radius));
}

void World::set_prescription(int g, std::uint8_t mask, const Vec2& velocity,
                             double angular_velocity) {
    grains_.dof_mask[g] = kFree;
    prescribe(g, mask, velocity, angular_velocity);
}

void World::displace(const std::vector<int>& grains, const Vec2& displacement) {
    for (int g : grains)
        grains_.position[g] += displacement;
}

void World::set_platen_contact(int p, LawParameters contact) {
    platens_.at(p).contact = std::move(contact);
    platen_params_ = contact_law_->platen_table(platens_); // checks the law's type
}

int World::add_platen(Platen platen, int material) {
    platen.normal.normalize();
    platen.start_point = platen.point;
    platen.contact = contact_law_->platen(materials_.at(material).contact, platen.surface);
    platens_.push_back(std::move(platen));
    platen_params_ = contact_law_->platen_table(platens_);
    contacts_dirty_ = true;
    return static_cast<int>(platens_.size()) - 1;
}

// The 2D stages of Engine::step (dem/engine_impl.hpp). ----------------------------------------

void World::update_geometry() {
    const int n = grains_.size();
#pragma omp parallel for schedule(static)
    for (int g = 0; g < n; ++g) {
        const double c = std::cos(grains_.orientation[g]), s = std::sin(grains_.orientation[g]);
        grains_.rotation[g] = Vec2(c, s);
        double moved2 = 0.0; // largest squared vertex displacement (m²)
        for (int v = grains_.vertex_begin[g]; v < grains_.vertex_begin[g + 1]; ++v) {
            const Vec2 w = grains_.position[g] + rotate(grains_.local_vertex[v], c, s);
            moved2 = std::max(moved2, (w - grains_.world_vertex[v]).squaredNorm());
            grains_.world_vertex[v] = w;
        }
        grains_.travel[g] += std::sqrt(moved2);
    }
}

void World::rebuild_candidates_if_needed() {
    if (!contacts_dirty_ && !broad_phase_.needs_rebuild(grains_, platens_)) return;
    broad_phase_.rebuild(grains_, platens_, contacts_, platen_contacts_,
                         [this](int a, int b) { return material_pair(a, b); });
    build_gather_lists();
    contacts_dirty_ = false;
}

// The contact kernel's overlap test rides on it, on the steps the guard checks (their
// configuration); the platens' reactions are summed as soon as their contacts' forces are known.
void World::interaction_forces() {
    const GuardSettings& guard = guard_.settings();
    const bool guarded = guard.enabled && (step_ + 1) % guard.check_interval == 0;
    first_overlapping_contact_ = contact_law_->contacts(
        grains_, contacts_, contact_pairs_, config_.time_step,
        guarded ? guard.max_overlap : std::numeric_limits<double>::infinity());
    bond_law_->bonds(grains_, bonds_, bond_pairs_, just_broken_);
    contact_law_->platens(grains_, platen_contacts_, platens_, platen_params_, config_.time_step);
    for (Platen& p : platens_)
        p.reaction = Vec2::Zero();
    for (int c = 0; c < platen_contacts_.size(); ++c)
        platens_[platen_contacts_.platen[c]].reaction -= platen_contacts_.force[c];
}

void World::build_gather_lists() {
    const int n = grains_.size();
    contact_gather_.build(n, [&](auto&& put) {
        for (int c = 0; c < contacts_.size(); ++c) {
            put(contacts_.vertex_grain[c], 2 * c);
            put(contacts_.edge_grain[c], 2 * c + 1);
        }
    });
    platen_gather_.build(n, [&](auto&& put) {
        for (int c = 0; c < platen_contacts_.size(); ++c)
            put(platen_contacts_.grain[c], c);
    });
    build_bond_gather_list();
}

void World::record_breakage() {
    for (int b = 0; b < bonds_.size(); ++b) {
        if (!just_broken_[b]) continue;
        bonds_.broken[b] = 1;
        --bonds_intact_;
        // tensile when opening makes at least half of the active law's criterion
        const BondFailure failure = bond_law_->failure(bonds_, b, bond_pairs_);
        Crack crack;
        crack.step = step_;
        crack.time = time_;
        crack.position = 0.5 * (bonds_.point[b][0] + bonds_.point[b][1]);
        crack.mode = failure.tensile ? CrackMode::tensile : CrackMode::shear;
        crack.grain_a = bonds_.grain_a[b];
        crack.grain_b = bonds_.grain_b[b];
        crack.bond = b;
        if (!grains_.temperature.empty())
            crack.temperature =
                0.5 * (grains_.temperature[crack.grain_a] + grains_.temperature[crack.grain_b]);
        cracks_.push_back(crack);
    }
}

void World::break_bond(int b) {
    if (bonds_.broken[b]) return;
    bonds_.broken[b] = 1;
    bonds_.force[b] = {Vec2::Zero(), Vec2::Zero()};
    bonds_.wrench[2 * b] = bonds_.wrench[2 * b + 1] = Wrench{};
    --bonds_intact_;
}

void World::set_shapes(const GrainShapes& shapes) {
    Grains& g = grains_;
    const int n = g.size();
    if (static_cast<int>(shapes.radius.size()) != n || static_cast<int>(shapes.scale.size()) != n)
        throw RunError(fmt::format("set_shapes: {} radii and {} scales for {} grains",
                                   shapes.radius.size(), shapes.scale.size(), n));
    g.radius = shapes.radius;
    bool rescaled = false;
#pragma omp parallel for schedule(static) reduction(|| : rescaled)
    for (int i = 0; i < n; ++i) {
        const double s = shapes.scale[i];
        if (s == g.scale[i]) continue;
        rescaled = true;
        g.scale[i] = s;
        for (int v = g.vertex_begin[i]; v < g.vertex_begin[i + 1]; ++v) {
            g.local_vertex[v] = s * g.local_vertex0[v];
            g.edge_inverse_length[v] = g.edge_inverse_length0[v] / s;
        }
        g.bound_radius[i] = s * g.bound_radius0[i];
        g.inertia[i] = s * s * g.inertia0[i];
    }
    if (!rescaled) return;
    const int nb = bonds_.size();
#pragma omp parallel for schedule(static)
    for (int b = 0; b < nb; ++b) {
        const double sa = g.scale[bonds_.grain_a[b]], sb = g.scale[bonds_.grain_b[b]];
        for (int q = 0; q < 2; ++q) {
            bonds_.anchor_a[b][q] = sa * bonds_.anchor0_a[b][q];
            bonds_.anchor_b[b][q] = sb * bonds_.anchor0_b[b][q];
        }
    }
}

void World::set_crack_stage(std::size_t first, double time, double borehole_temperature) {
    for (std::size_t k = first; k < cracks_.size(); ++k) {
        cracks_[k].time = time;
        cracks_[k].borehole_temperature = borehole_temperature;
    }
}

} // namespace thermodem::dem

namespace thermodem::dem {

// ---------------------------------------------------------------------------------------------
// Checkpoints. The saved state is everything the next steps read: the grains' state, the
// bonds' broken flags, the candidate lists with their tangential springs and skip bounds (the
// gather lists are rebuilt from them), the world vertices and travels the next step's skip
// test starts from, the broad phase's references (they decide the next rebuild), the
// platens, the cracks and the counters. Per-step results are recomputed by the next step.
// ---------------------------------------------------------------------------------------------
void World::save(StateSink& sink) const {
    const Grains& g = grains_;
    sink.put("grains/position", flatten(g.position));
    sink.put("grains/velocity", flatten(g.velocity));
    sink.put("grains/angle", g.orientation);
    sink.put("grains/angular_velocity", g.angular_velocity);
    sink.put("grains/radius", g.radius);
    sink.put("grains/scale", g.scale);
    sink.put("grains/temperature", g.temperature);
    sink.put("grains/prescribed_velocity", flatten(g.prescribed_velocity));
    sink.put("grains/prescribed_angular_velocity", g.prescribed_angular_velocity);
    sink.put("grains/dof_mask", widen(g.dof_mask));
    sink.put("grains/material", widen(g.material)); // checked when a later run inherits
    // The contact kernel's skip state (ContactList::apart_until): the next step's travel is
    // measured from these world vertices, so a resumed run skips the same pairs.
    sink.put("grains/world_vertex", flatten(g.world_vertex));
    sink.put("grains/travel", g.travel);
    sink.put("bonds/broken", widen(bonds_.broken));
    const ContactList& c = contacts_;
    sink.put("contacts/vertex_grain", widen(c.vertex_grain));
    sink.put("contacts/edge_grain", widen(c.edge_grain));
    sink.put("contacts/vertex", widen(c.vertex));
    sink.put("contacts/edge", widen(c.edge));
    sink.put("contacts/pair_params", widen(c.pair_params));
    sink.put("contacts/spring", flatten(c.spring));
    sink.put("contacts/apart_until", c.apart_until);
    sink.put("contacts/touching", widen(c.touching));
    const PlatenContactList& p = platen_contacts_;
    sink.put("platen_contacts/grain", widen(p.grain));
    sink.put("platen_contacts/vertex", widen(p.vertex));
    sink.put("platen_contacts/platen", widen(p.platen));
    sink.put("platen_contacts/spring", flatten(p.spring));
    sink.put("platen_contacts/touching", widen(p.touching));
    std::vector<Vec2> platen_point, platen_reaction;
    for (const Platen& pl : platens_)
        platen_point.push_back(pl.point), platen_reaction.push_back(pl.reaction);
    sink.put("platens/point", flatten(platen_point));
    sink.put("platens/reaction", flatten(platen_reaction));
    std::vector<std::int64_t> crack_int;
    std::vector<double> crack_real;
    for (const Crack& k : cracks_) {
        crack_int.insert(crack_int.end(),
                         {k.step, static_cast<std::int64_t>(k.mode), k.grain_a, k.grain_b, k.bond});
        crack_real.insert(crack_real.end(), {k.time, k.position.x(), k.position.y(), k.temperature,
                                             k.borehole_temperature});
    }
    sink.put("cracks/integers", crack_int);
    sink.put("cracks/reals", crack_real);
    broad_phase_.save(sink);
    sink.put("world/counters",
             std::vector<std::int64_t>{step_, bonds_intact_, contacts_dirty_ ? 1 : 0});
    sink.put("world/time", std::vector<double>{time_, config_.time_step});
    sink.put("world/guard", guard_.state());
}

namespace {

std::vector<Crack> read_cracks(StateSource& source) {
    const std::vector<std::int64_t> ci = source.integers("cracks/integers");
    const std::vector<double> cr = source.doubles("cracks/reals", 5 * (ci.size() / 5));
    std::vector<Crack> cracks;
    for (std::size_t k = 0; k < ci.size() / 5; ++k) {
        Crack crack;
        crack.step = ci[5 * k];
        crack.mode = static_cast<CrackMode>(ci[5 * k + 1]);
        crack.grain_a = static_cast<int>(ci[5 * k + 2]);
        crack.grain_b = static_cast<int>(ci[5 * k + 3]);
        crack.bond = static_cast<int>(ci[5 * k + 4]);
        crack.time = cr[5 * k];
        crack.position = Vec2(cr[5 * k + 1], cr[5 * k + 2]);
        crack.temperature = cr[5 * k + 3];
        crack.borehole_temperature = cr[5 * k + 4];
        cracks.push_back(crack);
    }
    return cracks;
}

/// The saved candidate pairs with their springs (not their skip bounds).
void read_contact_pairs(StateSource& source, ContactList& c) {
    const std::vector<std::int64_t> vertex = source.integers("contacts/vertex");
    const long nc = static_cast<long>(vertex.size());
    c.resize(static_cast<int>(nc));
    c.vertex = narrow<int>(vertex);
    c.vertex_grain = narrow<int>(source.integers("contacts/vertex_grain", nc));
    c.edge_grain = narrow<int>(source.integers("contacts/edge_grain", nc));
    c.edge = narrow<int>(source.integers("contacts/edge", nc));
    c.pair_params = narrow<int>(source.integers("contacts/pair_params", nc));
    c.spring = unflatten(source.doubles("contacts/spring", 2 * nc));
    c.touching = narrow<std::uint8_t>(source.integers("contacts/touching", nc));
}

} // namespace

void World::restore(StateSource& source) {
    Grains& g = grains_;
    const long n = g.size();
    g.position = unflatten(source.doubles("grains/position", 2 * n));
    g.velocity = unflatten(source.doubles("grains/velocity", 2 * n));
    g.orientation = source.doubles("grains/angle", n);
    g.angular_velocity = source.doubles("grains/angular_velocity", n);
    const std::vector<double> radius = source.doubles("grains/radius", n);
    set_shapes({radius, source.doubles("grains/scale", n)});
    g.temperature = source.doubles("grains/temperature");
    g.prescribed_velocity = unflatten(source.doubles("grains/prescribed_velocity", 2 * n));
    g.prescribed_angular_velocity = source.doubles("grains/prescribed_angular_velocity", n);
    g.dof_mask = narrow<std::uint8_t>(source.integers("grains/dof_mask", n));
    bonds_.broken = narrow<std::uint8_t>(source.integers("bonds/broken", bonds_.size()));

    read_contact_pairs(source, contacts_);
    contacts_.apart_until = source.doubles("contacts/apart_until", contacts_.size());
    PlatenContactList& p = platen_contacts_;
    const std::vector<std::int64_t> pv = source.integers("platen_contacts/vertex");
    const long np = static_cast<long>(pv.size());
    p.resize(static_cast<int>(np));
    p.vertex = narrow<int>(pv);
    p.grain = narrow<int>(source.integers("platen_contacts/grain", np));
    p.platen = narrow<int>(source.integers("platen_contacts/platen", np));
    p.spring = unflatten(source.doubles("platen_contacts/spring", 2 * np));
    p.touching = narrow<std::uint8_t>(source.integers("platen_contacts/touching", np));
    const long npl = static_cast<long>(platens_.size());
    const std::vector<Vec2> point = unflatten(source.doubles("platens/point", 2 * npl));
    const std::vector<Vec2> reaction = unflatten(source.doubles("platens/reaction", 2 * npl));
    for (long k = 0; k < npl; ++k)
        platens_[k].point = point[k], platens_[k].reaction = reaction[k];

    cracks_ = read_cracks(source);
    broad_phase_.restore(source);
    const std::vector<std::int64_t> counters = source.integers("world/counters", 3);
    step_ = counters[0];
    bonds_intact_ = static_cast<int>(counters[1]);
    contacts_dirty_ = counters[2] != 0;
    const std::vector<double> time = source.doubles("world/time", 2);
    time_ = time[0];
    config_.time_step = time[1];
    guard_.set_state(source.doubles("world/guard", 2));
    update_geometry(); // the rotations; then the saved vertices the travels start from
    const long nv = static_cast<long>(g.world_vertex.size());
    g.world_vertex = unflatten(source.doubles("grains/world_vertex", 2 * nv));
    g.travel = source.doubles("grains/travel", n);
    build_gather_lists();
}

void World::inherit(StateSource& source, const std::string& what) {
    Grains& g = grains_;
    const long n = g.size();
    const auto mismatch = [&](const std::string& of, long saved, long here) {
        if (saved != here)
            throw InputError(fmt::format("{}: its specimen has {} {}, this scenario's has {}; a "
                                         "run inherits the specimen it was built from only",
                                         what, saved, of, here));
    };
    const std::vector<double> angle = source.doubles("grains/angle");
    mismatch("grains", static_cast<long>(angle.size()), n);
    mismatch("core vertices", static_cast<long>(source.doubles("grains/world_vertex").size() / 2),
             static_cast<long>(g.local_vertex.size()));
    const std::vector<std::int64_t> broken = source.integers("bonds/broken");
    mismatch("bonds", static_cast<long>(broken.size()), bonds_.size());
    const std::vector<std::int64_t> material = source.integers("grains/material", n);
    for (long i = 0; i < n; ++i)
        if (material[i] != g.material[i])
            throw InputError(fmt::format("{}: grain {} is of material {} there and {} here (same "
                                         "[[material]] tables, [specimen] and [run] seed needed)",
                                         what, i, material[i], g.material[i]));
    g.position = unflatten(source.doubles("grains/position", 2 * n));
    g.orientation = angle;
    std::fill(g.velocity.begin(), g.velocity.end(), Vec2::Zero());
    std::fill(g.angular_velocity.begin(), g.angular_velocity.end(), 0.0);
    set_shapes({source.doubles("grains/radius", n), source.doubles("grains/scale", n)});
    g.temperature = source.doubles("grains/temperature");
    bonds_.broken = narrow<std::uint8_t>(broken);
    bonds_intact_ = static_cast<int>(std::count(bonds_.broken.begin(), bonds_.broken.end(), 0));

    // The contact springs carry over (the first step's broad phase merges them by pair).
    read_contact_pairs(source, contacts_);
    std::fill(contacts_.apart_until.begin(), contacts_.apart_until.end(), 0.0); // all tested

    cracks_ = read_cracks(source);
    step_ = 0;
    time_ = 0.0;
    update_geometry();
    std::fill(g.travel.begin(), g.travel.end(), 0.0);
    contacts_dirty_ = true; // the broad phase starts from this configuration
}

template class Engine<World, WorldTypes2>;

} // namespace thermodem::dem
