// The 3D kernels (dem/kernels3.hpp) of the built-in laws, declared instantiated elsewhere: in
// dem/laws/law_kernels3.cpp, a unit compiled without fused multiply-add contraction like the
// rest of the 3D step (src/CMakeLists.txt), so that their bits do not depend on where a
// compiler inlines them. A law defined elsewhere (a test's, a user's) instantiates them where
// its table row is made, as any template.
#pragma once

#include "dem/kernels3.hpp"
#include "dem/laws/linear_spring_contact.hpp"
#include "dem/laws/mechsys_bond.hpp"
#include "dem/laws/strain_bond.hpp"
#include "dem/laws/tension_shear_bond.hpp"

namespace thermodem::dem {

extern template void feature_contact_kernel<LinearSpringContact>(
    const Grains3&, Bonds3&, ContactCandidates3&, const FeatureContacts3&, FeatureContacts3&,
    const std::vector<LinearSpringContact::Params>&, double, std::vector<FeatureScratch3>&);
extern template void platen_kernel3<LinearSpringContact>(const Grains3&, std::vector<Platen3>&,
                                                         const FeatureContacts3&, FeatureContacts3&,
                                                         std::vector<Wrench3>&, double,
                                                         std::vector<FeatureScratch3>&);
extern template void face_bond_kernel<StrainBond>(const Grains3&, Bonds3&,
                                                  const std::vector<StrainBond::Params>&,
                                                  std::vector<std::uint8_t>&);
extern template void
face_bond_kernel<TensionShearBond>(const Grains3&, Bonds3&,
                                   const std::vector<TensionShearBond::Params>&,
                                   std::vector<std::uint8_t>&);
extern template void face_bond_kernel<MechSysBond>(const Grains3&, Bonds3&,
                                                   const std::vector<MechSysBond::Params>&,
                                                   std::vector<std::uint8_t>&);

} // namespace thermodem::dem
