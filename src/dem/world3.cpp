#include "dem/world3.hpp"

#include "common/errors.hpp"
#include "dem/rigid_motion.hpp"
#include "geometry/face_quadrature.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace thermodem::dem {

World3::World3(const specimen::Specimen3& spec, const std::vector<int>& grain_material,
               std::vector<Material> materials, const World3Config& config)
    : config_(config), materials_(std::move(materials)),
      contact_law_(&contact_law(config.contact_law)), bond_law_(&bond_law(config.bond_law)) {
    if (grain_material.size() != spec.grains.size())
        throw InputError(fmt::format("{}: {} grains but {} grain materials", spec.source,
                                     spec.grains.size(), grain_material.size()));
    for (int m : grain_material)
        if (m < 0 || m >= static_cast<int>(materials_.size()))
            throw InputError(fmt::format("{}: grain material {} is not one of the {} materials",
                                         spec.source, m, materials_.size()));
    contact_pairs_ = contact_law_->pair_table(materials_);
    bond_pairs_ = bond_law_->pair_table(materials_);
    add_grains(spec, grain_material);
    add_bonds(spec);
    update_geometry();

    // Default Verlet skin as in 2D: 1% of the grain size, at least half the sweep radius.
    double mean_bound = 0.0, mean_radius = 0.0;
    for (int g = 0; g < grains_.size(); ++g) {
        mean_bound += grains_.bound_radius[g] / grains_.size();
        mean_radius += grains_.radius[g] / grains_.size();
    }
    if (config_.verlet_skin <= 0.0)
        config_.verlet_skin = std::max(0.01 * mean_bound, 0.5 * mean_radius);
    broad_phase_ = BroadPhase3(config_.verlet_skin);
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
        for (const geometry::PolyhedronEdge& e : geometry::polyhedron_edges(s.core, what))
            g.edge.push_back({e.a, e.b});
        g.edge_begin.push_back(static_cast<int>(g.edge.size()));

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
        g.moments.push_back(m.density * s.principal_moments);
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
    const int nm = static_cast<int>(materials_.size());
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
        b.pair_params.push_back(grains_.material[ia] * nm + grains_.material[ib]);
    }
    const std::size_t nb = b.grain_a.size();
    b.broken.assign(nb, 0);
    b.point.assign(nb, {});
    b.force.assign(nb, {});
    b.criterion.assign(nb, 0.0);
    b.tensile.assign(nb, 0);
    b.wrench.assign(2 * nb, Wrench3{});
    just_broken_.assign(nb, 0);
    bonds_intact_ = static_cast<int>(nb);
    build_bond_gather_list();
}

void World3::prescribe(int g, std::uint8_t mask, const Vec3& velocity,
                       const Vec3& angular_velocity) {
    grains_.dof_mask[g] |= mask;
    for (int d = 0; d < 3; ++d)
        if (mask & translation_bit(d)) {
            grains_.prescribed_velocity[g][d] = velocity[d];
            grains_.velocity[g][d] = velocity[d];
        }
    if (mask & kRotationBit) {
        grains_.prescribed_angular_velocity[g] = angular_velocity;
        grains_.angular_velocity[g] = angular_velocity;
    }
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

double World3::kinetic_energy() const {
    double e = 0.0;
    for (int g = 0; g < grains_.size(); ++g)
        e += 0.5 * grains_.mass[g] * grains_.velocity[g].squaredNorm() +
             rotational_energy(grains_.orientation[g], grains_.angular_velocity[g],
                               grains_.moments[g]);
    return e;
}

// ---------------------------------------------------------------------------------------------
// One time step. Stages, in order:
//   1. rotations, world vertices and face normals from positions and orientations
//   2. broad phase and feature lists (only when a grain's travel, the largest displacement of
//   its core vertices since the last build, exceeds half the Verlet skin)
//   3. contact forces (feature pairs, weighted), 4. bond forces (+ breakage test),
//   5. platen forces, 6. breakage recorded as cracks (in the configuration the bonds saw),
//   7. gather per grain in a fixed order, then in the same pass 8. local damping +
//   integration (dem/rigid_motion.hpp; prescribed DOFs follow their velocity), 9. platens move.
// ---------------------------------------------------------------------------------------------
void World3::step() {
    update_geometry();
    rebuild_candidates_if_needed();
    std::swap(contacts_, previous_contacts_);
    contact_law_->contacts3(grains_, candidates_, previous_contacts_, contacts_, contact_pairs_,
                            config_.time_step, scratch_);
    bond_law_->bonds3(grains_, bonds_, bond_pairs_, just_broken_);
    std::swap(platen_contacts_, previous_platen_contacts_);
    contact_law_->platens3(grains_, platens_, previous_platen_contacts_, platen_contacts_,
                           platen_wrench_, config_.time_step, scratch_);
    record_breakage();
    gather_and_integrate();
    for (Platen3& p : platens_)
        p.point += config_.time_step * p.velocity;
    ++step_;
    time_ += config_.time_step;
}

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

void World3::rebuild_candidates_if_needed() {
    if (!broad_phase_.needs_rebuild(grains_)) return;
    broad_phase_.rebuild(grains_, static_cast<int>(materials_.size()), candidates_);
    contact_gather_.build(grains_.size(), [&](auto&& put) {
        for (int c = 0; c < candidates_.size(); ++c) {
            put(candidates_.grain_a[c], 2 * c);
            put(candidates_.grain_b[c], 2 * c + 1);
        }
    });
}

void World3::build_bond_gather_list() {
    bond_gather_.build(grains_.size(), [&](auto&& put) {
        for (int b = 0; b < bonds_.size(); ++b)
            if (!bonds_.broken[b]) {
                put(bonds_.grain_a[b], 2 * b);
                put(bonds_.grain_b[b], 2 * b + 1);
            }
    });
}

// Each grain sums what it receives in a fixed order (its candidate contacts by index, its
// platens, its intact bonds by index), so any thread count gives the same bits; then it is
// damped and integrated.
void World3::gather_and_integrate() {
    Grains3& g = grains_;
    const int n = g.size();
    const double dt = config_.time_step;
    const double eta = config_.local_damping;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) {
        Wrench3 sum;
        const auto add = [&](const IndexCsr& list, const std::vector<Wrench3>& wrench) {
            for (int e = list.begin[i]; e < list.begin[i + 1]; ++e) {
                const Wrench3& w = wrench[list.index[e]];
                sum.force += w.force;
                sum.torque += w.torque;
            }
        };
        add(contact_gather_, candidates_.wrench);
        sum.force += platen_wrench_[i].force;
        sum.torque += platen_wrench_[i].torque;
        add(bond_gather_, bonds_.wrench);
        g.force[i] = sum.force;
        g.torque[i] = sum.torque;
        const std::uint8_t mask = g.dof_mask[i];
        advance_translation<Space3>(g.position[i], g.velocity[i], sum.force, g.mass[i],
                                    g.prescribed_velocity[i], mask, dt, eta);
        advance_rotation(Space3{}, g.orientation[i], g.angular_velocity[i], sum.torque,
                         g.moments[i], g.prescribed_angular_velocity[i], mask, dt, eta);
    }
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
    }
    if (any) build_bond_gather_list();
}

} // namespace thermodem::dem
