// The 3D force kernels (dem/kernels3.hpp) as the law table sees them: declared here, defined
// there, and instantiated for each law in dem/laws/law_kernels3.cpp. That unit is compiled
// without fused multiply-add contraction, like the rest of the 3D step (src/CMakeLists.txt),
// so the kernels' bits do not depend on where a compiler inlines them.
#pragma once

#include "dem/face_bond3.hpp"
#include "dem/platen3.hpp"
#include "dem/state3.hpp"
#include "dem/wrench.hpp"

#include <cstdint>
#include <vector>

namespace thermodem::dem {

struct FeatureScratch3;

template <class Law>
void feature_contact_kernel(const Grains3& g, ContactCandidates3& candidates,
                            const FeatureContacts3& previous, FeatureContacts3& current,
                            const std::vector<typename Law::Params>& params, double dt,
                            std::vector<FeatureScratch3>& scratch);

template <class Law>
void platen_kernel3(const Grains3& g, std::vector<Platen3>& platens,
                    const FeatureContacts3& previous, FeatureContacts3& current,
                    std::vector<Wrench3>& platen_wrench, double dt,
                    std::vector<FeatureScratch3>& scratch);

template <class Law>
void face_bond_kernel(const Grains3& g, Bonds3& b, const std::vector<typename Law::Params>& params,
                      std::vector<std::uint8_t>& just_broken);

} // namespace thermodem::dem
