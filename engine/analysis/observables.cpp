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

Observables observables(const io::Trajectory& t, double deq, double weight, double nu) {
  if (!(deq > 0) || !(weight > 0) || !(nu > 0))
    throw std::invalid_argument("observables: d_eq, the weight and nu must be positive");
  Observables o;
  const auto& rows = t.bodies();
  if (rows.empty() || rows[0].empty()) return o;
  const std::size_t n = rows[0].size(), nb = rows.size();
  for (const auto& r : rows)
    if (r.size() != n) throw std::invalid_argument("observables: bodies with different row counts");
  // The leading body: the lowest over the second half (it may change during a run, eq 5.2
  // takes the one that leads at the terminal state).
  double lowest = 1e300;
  for (std::size_t b = 0; b < nb; ++b) {
    double y = 0;
    for (std::size_t i = n / 2; i < n; ++i) y += rows[b][i].pose.position.y();
    if (y < lowest) lowest = y, o.leading = int(b);
  }
  o.bodies.resize(nb);
  for (std::size_t b = 0; b < nb; ++b) o.bodies[b].name = t.names()[b];
  const double y0 = rows[o.leading][0].pose.position.y();
  double u_sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    o.step.push_back(rows[0][i].step);
    o.y_star.push_back((y0 - rows[o.leading][i].pose.position.y()) / deq);
    if (i >= n / 2) u_sum += -rows[o.leading][i].pose.velocity.y();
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
      if (nb == 2) {
        const Vec3 nji = (r.pose.position - rows[1 - b][i].pose.position).normalized();
        s.fh_star.push_back(r.hydro.force.dot(nji) / weight);
        s.fl_star.push_back((r.lubrication.force + r.contact.force).dot(nji) / weight);
      }
    }
  }
  o.re_measured = u_sum / double(n - n / 2) * deq / nu;
  return o;
}

void write_csv(const Observables& o, const std::filesystem::path& path) {
  std::ostringstream out;
  out << "step,Y*";
  if (!o.d_star.empty()) out << ",D*";
  for (const auto& b : o.bodies) {
    out << fmt::format(",Z*_{0},X*_{0},theta_{0},phi_{0},omega_l/omega_d_{0}", b.name);
    if (!b.fh_star.empty()) out << fmt::format(",F_H*_{0},F_L*_{0}", b.name);
  }
  out << "\n";
  for (std::size_t i = 0; i < o.step.size(); ++i) {
    out << o.step[i] << "," << fmt::format("{:.6g}", o.y_star[i]);
    if (!o.d_star.empty()) out << fmt::format(",{:.6g}", o.d_star[i]);
    for (const auto& b : o.bodies) {
      out << fmt::format(",{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}", b.z_star[i], b.x_star[i],
                         b.theta[i], b.phi[i], b.omega_ratio[i]);
      if (!b.fh_star.empty()) out << fmt::format(",{:.6g},{:.6g}", b.fh_star[i], b.fl_star[i]);
    }
    out << "\n";
  }
  io::write_atomically(path, out.str());
}

}  // namespace settler::analysis
