#include "dem/laws/law_table.hpp"

#include "common/errors.hpp"
#include "dem/laws/law_entry.hpp"
#include "dem/laws/law_kernels3.hpp"
#include "dem/laws/linear_spring_contact.hpp"
#include "dem/laws/mechsys_bond.hpp"
#include "dem/laws/strain_bond.hpp"
#include "dem/laws/tension_shear_bond.hpp"

#include <algorithm>
#include <fmt/format.h>

namespace thermodem::dem {

namespace {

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
