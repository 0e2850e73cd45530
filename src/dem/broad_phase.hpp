// Broad phase: a uniform cell grid over grain bounding circles with a Verlet skin. It builds
// the candidate feature-pair lists (vertex–edge both ways, vertex–platen) for all features
// closer than r_i + r_j + skin, and is rebuilt only when some grain (or platen) has moved,
// rotated or grown by more than half the skin since the last build. Cost is linear in the
// number of grains (each grain looks at the 3×3 cells around it).
#pragma once

#include "common/state_io.hpp"
#include "dem/contacts.hpp"
#include "dem/grains.hpp"
#include "dem/platen.hpp"

#include <vector>

namespace thermodem::dem {

class BroadPhase {
  public:
    explicit BroadPhase(double skin) : skin_(skin) {}

    double skin() const { return skin_; }
    int rebuilds() const { return rebuilds_; }

    /// True when the lists built last may miss a touching pair.
    bool needs_rebuild(const Grains& grains, const std::vector<Platen>& platens) const;

    /// Rebuilds both candidate lists from the current world vertices, carrying the
    /// tangential springs of pairs that stay candidates. `pair_params(a, b)` gives the
    /// contact parameter index of a grain pair.
    template <class PairParams>
    void rebuild(const Grains& grains, const std::vector<Platen>& platens, ContactList& contacts,
                 PlatenContactList& platen_contacts, PairParams pair_params);

    /// The references of the last rebuild (checkpoints: the next rebuild step depends on them).
    void save(StateSink& sink) const;
    void restore(StateSource& source);

  private:
    std::vector<std::pair<int, int>> grain_pairs(const Grains& grains) const;
    void remember(const Grains& grains, const std::vector<Platen>& platens);

    double skin_;
    int rebuilds_ = 0;
    std::vector<Vec2> ref_position_;
    std::vector<double> ref_angle_;
    std::vector<double> ref_radius_;
    std::vector<double> ref_bound_radius_; ///< a core scaled by s moves its vertices by Δs |v|
    std::vector<Vec2> ref_platen_;
};

void merge_history(const ContactList& old_list, ContactList& new_list);
void merge_history(const PlatenContactList& old_list, PlatenContactList& new_list);

} // namespace thermodem::dem

#include "dem/broad_phase_impl.hpp"
