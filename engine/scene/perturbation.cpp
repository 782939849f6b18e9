// The release perturbation (see perturbation.hpp).
#include "scene/perturbation.hpp"

#include <cmath>
#include <numbers>

namespace settler::scene {

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// Uniform in [-1, 1], the k-th draw of body `index` under `seed`.
double draw(std::int64_t seed, std::size_t index, int k) {
  const std::uint64_t x =
      splitmix64(splitmix64(std::uint64_t(seed)) ^ splitmix64(2 * std::uint64_t(index) + k));
  return double(x >> 11) * 0x1.0p-52 - 1.0;
}

}  // namespace

const params::Section<ReleasePerturbation>& perturbation_table() {
  static const params::Section<ReleasePerturbation> t = [] {
    params::Section<ReleasePerturbation> s(
        "A seeded perturbation of each free body's release (docs/SCENES.md): its axis turned "
        "towards +x (out of the y-z plane) by up to tilt degrees, its centre moved along x by "
        "up to offset of its volume-equivalent diameters; zero leaves the release as given.");
    s.number("tilt", &ReleasePerturbation::tilt, params::Range::between(0, 10).in("degrees"),
             "the largest turn of an axis out of the y-z plane")
        .number("offset", &ReleasePerturbation::offset, params::Range::between(0, 1),
                "the largest move along x, in the body's volume-equivalent diameters")
        .integer("seed", &ReleasePerturbation::seed, 0, std::int64_t(1) << 53,
                 "equal seeds give bit-identical releases");
    return s;
  }();
  return t;
}

body::Pose perturbed_release(const body::Pose& release, const ReleasePerturbation& p,
                             std::size_t index, double deq) {
  if (!p.any()) return release;
  body::Pose out = release;
  const body::Vec3 axis = release.orientation * body::Vec3::UnitZ();
  const body::Vec3 turn = axis.cross(body::Vec3::UnitX());
  if (p.tilt != 0 && turn.norm() > 1e-9) {
    const double angle = draw(p.seed, index, 0) * p.tilt * std::numbers::pi / 180;
    out.orientation = body::Quat(Eigen::AngleAxisd(angle, turn.normalized())) * release.orientation;
    out.orientation.normalize();
  }
  out.position.x() += draw(p.seed, index, 1) * p.offset * deq;
  return out;
}

}  // namespace settler::scene
