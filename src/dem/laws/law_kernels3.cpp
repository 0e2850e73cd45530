// The 3D kernels of every law of the table (dem/laws/law_table.cpp), instantiated in this unit
// compiled without fused multiply-add contraction (dem/kernels3_decl.hpp). A new law adds its
// lines here; a missing one is a link error.
#include "dem/kernels3.hpp"
#include "dem/laws/linear_spring_contact.hpp"
#include "dem/laws/mechsys_bond.hpp"
#include "dem/laws/strain_bond.hpp"
#include "dem/laws/tension_shear_bond.hpp"

namespace thermodem::dem {

template void feature_contact_kernel<LinearSpringContact>(
    const Grains3&, ContactCandidates3&, const FeatureContacts3&, FeatureContacts3&,
    const std::vector<LinearSpringContact::Params>&, double, std::vector<FeatureScratch3>&);
template void platen_kernel3<LinearSpringContact>(const Grains3&, std::vector<Platen3>&,
                                                  const FeatureContacts3&, FeatureContacts3&,
                                                  std::vector<Wrench3>&, double,
                                                  std::vector<FeatureScratch3>&);
template void face_bond_kernel<StrainBond>(const Grains3&, Bonds3&,
                                           const std::vector<StrainBond::Params>&,
                                           std::vector<std::uint8_t>&);
template void face_bond_kernel<TensionShearBond>(const Grains3&, Bonds3&,
                                                 const std::vector<TensionShearBond::Params>&,
                                                 std::vector<std::uint8_t>&);
template void face_bond_kernel<MechSysBond>(const Grains3&, Bonds3&,
                                            const std::vector<MechSysBond::Params>&,
                                            std::vector<std::uint8_t>&);

} // namespace thermodem::dem
