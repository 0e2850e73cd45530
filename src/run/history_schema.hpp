// The columns of a run's history.csv, each once: its name, unit, meaning and how to get its
// value from the run's state at a record (`Sample`). The schema writes the header, each row,
// and the column description of summary.json ("history_columns"), so the three cannot drift
// apart.
#pragma once

#include "measure/measurements.hpp"

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace thermodem::run {

template <class Sample> class HistorySchema {
  public:
    struct Column {
        std::string name;
        std::string unit; ///< SI unit ("1" for a pure number or a count)
        std::string meaning;
        std::function<double(const Sample&)> value;
    };

    void add(std::string name, std::string unit, std::string meaning,
             std::function<double(const Sample&)> value) {
        columns_.push_back(
            {std::move(name), std::move(unit), std::move(meaning), std::move(value)});
    }

    std::vector<std::string> names() const {
        std::vector<std::string> n;
        for (const Column& c : columns_)
            n.push_back(c.name);
        return n;
    }
    std::size_t size() const { return columns_.size(); }

    std::vector<double> row(const Sample& s) const {
        std::vector<double> v;
        v.reserve(columns_.size());
        for (const Column& c : columns_)
            v.push_back(c.value(s));
        return v;
    }

    /// summary.json's "history_columns": [{name, unit, meaning}, ...] in the file's order.
    nlohmann::json description() const {
        nlohmann::json j = nlohmann::json::array();
        for (const Column& c : columns_)
            j.push_back({{"name", c.name}, {"unit", c.unit}, {"meaning", c.meaning}});
        return j;
    }

  private:
    std::vector<Column> columns_;
};

/// The columns every run with grains records from its measure::Snapshot (a Sample with a
/// `snapshot` member): contacts, intact bonds and cracks by mode, then the mean stress.
template <class Sample>
void add_contact_and_crack_columns(HistorySchema<Sample>& h,
                                   const std::string& contacts_meaning = "contacts in touch") {
    using S = const Sample&;
    h.add("contacts_touching", "1", contacts_meaning,
          [](S x) { return static_cast<double>(x.snapshot.contacts_touching); });
    h.add("bonds_intact", "1", "intact bonds",
          [](S x) { return static_cast<double>(x.snapshot.bonds_intact); });
    h.add("cracks_tensile", "1", "bonds broken in tension (mode I) so far",
          [](S x) { return static_cast<double>(x.snapshot.cracks_tensile); });
    h.add("cracks_shear", "1", "bonds broken in shear (mode II) so far",
          [](S x) { return static_cast<double>(x.snapshot.cracks_shear); });
}

template <class Sample> void add_mean_stress_columns(HistorySchema<Sample>& h) {
    using S = const Sample&;
    h.add("stress_xx_Pa", "Pa", "σ_xx: volume mean of the free grains' Love–Weber stresses",
          [](S x) { return x.snapshot.mean_stress(0, 0); });
    h.add("stress_yy_Pa", "Pa", "σ_yy (the same mean)",
          [](S x) { return x.snapshot.mean_stress(1, 1); });
    h.add("stress_xy_Pa", "Pa", "σ_xy (the same mean)",
          [](S x) { return x.snapshot.mean_stress(0, 1); });
}

/// history.csv of a mechanical run (2D or 3D; Sample: a `snapshot` with kinetic_energy,
/// unbalanced_force_ratio, platens[p].{normal_force, stress, displacement} and axial_strain, and
/// an optional `specimen` with axial and lateral strains): the state, contacts and cracks, the
/// stresses (`add_stress`), each platen (its stress: `platen_stress_meaning`; what a contact is:
/// `contacts_meaning`), the compression
/// between the first two platens and, with `specimen_strains`, the specimen's own strains.
template <class Sample, class AddStress>
HistorySchema<Sample> mechanical_history(const std::vector<std::string>& platen_names,
                                         const std::string& platen_stress_meaning,
                                         const std::string& contacts_meaning, bool specimen_strains,
                                         AddStress add_stress) {
    using S = const Sample&;
    HistorySchema<Sample> h;
    h.add("step", "1", "DEM step", [](S x) { return static_cast<double>(x.snapshot.step); });
    h.add("time_s", "s", "simulated time", [](S x) { return x.snapshot.time; });
    h.add("kinetic_energy_J", "J", "kinetic energy of the grains (translation and rotation)",
          [](S x) { return x.snapshot.kinetic_energy; });
    h.add("unbalanced_force_ratio", "1",
          "mean unbalanced force over mean interaction force (0 in equilibrium)",
          [](S x) { return x.snapshot.unbalanced_force_ratio; });
    add_contact_and_crack_columns(h, contacts_meaning);
    add_stress(h);
    for (std::size_t p = 0; p < platen_names.size(); ++p) {
        const std::string& name = platen_names[p];
        h.add("platen_" + name + "_force_N", "N", "normal force of the grains on the platen",
              [p](S x) { return x.snapshot.platens[p].normal_force; });
        h.add("platen_" + name + "_stress_Pa", "Pa", platen_stress_meaning,
              [p](S x) { return x.snapshot.platens[p].stress; });
        h.add("platen_" + name + "_displacement_m", "m", "distance moved toward the specimen",
              [p](S x) { return x.snapshot.platens[p].displacement; });
    }
    if (platen_names.size() >= 2) {
        h.add("axial_strain", "1", "platen strain: closing of the first two platens / height",
              [](S x) { return x.snapshot.axial_strain; });
        h.add("axial_stress_Pa", "Pa", "mean stress of the first two platens", [](S x) {
            return 0.5 * (x.snapshot.platens[0].stress + x.snapshot.platens[1].stress);
        });
    }
    if (specimen_strains) {
        h.add("specimen_axial_strain", "1",
              "axial strain of the specimen (affine fit of the grain centres; compression > 0)",
              [](S x) { return x.specimen->axial; });
        h.add("lateral_strain", "1", "lateral strain of the specimen (same fit; extension > 0)",
              [](S x) { return x.specimen->lateral; });
    }
    return h;
}

} // namespace thermodem::run
