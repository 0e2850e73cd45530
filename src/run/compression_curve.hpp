// The stress–strain record of a laboratory compression between two platens, and the elastic
// constants fitted to it: shared by the 2D and 3D mechanical runs.
#pragma once

#include "io/checkpoint.hpp"
#include "io/scenario.hpp"
#include "thermodem/simulation.hpp"

#include <cstddef>
#include <limits>
#include <vector>

namespace thermodem::run {

/// Stress–strain record of a compression between the first two platens. A compression test
/// also records the specimen's own strains (affine fit of the grain centres, like strain
/// gauges on a laboratory specimen), free of the platen contacts' compliance.
struct CompressionCurve {
    std::vector<double> strain, stress; ///< platen strain (compression > 0), stress (Pa)
    std::vector<double> axial;          ///< specimen axial strain (compression > 0)
    std::vector<double> lateral;        ///< specimen lateral strain (extension > 0)
    std::size_t peak = 0;

    void add(double e, double s) {
        strain.push_back(e);
        stress.push_back(s);
        if (s > stress[peak]) peak = stress.size() - 1;
    }
    double peak_stress() const { return stress.empty() ? 0.0 : stress[peak]; }
    /// Past a peak above the seating stress (Pa): the post-peak stop rules are armed.
    bool past_peak(double seating_stress) const {
        return peak + 1 < stress.size() && peak_stress() > seating_stress;
    }
    /// Past such a peak and the load below `fraction` of it.
    bool fallen_below(double fraction, double seating_stress) const {
        return past_peak(seating_stress) && stress.back() < fraction * peak_stress();
    }
    bool specimen_strains() const { return !strain.empty() && axial.size() == strain.size(); }
    /// Young's modulus: least-squares slope of stress over the specimen strain (the platen
    /// strain when the specimen's is not measured), pre-peak points with stress in [10%, 50%]
    /// of the peak.
    double modulus() const { return elastic_slope(specimen_strains() ? axial : strain, stress); }
    /// The same slope over the platen strain (includes the platen contacts' compliance).
    double platen_modulus() const { return elastic_slope(strain, stress); }
    /// Poisson's ratio ν = dε_lateral/dε_axial of the specimen over the same points.
    double poisson_ratio() const {
        if (!specimen_strains()) return std::numeric_limits<double>::quiet_NaN();
        return elastic_slope(axial, lateral);
    }

  private:
    double elastic_slope(const std::vector<double>& x, const std::vector<double>& y) const {
        double sx = 0, sy = 0, sxx = 0, sxy = 0;
        int n = 0;
        for (std::size_t i = 0; i <= peak && i < stress.size(); ++i) {
            if (stress[i] < 0.1 * peak_stress() || stress[i] > 0.5 * peak_stress()) continue;
            sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
            ++n;
        }
        if (n < 3) return std::numeric_limits<double>::quiet_NaN();
        return (n * sxy - sx * sy) / (n * sxx - sx * sx);
    }
};

/// The curve into a checkpoint's loop state (with the specimen strains as named series).
inline void save_curve(const CompressionCurve& c, io::RunLoopState& st) {
    st.curve_strain = c.strain;
    st.curve_stress = c.stress;
    st.curve_peak = static_cast<std::int64_t>(c.peak);
    st.series["specimen_axial_strain"] = c.axial;
    st.series["specimen_lateral_strain"] = c.lateral;
}

/// The curve of a checkpoint's loop state.
inline void restore_curve(CompressionCurve& c, const io::RunLoopState& st) {
    c.strain = st.curve_strain;
    c.stress = st.curve_stress;
    c.axial = st.series_of("specimen_axial_strain");
    c.lateral = st.series_of("specimen_lateral_strain");
    c.peak = static_cast<std::size_t>(st.curve_peak);
}

/// The stop rule ([stop], a [test]'s) a record of the curve at platen strain `axial_strain`
/// meets: the strain cap, else the fall after the peak, else none (running).
inline StopReason curve_stop(const io::Scenario& sc, const CompressionCurve& c,
                             double axial_strain) {
    if (sc.stop_at_axial_strain && axial_strain >= *sc.stop_at_axial_strain)
        return StopReason::axial_strain;
    if (sc.stop_after_peak_fraction &&
        c.fallen_below(*sc.stop_after_peak_fraction, sc.stop_seating_stress))
        return StopReason::after_peak_stress_fraction;
    return StopReason::running;
}

} // namespace thermodem::run
