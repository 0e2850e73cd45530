// Which thermal expansion model the grains follow (coupling/thermal_expansion.hpp).
#pragma once

#include <string>

namespace thermodem::coupling {

enum class ExpansionModel {
    homothetic,  ///< the grain scaled by 1 + α ΔT about its mass centre (default)
    sweep_radius ///< the paper's Eq. 8: r = r0 + α L_c ΔT on a rigid core
};

/// The scenario keyword of a model ([coupling] expansion) and back.
const char* expansion_keyword(ExpansionModel model);
ExpansionModel expansion_model(const std::string& keyword);

} // namespace thermodem::coupling
