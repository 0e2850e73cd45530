// The interaction laws by keyword. A law is one header of laws/: a struct with a `keyword`, its
// `Params` with `read` (from a [[material]] table) and `mix` (two materials), the bounds the
// time step needs and a static `evaluate`; adding it to the program is one row of the table in
// law_table.cpp (ARCHITECTURE.md, "Adding a law"). The entries below are what the world and the
// scenario reader call; they are made from the law by contact_law_entry<Law>() and
// bond_law_entry<Law>() and are the only code that casts LawParameters back to the law's type.
#pragma once

#include "dem/bonds.hpp"
#include "dem/contacts.hpp"
#include "dem/grains.hpp"
#include "dem/laws/law_parameters.hpp"
#include "dem/laws/strain_bond.hpp"
#include "dem/material.hpp"
#include "dem/platen.hpp"
#include "dem/platen3.hpp"
#include "dem/state3.hpp"

#include <string>
#include <vector>

namespace thermodem::dem {

struct FeatureScratch3; // dem/kernels3.hpp

struct ContactLawEntry {
    const char* keyword;
    /// One material's Params from its [[material]] table.
    LawParameters (*read)(ParameterSource&);
    /// The Params of every material pair (a·n + b, mixed by the law): a std::vector<Params>.
    LawParameters (*pair_table)(const std::vector<Material>&);
    /// The Params of a grain of a material (its `contact`) against a platen surface.
    LawParameters (*platen)(const LawParameters& material, const PlatenSurface&);
    /// The platens' Params (each Platen::contact) in order: a std::vector<Params>.
    LawParameters (*platen_table)(const std::vector<Platen>&);
    /// Upper bound of the contact stiffness (N/m) of one Params, for the critical time step.
    double (*stiffness_bound)(const LawParameters&);
    /// Returns the first pair over the overlap limit (contact_kernel in dem/kernels.hpp).
    int (*contacts)(const Grains&, ContactList&, const LawParameters& pair_table, double dt,
                    double overlap_limit);
    void (*platens)(const Grains&, PlatenContactList&, const std::vector<Platen>&,
                    const LawParameters& platen_table, double dt);
    /// 3D: the candidates' wrenches, this step's searched feature pairs (the springs found in
    /// `previous`) and the contacts at intact bonds' points (Bonds3::contact):
    /// feature_contact_kernel in dem/kernels3.hpp.
    void (*contacts3)(const Grains3&, Bonds3&, ContactCandidates3&,
                      const FeatureContacts3& previous, FeatureContacts3& current,
                      const LawParameters& pair_table, double dt, std::vector<FeatureScratch3>&);
    /// 3D platens (platen_kernel3): each grain's platen wrench, each platen's reaction.
    void (*platens3)(const Grains3&, std::vector<Platen3>&, const FeatureContacts3& previous,
                     FeatureContacts3& current, std::vector<Wrench3>& platen_wrench, double dt,
                     std::vector<FeatureScratch3>&);
};

struct BondLawEntry {
    const char* keyword;
    LawParameters (*read)(ParameterSource&);
    LawParameters (*pair_table)(const std::vector<Material>&);
    /// Upper bound of the moduli (Pa) of one Params, for the critical time step.
    double (*modulus_bound)(const LawParameters&);
    /// M_n (Pa) of one material pair of the table: the bond's normal stiffness is M_n A / L0.
    double (*normal_modulus)(const LawParameters& pair_table, int pair);
    void (*bonds)(const Grains&, Bonds&, const LawParameters& pair_table,
                  std::vector<std::uint8_t>& just_broken);
    BondFailure (*failure)(const Bonds&, int bond, const LawParameters& pair_table);
    /// 3D bonds at shared faces (face_bond_kernel in dem/kernels3.hpp).
    void (*bonds3)(const Grains3&, Bonds3&, const LawParameters& pair_table,
                   std::vector<std::uint8_t>& just_broken);
};

const std::vector<ContactLawEntry>& contact_laws();
const std::vector<BondLawEntry>& bond_laws();
/// The entry for a keyword; throws InputError listing the known keywords otherwise.
const ContactLawEntry& contact_law(const std::string& keyword);
const BondLawEntry& bond_law(const std::string& keyword);

/// The [[material]] keys a law's `read` looks at (found by running it on a recording source),
/// so that a key of another law is refused by naming the law that reads it.
std::vector<std::string> parameter_keys(LawParameters (*read)(ParameterSource&));

} // namespace thermodem::dem
