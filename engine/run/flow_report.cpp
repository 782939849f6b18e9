// The flow block of result.json (see flow_report.hpp).
#include "run/flow_report.hpp"

#include "analysis/flow_coefficients.hpp"

namespace settler::run {

using nlohmann::json;

json flow_report(const scene::Scene& s, const io::Trajectory& t) {
  const auto stream = scene::stream_velocity(s);
  if (!stream || t.bodies().empty() || t.bodies()[0].size() < 4) return nullptr;
  json bodies = json::object();
  for (std::size_t i = 0; i < s.bodies.size(); ++i) {
    const auto shape = scene::make_shape(s.bodies[i]);
    const auto c = analysis::flow_coefficients(t, int(i), *shape, *stream);
    json b = {
        {"C_D", c.drag},
        {"C_L_mean", c.lift_mean},
        {"C_L_rms", c.lift_rms},
        {"lift_direction", {c.lift_direction.x(), c.lift_direction.y(), c.lift_direction.z()}},
        {"strouhal", c.strouhal ? json(*c.strouhal) : json(nullptr)},
        {"reynolds", c.speed * c.length / s.viscosity},
        {"projected_area", c.area},
        {"length", c.length},
        {"rows", c.rows}};
    if (s.si.on) {
      b["projected_area_m2"] = c.area * s.si.dx * s.si.dx;
      b["length_m"] = c.length * s.si.dx;
      b["frequency_hz"] =
          c.strouhal ? json(*c.strouhal * c.speed / c.length / s.si.dt) : json(nullptr);
    }
    bodies[s.bodies[i].name] = b;
  }
  json out = {{"stream", {stream->x(), stream->y(), stream->z()}},
              {"method",
               "C_D = 2 F.e_U / (rho U^2 A), C_L along the transverse direction the force "
               "fluctuates most in, St = f D / U from the lift's upward crossings of its mean; "
               "means over the second half of the trajectory rows"},
              {"bodies", bodies}};
  if (s.si.on) out["stream_m_per_s"] = stream->norm() * s.si.dx / s.si.dt;
  return out;
}

}  // namespace settler::run
