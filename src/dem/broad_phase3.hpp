// The 3D broad phase: a uniform cell grid over the grains' bounding spheres with a Verlet skin.
// It lists the candidate grain pairs whose spheres (radius: farthest core vertex + r, the same
// in every orientation) are closer than the skin, and for each the candidate features that can
// touch (dem/polyhedron_contact.hpp, candidate_features; pairs with none are dropped), but not
// for the pairs the caller lists later (an intact bond's grains, which touch at the bond's points
// while it holds: World3 lists their features when the bond breaks). It is
// rebuilt only when some grain's points may have moved by more than half the skin since the
// last build (Grains3::travel: its vertices' largest displacements, translation and rotation). Each
// grain looks at the 3×3×3 cells around it: the cost is linear in the number of grains.
#pragma once

#include "common/state_io.hpp"
#include "dem/state3.hpp"

#include <functional>
#include <vector>

namespace thermodem::dem {

class BroadPhase3 {
  public:
    explicit BroadPhase3(double skin = 0.0) : skin_(skin) {}

    double skin() const { return skin_; }
    int rebuilds() const { return rebuilds_; }

    /// True when the candidates listed last may miss a touching pair.
    bool needs_rebuild(const Grains3& grains) const;

    /// Lists every pair a < b within reach that has candidate features, sorted by (a, b), with
    /// its material pair a·n + b (n materials); sets every grain's travel to 0. A pair for which
    /// `listed_later(a, b)` is true is kept, when it has candidate features, with an empty range
    /// (its features not listed).
    void rebuild(Grains3& grains, int material_count,
                 const std::function<bool(int, int)>& listed_later, ContactCandidates3& candidates);

    /// Its skin, rebuild count and whether it has built (checkpoints: with the grains' travels
    /// they decide the next rebuild; the candidate lists it built are saved by World3::save).
    void save(StateSink& sink) const;
    /// Throws InputError for a saved skin that is not a positive finite number.
    void restore(StateSource& source);

  private:
    void list_features(const Grains3& grains, const std::function<bool(int, int)>& listed_later,
                       ContactCandidates3& candidates) const;

    double skin_;
    int rebuilds_ = 0;
    bool built_ = false;
};

} // namespace thermodem::dem
