#include "measure/measurements.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>

namespace thermodem::measure {

std::vector<Mat2> grain_stresses(const dem::World& world) {
    const dem::Grains& g = world.grains();
    std::vector<Mat2> sigma(g.size(), Mat2::Zero());
    const auto add = [&](int i, const Vec2& point, const Vec2& force) {
        sigma[i] += (point - g.position[i]) * force.transpose();
    };
    const dem::ContactList& c = world.contacts();
    for (int k = 0; k < c.size(); ++k) {
        if (!c.touching[k]) continue;
        add(c.vertex_grain[k], c.point[k], c.force(k));
        add(c.edge_grain[k], c.point[k], -c.force(k));
    }
    const dem::PlatenContactList& p = world.platen_contacts();
    for (int k = 0; k < p.size(); ++k)
        if (p.touching[k]) add(p.grain[k], p.point[k], p.force[k]);
    const dem::Bonds& b = world.bonds();
    for (int k = 0; k < b.size(); ++k) {
        if (b.broken[k]) continue;
        for (int q = 0; q < 2; ++q) {
            add(b.grain_a[k], b.point[k][q], -b.force[k][q]);
            add(b.grain_b[k], b.point[k][q], b.force[k][q]);
        }
    }
    const double t = world.config().thickness;
    for (int i = 0; i < g.size(); ++i) {
        const Mat2 s = sigma[i] / (g.cell_area[i] * t);
        sigma[i] = 0.5 * (s + s.transpose());
    }
    return sigma;
}

ForceBalance force_balance(const dem::World& world) {
    const dem::Grains& g = world.grains();
    double net = 0.0;
    int free_grains = 0;
    for (int i = 0; i < g.size(); ++i) {
        Vec2 f = g.force[i];
        if (g.dof_mask[i] & dem::kPrescribeX) f.x() = 0.0;
        if (g.dof_mask[i] & dem::kPrescribeY) f.y() = 0.0;
        if ((g.dof_mask[i] & (dem::kPrescribeX | dem::kPrescribeY)) ==
            (dem::kPrescribeX | dem::kPrescribeY))
            continue;
        net += f.norm();
        ++free_grains;
    }
    double total = 0.0;
    int count = 0;
    const dem::ContactList& c = world.contacts();
    for (int k = 0; k < c.size(); ++k)
        if (c.touching[k]) {
            total += c.force(k).norm();
            ++count;
        }
    const dem::Bonds& b = world.bonds();
    for (int k = 0; k < b.size(); ++k)
        if (!b.broken[k]) {
            total += (b.force[k][0] + b.force[k][1]).norm();
            ++count;
        }
    const dem::PlatenContactList& p = world.platen_contacts();
    for (int k = 0; k < p.size(); ++k)
        if (p.touching[k]) {
            total += p.force[k].norm();
            ++count;
        }
    return {free_grains ? net / free_grains : 0.0, count ? total / count : 0.0};
}

template Mat2 affine_strain<2>(const std::vector<Vec2>&, const std::vector<Vec2>&);
template Mat3 affine_strain<3>(const std::vector<Vec3>&, const std::vector<Vec3>&);

Vec2 group_force(const dem::World& world, const std::vector<int>& grains) {
    Vec2 f = Vec2::Zero();
    for (int g : grains)
        f += world.grains().force[g];
    return f;
}

namespace {

double unbalanced_force_ratio(const dem::World& world) {
    const ForceBalance b = force_balance(world);
    return b.mean_interaction > 0.0 ? b.mean_unbalanced / b.mean_interaction : 0.0;
}

} // namespace

Snapshot snapshot(const dem::World& world) {
    const dem::Grains& g = world.grains();
    Snapshot s{};
    s.step = world.step_count();
    s.time = world.time();
    s.kinetic_energy = g.kinetic_energy();
    s.unbalanced_force_ratio = unbalanced_force_ratio(world);
    for (int k = 0; k < world.contacts().size(); ++k)
        s.contacts_touching += world.contacts().touching[k];
    s.bonds_intact = world.bonds_intact();
    for (const dem::Crack& c : world.cracks())
        (c.mode == dem::CrackMode::tensile ? s.cracks_tensile : s.cracks_shear) += 1;

    const std::vector<Mat2> sigma = grain_stresses(world);
    double volume = 0.0;
    s.mean_stress = Mat2::Zero();
    s.largest_grain_stress = 0.0;
    for (int i = 0; i < g.size(); ++i) {
        if (g.dof_mask[i] != dem::kFree) continue; // the support's reaction is not in σ
        const double area = g.cell_area[i];
        s.mean_stress += sigma[i] * area;
        volume += area;
        s.largest_grain_stress =
            std::max(s.largest_grain_stress, largest_principal_magnitude(sigma[i]));
    }
    if (volume > 0.0) s.mean_stress /= volume;

    const double t = world.config().thickness;
    for (const dem::Platen& p : world.platens()) {
        const double fn = -p.reaction.dot(p.normal);
        const double stress = p.loaded_length > 0.0 ? fn / (p.loaded_length * t) : 0.0;
        s.platens.push_back({p.name, fn, stress, (p.point - p.start_point).dot(p.normal)});
    }
    s.axial_strain = std::numeric_limits<double>::quiet_NaN();
    if (world.platens().size() >= 2) {
        const dem::Platen& a = world.platens()[0];
        const dem::Platen& b = world.platens()[1];
        const double gap0 = (b.start_point - a.start_point).dot(a.normal);
        const double gap = (b.point - a.point).dot(a.normal);
        if (gap0 > 0.0) s.axial_strain = (gap0 - gap) / gap0;
    }
    return s;
}

std::pair<Vec2, Vec2> specimen_box(const dem::World& world) {
    const dem::Grains& g = world.grains();
    Vec2 lower = Vec2::Constant(std::numeric_limits<double>::infinity()), upper = -lower;
    for (int i = 0; i < g.size(); ++i)
        for (int v = g.vertex_begin[i]; v < g.vertex_begin[i + 1]; ++v) {
            lower = lower.cwiseMin(g.world_vertex[v] - Vec2::Constant(g.radius[i]));
            upper = upper.cwiseMax(g.world_vertex[v] + Vec2::Constant(g.radius[i]));
        }
    return {lower, upper};
}

} // namespace thermodem::measure
