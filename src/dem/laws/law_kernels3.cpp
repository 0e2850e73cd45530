// The 3D kernels of the built-in laws (dem/laws/law_table.cpp), instantiated in this unit
// compiled without fused multiply-add contraction (dem/laws/law_kernels3.hpp). A new built-in
// law adds its lines here and there.
#include "dem/laws/law_kernels3.hpp"

namespace thermodem::dem {

template void feature_contact_kernel<LinearSpringContact>(
    const Grains3&, Bonds3&, ContactCandidates3&, const FeatureContacts3&, FeatureContacts3&,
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
