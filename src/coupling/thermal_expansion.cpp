#include "coupling/thermal_expansion.hpp"

#include "common/errors.hpp"

#include <algorithm>
#include <fmt/format.h>

namespace thermodem::coupling {

const char* expansion_keyword(ExpansionModel model) {
    return model == ExpansionModel::homothetic ? "homothetic" : "sweep_radius";
}

ExpansionModel expansion_model(const std::string& keyword) {
    if (keyword == "homothetic") return ExpansionModel::homothetic;
    if (keyword == "sweep_radius") return ExpansionModel::sweep_radius;
    throw InputError(fmt::format("unknown thermal expansion model '{}'; allowed: homothetic, "
                                 "sweep_radius",
                                 keyword));
}

dem::GrainShapes thermal_shapes(const dem::Grains& grains,
                                const std::vector<dem::Material>& materials,
                                double reference_temperature, ExpansionModel model) {
    const int n = grains.size();
    dem::GrainShapes shape{std::vector<double>(n), std::vector<double>(n, 1.0)};
    int collapsed = -1; // the highest collapsed grain: the same at any thread count
#pragma omp parallel for schedule(static) reduction(max : collapsed)
    for (int g = 0; g < n; ++g) {
        const double alpha = materials[grains.material[g]].thermal_expansion;
        const double change = grains.temperature[g] - reference_temperature;
        if (model == ExpansionModel::homothetic) {
            shape.scale[g] = homothetic_scale(alpha, change);
            shape.radius[g] = shape.scale[g] * grains.radius0[g];
        } else {
            shape.radius[g] =
                expanded_sweep_radius(grains.radius0[g], alpha, grains.char_length[g], change);
        }
        if (!(shape.radius[g] > 0.0) || !(shape.scale[g] > 0.0)) collapsed = std::max(collapsed, g);
    }
    if (collapsed >= 0)
        throw RunError(fmt::format(
            "grain {} at {:.4g} °C: thermal contraction ({} expansion) shrinks its sweep radius "
            "r0 = {:.4g} m to {:.4g} m and its scale to {:.4g}; use a smaller temperature drop "
            "(or, with sweep_radius expansion, a larger sweep radius)",
            collapsed, grains.temperature[collapsed], expansion_keyword(model),
            grains.radius0[collapsed], shape.radius[collapsed], shape.scale[collapsed]));
    return shape;
}

void apply_thermal_expansion(dem::World& world, double reference_temperature,
                             ExpansionModel model) {
    world.set_shapes(
        thermal_shapes(world.grains(), world.materials(), reference_temperature, model));
}

} // namespace thermodem::coupling
