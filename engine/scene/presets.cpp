// The fidelity presets (see presets.hpp); the figures behind each are in docs/ACCURACY.md.
#include "scene/presets.hpp"

#include <stdexcept>

namespace settler::scene {

const std::vector<FidelityPreset>& fidelity_presets() {
  static const std::vector<FidelityPreset> presets = {
      {"survey", 6, 0.04, lattice::CollisionKind::mrt, lattice::Precision::single,
       coupling::Interpolation::quadratic,
       "a first look at a region of the diagram, for disks thicker than AR 0.1 (I* >= ~0.02: AR "
       "0.1 is refused below d_eq 7.5): a settling disk's drag within 2.2 % of d_eq 12; 0.3 x "
       "standard's cost"},
      {"standard", 8, 0.04, lattice::CollisionKind::mrt, lattice::Precision::single,
       coupling::Interpolation::quadratic,
       "the service's default: a settling disk's drag within 1.3 % of d_eq 12; AR 0.1 disks are "
       "1.5 cells thick, the thinnest the validation accepts"},
      // u_ref stays 0.04 at d_eq 12: 0.06 moves the Re_dc 250 disk's drag by 1.2 % there, past
      // the 1 % the presets allow (ACCURACY.md "Fewer steps per job").
      {"fine", 12, 0.04, lattice::CollisionKind::mrt, lattice::Precision::single,
       coupling::Interpolation::quadratic,
       "checking a point: the study's reference resolution; a settling disk at Re_dc 249 within "
       "1 % of Clift; 5 x standard's cost"},
      // Float and u_ref 0.04, as fine: at d_eq 16 the Re_dc 250 disk in half moved 2.7 % from
      // u_ref 0.04 to 0.06, and its 0.04 run sits 3.8 % above Clift, so half at 0.04 is in question
      // until a float run at 0.04 separates the two (ACCURACY.md "Fewer steps per job").
      {"finer", 16, 0.04, lattice::CollisionKind::mrt, lattice::Precision::single,
       coupling::Interpolation::quadratic,
       "the resolution check of a fine campaign (its \"verify\"): AR 0.1 disks 3 cells thick; "
       "16 x standard's updates"},
      {"paper", 31.88, 0.04, lattice::CollisionKind::mrt, lattice::Precision::single,
       coupling::Interpolation::quadratic,
       "the paper's own resolution (section 3): for a cluster, about 250 x standard's cost"},
  };
  return presets;
}

std::vector<std::string> fidelity_preset_names() {
  std::vector<std::string> names;
  for (const auto& p : fidelity_presets()) names.push_back(p.name);
  return names;
}

const FidelityPreset& fidelity_preset(const std::string& name) {
  for (const auto& p : fidelity_presets())
    if (p.name == name) return p;
  std::string names;
  for (const auto& p : fidelity_presets()) names += (names.empty() ? "" : ", ") + p.name;
  throw std::invalid_argument("fidelity preset '" + name + "' is not one of " + names);
}

}  // namespace settler::scene
