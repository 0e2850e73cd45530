// The 3D broad phase: a uniform cell grid over the grains' bounding spheres with a Verlet skin.
// It lists the candidate grain pairs whose spheres (radius: farthest core vertex + r, the same
// in every orientation) are closer than the skin, and is rebuilt only when some grain's mass
// centre has moved by more than half the skin since the last build. Each grain looks at the
// 3×3×3 cells around it: the cost is linear in the number of grains.
#pragma once

#include "dem/state3.hpp"

#include <vector>

namespace thermodem::dem {

class BroadPhase3 {
  public:
    explicit BroadPhase3(double skin = 0.0) : skin_(skin) {}

    double skin() const { return skin_; }
    int rebuilds() const { return rebuilds_; }

    /// True when the candidates listed last may miss a touching pair.
    bool needs_rebuild(const Grains3& grains) const;

    /// Lists every pair a < b within reach, sorted by (a, b); `pair_params[a·n + b]`-style
    /// indices come from the grains' materials (n materials).
    void rebuild(const Grains3& grains, int material_count, ContactCandidates3& candidates);

  private:
    double skin_;
    int rebuilds_ = 0;
    std::vector<Vec3> ref_position_;
};

} // namespace thermodem::dem
