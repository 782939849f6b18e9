// The paper's set-up for the validation programs (see paper_setup.hpp), from the pieces of the
// two-disk scene builder so that both always describe the same set-up.
#include "paper_setup.hpp"

#include "analysis/observables.hpp"
#include "scene/two_disk.hpp"

namespace settler::validation {

scene::Scene paper_scene(double deq, double nu, std::int64_t steps) {
  scene::Scene s;
  s.name = "the paper's box, d_eq " + std::to_string(deq);
  s.shape = scene::paper_shape(deq);
  s.faces = scene::paper_faces();
  s.viscosity = nu;
  s.steps = steps;
  return s;
}

scene::BodySpec paper_disk(const scene::Scene& s, const std::string& name, double dc, double lc,
                           double rho, double below_top, double theta0) {
  scene::BodySpec b;
  b.name = name;
  b.shape = "cylinder";
  b.diameter = dc;
  b.length = lc;
  b.density = rho;
  b.initial.position = body::Vec3(0.5 * s.shape.nx, s.shape.ny - below_top, 0.5 * s.shape.nz);
  b.initial.orientation = scene::pitch_orientation(theta0);
  return b;
}

double pitch_degrees(const body::RigidBody& b) {
  return analysis::pitch_degrees(b.axis());
}

FluidChoice fluid_for_reynolds(double re, double u, double dc, double deq, double rho) {
  return {u * dc / re, scene::gravity_for_reynolds(re, u, dc, deq, rho)};
}

}  // namespace settler::validation
