// Keyword tables of the interaction laws. Adding a law: write it in one header of laws/
// (a struct with a `keyword` and a static `evaluate`), then add one line to the table in
// law_table.cpp.
#pragma once

#include "dem/bonds.hpp"
#include "dem/contacts.hpp"
#include "dem/grains.hpp"
#include "dem/laws/contact_params.hpp"
#include "dem/laws/strain_bond.hpp"
#include "dem/platen.hpp"

#include <string>
#include <vector>

namespace thermodem::dem {

struct ContactLawEntry {
    const char* keyword;
    /// Returns the first pair over the overlap limit (contact_kernel in dem/kernels.hpp).
    int (*contacts)(const Grains&, ContactList&, const std::vector<ContactParams>&, double dt,
                    double overlap_limit);
    void (*platens)(const Grains&, PlatenContactList&, const std::vector<Platen>&, double dt);
};

struct BondLawEntry {
    const char* keyword;
    void (*bonds)(const Grains&, Bonds&, const std::vector<BondParams>&,
                  std::vector<std::uint8_t>&);
    BondFailure (*failure)(const Bonds&, int bond, const BondParams&);
};

const std::vector<ContactLawEntry>& contact_laws();
const std::vector<BondLawEntry>& bond_laws();
/// The entry for a keyword; throws InputError listing the known keywords otherwise.
const ContactLawEntry& contact_law(const std::string& keyword);
const BondLawEntry& bond_law(const std::string& keyword);

} // namespace thermodem::dem
