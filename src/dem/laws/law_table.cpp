#include "dem/laws/law_table.hpp"

#include "common/errors.hpp"
#include "dem/kernels.hpp"
#include "dem/laws/linear_spring_contact.hpp"
#include "dem/laws/mechsys_bond.hpp"
#include "dem/laws/strain_bond.hpp"
#include "dem/laws/tension_shear_bond.hpp"

#include <algorithm>
#include <fmt/format.h>

namespace thermodem::dem {

namespace {

/// The n×n table of a law's Params for every pair of materials (a·n + b), mixed by the law.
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

template <class Law> ContactLawEntry contact_law_entry() {
    using Params = typename Law::Params;
    using Table = std::vector<Params>;
    static_assert(std::is_same_v<typename Law::template History<2>, Vec2>,
                  "the contact lists keep one Vec2 of history per pair (dem/contacts.hpp)");
    return {
        Law::keyword,
        [](ParameterSource& s) -> LawParameters { return Law::read(s); },
        [](const std::vector<Material>& m) {
            return mixed_pairs<Law>(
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
    };
}

template <class Law> BondLawEntry bond_law_entry() {
    using Params = typename Law::Params;
    using Table = std::vector<Params>;
    return {
        Law::keyword,
        [](ParameterSource& s) -> LawParameters { return Law::read(s); },
        [](const std::vector<Material>& m) {
            return mixed_pairs<Law>(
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
    };
}

template <class Entry>
const Entry& find_law(const std::vector<Entry>& table, const std::string& key, const char* what) {
    std::string known;
    for (const Entry& e : table) {
        if (key == e.keyword) return e;
        known += (known.empty() ? "" : ", ") + std::string(e.keyword);
    }
    throw InputError(fmt::format("unknown {} '{}'; allowed: {}", what, key, known));
}

/// Records the keys asked for; answers each with its fallback, or 1 when it has none.
class KeyRecorder final : public ParameterSource {
  public:
    double number(const std::string& key, const Bounds&) override {
        keys.push_back(key);
        return 1.0;
    }
    double number(const std::string& key, double fallback, const Bounds&) override {
        keys.push_back(key);
        return fallback;
    }
    [[noreturn]] void fail(const std::string& key, const std::string&) const override {
        throw InputError(key);
    }
    std::vector<std::string> keys;
};

} // namespace

// The tables: one row per law; the first row is the default ([mechanics] contact_law, bond_law).
const std::vector<ContactLawEntry>& contact_laws() {
    static const std::vector<ContactLawEntry> table = {
        contact_law_entry<LinearSpringContact>(),
    };
    return table;
}

const std::vector<BondLawEntry>& bond_laws() {
    static const std::vector<BondLawEntry> table = {
        bond_law_entry<StrainBond>(),
        bond_law_entry<TensionShearBond>(),
        bond_law_entry<MechSysBond>(),
    };
    return table;
}

const ContactLawEntry& contact_law(const std::string& keyword) {
    return find_law(contact_laws(), keyword, "contact law");
}
const BondLawEntry& bond_law(const std::string& keyword) {
    return find_law(bond_laws(), keyword, "bond law");
}

std::vector<std::string> parameter_keys(LawParameters (*read)(ParameterSource&)) {
    KeyRecorder recorder;
    try {
        read(recorder);
    } catch (const InputError&) {
        // a law refusing the recorder's values has asked for its keys already
    }
    return recorder.keys;
}

} // namespace thermodem::dem
