// Section 5 observables (see observables.hpp).
#include "analysis/observables.hpp"
#include "io/atomic_file.hpp"

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace settler::analysis {

using body::Vec3;

namespace {
constexpr double kDeg = 180 / std::numbers::pi;
Vec3 line_up(Vec3 a) {
  return a.y() < 0 || (a.y() == 0 && a.z() < 0) ? Vec3(-a) : a;
}
}  // namespace

double pitch_degrees(const Vec3& axis) {
  const Vec3 a = line_up(axis.normalized());
  return std::atan2(a.z(), a.y()) * kDeg;
}

double yaw_degrees(const Vec3& axis) {
  const Vec3 a = line_up(axis.normalized());
  return std::atan2(a.x(), std::hypot(a.y(), a.z())) * kDeg;
}

Observables observables(const io::Trajectory& t, double deq, double weight, double nu,
                        const Vec3& down_in) {
  if (!(deq > 0) || !(weight > 0) || !(nu > 0))
    throw std::invalid_argument("observables: d_eq, the weight and nu must be positive");
  Observables o;
  const auto& rows = t.bodies();
  if (rows.empty() || rows[0].empty()) return o;
  const std::size_t n = rows[0].size(), nb = rows.size();
  for (const auto& r : rows)
    if (r.size() != n) throw std::invalid_argument("observables: bodies with different row counts");
  const Vec3 down = down_in.norm() > 0 ? Vec3(down_in.normalized()) : Vec3(0, -1, 0);
  // The leading body: the lowest (farthest along gravity) over the second half (it may change
  // during a run, eq 5.2 takes the one that leads at the terminal state).
  double lowest = -1e300;
  for (std::size_t b = 0; b < nb; ++b) {
    double depth = 0;
    for (std::size_t i = n / 2; i < n; ++i) depth += rows[b][i].pose.position.dot(down);
    if (depth > lowest) lowest = depth, o.leading = int(b);
  }
  o.bodies.resize(nb);
  for (std::size_t b = 0; b < nb; ++b) o.bodies[b].name = t.names()[b];
  const double y0 = rows[o.leading][0].pose.position.y();
  double u_sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    o.step.push_back(rows[0][i].step);
    o.time.push_back(rows[0][i].time);
    o.y_star.push_back((y0 - rows[o.leading][i].pose.position.y()) / deq);
    if (i >= n / 2) u_sum += rows[o.leading][i].pose.velocity.dot(down);
    if (nb == 2)
      o.d_star.push_back((rows[0][i].pose.position - rows[1][i].pose.position).norm() / deq);
    for (std::size_t b = 0; b < nb; ++b) {
      const auto& r = rows[b][i];
      auto& s = o.bodies[b];
      const Vec3 axis = r.pose.orientation * Vec3::UnitZ();
      s.z_star.push_back((r.pose.position.z() - rows[b][0].pose.position.z()) / deq);
      s.x_star.push_back((r.pose.position.x() - rows[b][0].pose.position.x()) / deq);
      s.theta.push_back(pitch_degrees(axis));
      s.phi.push_back(yaw_degrees(axis));
      const double wl = r.pose.angular_velocity.dot(axis);
      const double wd = (r.pose.angular_velocity - wl * axis).norm();
      s.omega_ratio.push_back(wd > 0 ? std::abs(wl) / wd : 0.0);
      s.position.push_back(r.pose.position);
      s.velocity.push_back(r.pose.velocity);
      s.force.push_back(r.hydro.force);
      s.torque.push_back(r.hydro.torque);
      if (nb == 2) {
        const Vec3 nji = (r.pose.position - rows[1 - b][i].pose.position).normalized();
        s.fh_star.push_back(r.hydro.force.dot(nji) / weight);
        s.fl_star.push_back((r.lubrication.force + r.contact.force).dot(nji) / weight);
      }
    }
  }
  o.settling_speed = u_sum / double(n - n / 2);
  o.re_measured = o.settling_speed * deq / nu;
  return o;
}

void write_csv(const Observables& o, const std::filesystem::path& path, const SiScale* si) {
  std::ostringstream out;
  out << "step,Y*";
  if (si) out << ",t_s";
  if (!o.d_star.empty()) out << ",D*";
  for (const auto& b : o.bodies) {
    out << fmt::format(",Z*_{0},X*_{0},theta_{0},phi_{0},omega_l/omega_d_{0}", b.name);
    if (!b.fh_star.empty()) out << fmt::format(",F_H*_{0},F_L*_{0}", b.name);
    out << fmt::format(
        ",x_{0},y_{0},z_{0},u_{0},v_{0},w_{0},Fx_{0},Fy_{0},Fz_{0},Tx_{0},Ty_{0},Tz_{0}", b.name);
    if (si)
      out << fmt::format(
          ",x_m_{0},y_m_{0},z_m_{0},u_m/s_{0},v_m/s_{0},w_m/s_{0},Fx_N_{0},Fy_N_{0},Fz_N_{0},"
          "Tx_Nm_{0},Ty_Nm_{0},Tz_Nm_{0}",
          b.name);
  }
  out << "\n";
  const auto triple = [&out](const Vec3& v, double scale) {
    out << fmt::format(",{:.8g},{:.8g},{:.8g}", v.x() * scale, v.y() * scale, v.z() * scale);
  };
  for (std::size_t i = 0; i < o.step.size(); ++i) {
    out << o.step[i] << "," << fmt::format("{:.6g}", o.y_star[i]);
    if (si) out << fmt::format(",{:.8g}", o.time[i] * si->dt);
    if (!o.d_star.empty()) out << fmt::format(",{:.6g}", o.d_star[i]);
    for (const auto& b : o.bodies) {
      out << fmt::format(",{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}", b.z_star[i], b.x_star[i],
                         b.theta[i], b.phi[i], b.omega_ratio[i]);
      if (!b.fh_star.empty()) out << fmt::format(",{:.6g},{:.6g}", b.fh_star[i], b.fl_star[i]);
      triple(b.position[i], 1);
      triple(b.velocity[i], 1);
      triple(b.force[i], 1);
      triple(b.torque[i], 1);
      if (si) {
        const double newton = si->mass * si->dx / (si->dt * si->dt);
        triple(b.position[i], si->dx);
        triple(b.velocity[i], si->dx / si->dt);
        triple(b.force[i], newton);
        triple(b.torque[i], newton * si->dx);
      }
    }
    out << "\n";
  }
  io::write_atomically(path, out.str());
}

}  // namespace settler::analysis
