// The table entries of a law (law_table.hpp), made from the law's struct: the functions that
// read, mix and cast its Params and run the kernels (dem/kernels.hpp) instantiated for it; the
// built-in laws' 3D kernels are instantiated in dem/laws/law_kernels3.cpp.
#pragma once

#include "dem/kernels.hpp"
#include "dem/kernels3.hpp"
#include "dem/laws/law_table.hpp"

#include <type_traits>
#include <vector>

namespace thermodem::dem {

/// The n×n table of a law's Params for every pair of materials (a·n + b), mixed by the law.
namespace detail {
template <class Law, class Select>
LawParameters mixed_pairs(const std::vector<Material>& materials, Select select) {
    using Params = typename Law::Params;
    std::vector<Params> table;
    table.reserve(materials.size() * materials.size());
    for (const Material& a : materials)
        for (const Material& b : materials)
            table.push_back(
                Law::mix(select(a).template get<Params>(), select(b).template get<Params>()));
    return table;
}
} // namespace detail

/// The entry of a contact law: its Params, `read`, `mix`, `platen`, `stiffness_bound`,
/// `uses_effective_mass`, `History<D>` and `evaluate` (linear_spring_contact.hpp).
template <class Law> ContactLawEntry contact_law_entry() {
    using Params = typename Law::Params;
    using Table = std::vector<Params>;
    static_assert(std::is_same_v<typename Law::template History<2>, Vec2>,
                  "the contact lists keep one Vec2 of history per pair (dem/contacts.hpp)");
    static_assert(std::is_same_v<typename Law::template History<3>, Vec3>,
                  "the 3D feature lists keep one Vec3 of history per pair (dem/state3.hpp)");
    return {
        Law::keyword,
        [](ParameterSource& s) -> LawParameters { return Law::read(s); },
        [](const std::vector<Material>& m) {
            return detail::mixed_pairs<Law>(
                m, [](const Material& x) -> const LawParameters& { return x.contact; });
        },
        [](const LawParameters& material, const PlatenSurface& surface) -> LawParameters {
            return Law::platen(material.get<Params>(), surface);
        },
        [](const std::vector<Platen>& platens) -> LawParameters {
            Table table;
            for (const Platen& p : platens)
                table.push_back(p.contact.get<Params>());
            return table;
        },
        [](const LawParameters& p) { return Law::stiffness_bound(p.get<Params>()); },
        [](const Grains& g, ContactList& c, const LawParameters& pairs, double dt, double limit) {
            return contact_kernel<Law>(g, c, pairs.get<Table>(), dt, limit);
        },
        [](const Grains& g, PlatenContactList& c, const std::vector<Platen>& platens,
           const LawParameters& table,
           double dt) { platen_kernel<Law>(g, c, platens, table.get<Table>(), dt); },
        [](const Grains3& g, Bonds3& bonds, ContactCandidates3& c, const FeatureContacts3& previous,
           FeatureContacts3& current, const LawParameters& pairs, double dt,
           std::vector<FeatureScratch3>& scratch) {
            feature_contact_kernel<Law>(g, bonds, c, previous, current, pairs.get<Table>(), dt,
                                        scratch);
        },
        [](const Grains3& g, std::vector<Platen3>& platens, const FeatureContacts3& previous,
           FeatureContacts3& current, std::vector<Wrench3>& wrench, double dt,
           std::vector<FeatureScratch3>& scratch) {
            platen_kernel3<Law>(g, platens, previous, current, wrench, dt, scratch);
        },
    };
}

/// The entry of a bond law: its Params, `read`, `mix`, `normal_modulus`, `modulus_bound` and
/// `evaluate` (strain_bond.hpp).
template <class Law> BondLawEntry bond_law_entry() {
    using Params = typename Law::Params;
    using Table = std::vector<Params>;
    return {
        Law::keyword,
        [](ParameterSource& s) -> LawParameters { return Law::read(s); },
        [](const std::vector<Material>& m) {
            return detail::mixed_pairs<Law>(
                m, [](const Material& x) -> const LawParameters& { return x.bond; });
        },
        [](const LawParameters& p) { return Law::modulus_bound(p.get<Params>()); },
        [](const LawParameters& table, int pair) {
            return Law::normal_modulus(table.get<Table>()[pair]);
        },
        [](const Grains& g, Bonds& b, const LawParameters& table, std::vector<std::uint8_t>& j) {
            bond_kernel<Law>(g, b, table.get<Table>(), j);
        },
        [](const Bonds& b, int bond, const LawParameters& table) {
            return bond_failure<Law>(b, bond, table.get<Table>()[b.pair_params[bond]]);
        },
        [](const Grains3& g, Bonds3& b, const LawParameters& table, std::vector<std::uint8_t>& j) {
            face_bond_kernel<Law>(g, b, table.get<Table>(), j);
        },
    };
}

} // namespace thermodem::dem
