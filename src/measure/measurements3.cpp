#include "measure/measurements3.hpp"

#include <cmath>
#include <limits>

namespace thermodem::measure {

Mat3 love_weber_sum(const dem::World3& world, const dem::FeatureContacts3& c) {
    const dem::Grains3& g = world.grains();
    Mat3 sum = Mat3::Zero();
    // A pair's force f on grain a at x_c and −f on b: (x_c − x_a) ⊗ f − (x_c − x_b) ⊗ f =
    // (x_b − x_a) ⊗ f, the branch vector's product.
    for (int k = 0; k < c.size(); ++k) {
        const Vec3 branch = g.position[c.key[k].grain_b] - g.position[c.key[k].grain_a];
        sum += branch * c.force[k].transpose();
    }
    const dem::Bonds3& b = world.bonds();
    for (int k = 0; k < b.size(); ++k) {
        if (b.broken[k]) continue;
        const Vec3 branch = g.position[b.grain_b[k]] - g.position[b.grain_a[k]];
        for (int q = 0; q < 4; ++q) // force[q] acts on b: −(x_b − x_a) ⊗ f
            sum -= branch * b.force[k][q].transpose();
    }
    const dem::FeatureContacts3& p = world.platen_contacts();
    for (int k = 0; k < p.size(); ++k) {
        const Vec3 arm = p.point[k] - g.position[p.key[k].grain_a];
        sum += arm * p.force[k].transpose();
    }
    return sum;
}

namespace {

/// Mean |net force| of the grains over the mean |force| of touching feature pairs, intact
/// bonds (the sum of their four points) and platen contacts; 0 without interactions.
double unbalanced_force_ratio(const dem::World3& world, const dem::FeatureContacts3& contacts) {
    const dem::Grains3& g = world.grains();
    double net = 0.0;
    for (int i = 0; i < g.size(); ++i)
        net += g.force[i].norm();
    double interaction = 0.0;
    long count = 0;
    for (const Vec3& f : contacts.force)
        interaction += f.norm(), ++count;
    for (const Vec3& f : world.platen_contacts().force)
        interaction += f.norm(), ++count;
    const dem::Bonds3& b = world.bonds();
    for (int k = 0; k < b.size(); ++k) {
        if (b.broken[k]) continue;
        interaction += (b.force[k][0] + b.force[k][1] + b.force[k][2] + b.force[k][3]).norm();
        ++count;
    }
    if (count == 0 || interaction == 0.0 || g.size() == 0) return 0.0;
    return (net / g.size()) / (interaction / static_cast<double>(count));
}

int touching_grain_pairs(const dem::FeatureContacts3& c) {
    int pairs = 0;
    for (int k = 0; k < c.size(); ++k) // sorted by key: a pair's features are adjacent
        if (k == 0 || c.key[k].grain_a != c.key[k - 1].grain_a ||
            c.key[k].grain_b != c.key[k - 1].grain_b)
            ++pairs;
    return pairs;
}

} // namespace

Snapshot3 snapshot(const dem::World3& world, double specimen_volume) {
    Snapshot3 s{};
    s.step = world.step_count();
    s.time = world.time();
    s.kinetic_energy = world.kinetic_energy();
    const dem::FeatureContacts3 contacts = world.contacts();
    s.unbalanced_force_ratio = unbalanced_force_ratio(world, contacts);
    s.contacts_touching = touching_grain_pairs(contacts);
    s.bonds_intact = world.bonds_intact();
    for (const dem::Crack3& c : world.cracks())
        (c.mode == dem::CrackMode::tensile ? s.cracks_tensile : s.cracks_shear) += 1;
    const Mat3 sum = love_weber_sum(world, contacts);
    s.mean_stress = specimen_volume > 0.0 ? Mat3(sum / specimen_volume) : Mat3::Zero();
    for (const dem::Platen3& p : world.platens()) {
        const double fn = -p.reaction.dot(p.normal);
        const double stress = p.loaded_area > 0.0 ? fn / p.loaded_area : 0.0;
        s.platens.push_back({p.name, fn, stress, (p.point - p.start_point).dot(p.normal)});
    }
    s.axial_strain = std::numeric_limits<double>::quiet_NaN();
    if (world.platens().size() >= 2) {
        const dem::Platen3& a = world.platens()[0];
        const dem::Platen3& b = world.platens()[1];
        const double gap0 = (b.start_point - a.start_point).dot(a.normal);
        const double gap = (b.point - a.point).dot(a.normal);
        if (gap0 > 0.0) s.axial_strain = (gap0 - gap) / gap0;
    }
    return s;
}

} // namespace thermodem::measure
