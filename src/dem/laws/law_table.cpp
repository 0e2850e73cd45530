#include "dem/laws/law_table.hpp"

#include "common/errors.hpp"
#include "dem/kernels.hpp"
#include "dem/laws/linear_spring_contact.hpp"
#include "dem/laws/mechsys_bond.hpp"
#include "dem/laws/strain_bond.hpp"
#include "dem/laws/tension_shear_bond.hpp"

#include <fmt/format.h>

namespace thermodem::dem {

const std::vector<ContactLawEntry>& contact_laws() {
    static const std::vector<ContactLawEntry> table = {
        {LinearSpringContact::keyword, &contact_kernel<LinearSpringContact>,
         &platen_kernel<LinearSpringContact>},
    };
    return table;
}

const std::vector<BondLawEntry>& bond_laws() {
    static const std::vector<BondLawEntry> table = {
        {StrainBond::keyword, &bond_kernel<StrainBond>, &bond_failure<StrainBond>},
        {TensionShearBond::keyword, &bond_kernel<TensionShearBond>,
         &bond_failure<TensionShearBond>},
        {MechSysBond::keyword, &bond_kernel<MechSysBond>, &bond_failure<MechSysBond>},
    };
    return table;
}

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
} // namespace

const ContactLawEntry& contact_law(const std::string& keyword) {
    return find_law(contact_laws(), keyword, "contact law");
}
const BondLawEntry& bond_law(const std::string& keyword) {
    return find_law(bond_laws(), keyword, "bond law");
}

} // namespace thermodem::dem
