// `settler demo`: the fluid demo, a lid-driven cavity written as HDF5/XDMF fields.
#include <unistd.h>

#include <cstdio>
#include <memory>

#include "demo/cavity.hpp"
#include "verbs.hpp"

namespace settler::cli {

void add_demo(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "demo",
      "Run a 3D lid-driven cavity and write velocity, pressure and vorticity fields (volume and "
      "mid-plane slices) as HDF5 with an XDMF index for ParaView");
  auto o = std::make_shared<demo::CavityOptions>();
  auto collision = std::make_shared<std::string>("mrt");
  auto precision = std::make_shared<std::string>("double");
  auto out = std::make_shared<std::string>(o->out.string());
  cmd->add_option("--size", o->size, "Cells per edge of the cube")->capture_default_str();
  cmd->add_option("--re", o->reynolds, "Reynolds number of the lid")->capture_default_str();
  cmd->add_option("--steps", o->steps, "Time steps (default: ten lid passages)");
  cmd->add_option("--snapshots", o->snapshots, "Field snapshots over the run")
      ->capture_default_str();
  cmd->add_option("--collision", *collision, "Collision operator")
      ->check(CLI::IsMember(enum_names(lattice::CollisionKind{}).names()))
      ->capture_default_str();
  cmd->add_option("--precision", *precision, "Storage precision")
      ->check(CLI::IsMember(enum_names(lattice::Precision{}).names()))
      ->capture_default_str();
  cmd->add_option("--out", *out, "Output directory")->capture_default_str();
  cmd->callback([o, collision, precision, out] {
    o->collision = enum_from_name<lattice::CollisionKind>(*collision, "--collision");
    o->precision = enum_from_name<lattice::Precision>(*precision, "--precision");
    o->out = *out;
    const bool tty = isatty(fileno(stderr));
    std::fprintf(stderr, "lid-driven cavity %d^3, Re %g, %s/%s -> %s\n", o->size, o->reynolds,
                 collision->c_str(), precision->c_str(), out->c_str());
    const auto r = demo::run_cavity(*o, [tty](const std::string& line) {
      std::fprintf(stderr, tty ? "\r%s" : "%s\n", line.c_str());
      std::fflush(stderr);
    });
    if (tty) std::fputc('\n', stderr);
    std::printf("done: %ld steps in %.1f s (%.1f MLUPS, tau %.4f), %d snapshots\n", r.steps,
                r.seconds, r.mlups, r.tau, r.snapshots);
    std::printf("open %s in ParaView\n", r.index.c_str());
  });
}

}  // namespace settler::cli
