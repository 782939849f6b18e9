// The effects a two-disk scene is made of (see effect.hpp for the stages).
#pragma once

#include <memory>
#include <stdexcept>

#include "contact/contact_model.hpp"  // contact::Wall
#include "scene/effect.hpp"

namespace settler::scene {

// The fused stream-collide sweep.
template <class T>
std::unique_ptr<Effect<T>> make_collide_stream();

// Ghost slots of the box faces (periodic, walls, inlets, outlets). The scene builder names it
// by what the faces hold: "periodic", "walls" or "periodic+walls".
template <class T>
std::unique_ptr<Effect<T>> make_walls(const std::string& name = "walls");

// Bounce-back on the bodies and the momentum exchange; refilling only if a body moves.
//
// The momentum of the cells a moving body covers or uncovers arrives in lumps: a thin disk
// falling broadside at 0.04 cells/step sweeps a few cells a step, and the lumps scatter its
// force by 70 % of its weight at d_eq = 8 (measured), which is what rattles a resting contact.
// With impulse_relaxation = N > 1 the lumps go into a reservoir per body that releases 1/N of
// its content each step: every bit of momentum still reaches the body (nothing is lost; the
// reservoir holds what is not yet released), smeared over about N steps as a continuous sweep
// would deliver it. N = 1 hands each lump over in its own step.
//
// Whether those lumps reach the body at all depends on the exchange (cover_impulses auto): with
// Ladd's conventional exchange they must, or fluid + bodies do not conserve momentum; with the
// paper's Galilean-invariant exchange (Wen et al. 2014) they must not: its u_w terms already
// account for the moving surface, and adding the lumps as well counts the swept fluid twice.
// Measured on a settling AR 0.1 disk, target Re_dc 250, d_eq 8 (docs/VALIDATION.md): Galilean with
// the lumps C_D 1.74, Galilean without 1.33, conventional with 1.36, Clift 1.17.
using coupling::CoverImpulses;  // declared beside the exchange it depends on
template <class T>
std::unique_ptr<Effect<T>> make_bounce_back(
    lattice::FluidLattice<T>& fluid, coupling::Interpolation interpolation,
    coupling::MomentumExchange exchange, int impulse_relaxation = 1,
    const std::string& name = "bounce_back", CoverImpulses cover = CoverImpulses::automatic,
    bool conserve_mass = true, coupling::Refill refill = coupling::Refill::neighbour,
    coupling::MassReturn mass_return = coupling::MassReturn::rest);

// (rho_s - rho_f) V g on every free body: the fluid carries no hydrostatic gradient. Gravity is
// scaled by the Reynolds controller's GravityScale (scene/reynolds_control.hpp); tank_force, the
// tank bottom's uniform force density on the fluid at scale 1 (scene.tank_bottom; zero without),
// follows the same scale; fluid_force, the scene's own force on the fluid
// (scene.fluid.acceleration), is added unscaled.
template <class T>
std::unique_ptr<Effect<T>> make_gravity_buoyancy(const body::Vec3& g, double fluid_density,
                                                 const lattice::Vec3& tank_force = {},
                                                 const lattice::Vec3& fluid_force = {});

// Newton-Euler for free and prescribed bodies. With averaging, the hydrodynamic force used is
// the mean of this step's and the last step's, which damps the added-mass instability of
// explicit coupling for light bodies (Ladd 1994). A body whose surface would move more than
// max_surface_speed cells per step is stopped with a BodyTooFast error: the links and refilling
// assume the surface crosses at most a fraction of a cell per step.
struct BodyTooFast : std::runtime_error {
  using std::runtime_error::runtime_error;
};
//
// What every integrator shares: the loads of the step (that force and the external wrenches),
// the advance (its own), the surface-speed check after it, and last step's hydrodynamic wrench
// as its memory. integrate_bodies advances each body alone; contacts (scene/contacts.hpp)
// advances them together in sub-steps with lubrication and solid contact.
template <class T>
class BodyIntegrator : public Effect<T> {
 public:
  BodyIntegrator(bool average_hydrodynamic_force, double max_surface_speed)
      : average_(average_hydrodynamic_force), max_speed_(max_surface_speed) {}
  unsigned stages() const final { return kIntegrate; }
  void run(Stage, World<T>& w) final;
  void save(State& s) const override;
  void restore(const State& s) override;

 private:
  virtual void advance(World<T>& w, const std::vector<coupling::Wrench>& loads) = 0;
  bool average_;
  double max_speed_;
  std::vector<coupling::Wrench> last_, loads_;
};

template <class T>
std::unique_ptr<Effect<T>> make_integrate_bodies(bool average_hydrodynamic_force,
                                                 double max_surface_speed = 0.25);

// The domain's wall faces as planes for the contact model. The coupling places node i at
// i + 1/2 (cells span [i, i + 1)), and half-way bounce-back puts each wall half a cell outside
// the outermost fluid nodes: at x = 0 and x = nx (and likewise in y and z).
std::vector<contact::Wall> domain_walls(const lattice::FluidConfig& cfg);

}  // namespace settler::scene
