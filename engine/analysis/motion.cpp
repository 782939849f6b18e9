// Outlines of the bodies at chosen rows of a trajectory (see motion.hpp).
#include "analysis/motion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace settler::analysis {

using body::Vec3;

Outline outline(const body::Shape& shape, const body::Pose& pose, Plane plane, int points) {
  const body::Mat3 R = pose.orientation.normalized().toRotationMatrix();
  Outline out;
  out.reserve(std::size_t(points));
  for (int k = 0; k < points; ++k) {
    const double a = 2 * std::numbers::pi * k / points;
    Vec3 d = Vec3::Zero();
    d[plane.horizontal] = std::cos(a);
    d[plane.vertical] = std::sin(a);
    const Vec3 p = pose.position + R * shape.support(R.transpose() * d);
    const std::array<double, 2> q{p[plane.horizontal], p[plane.vertical]};
    // A flat face seen edge-on has the same farthest point for a range of directions.
    if (!out.empty() && std::abs(out.back()[0] - q[0]) + std::abs(out.back()[1] - q[1]) < 1e-9)
      continue;
    out.push_back(q);
  }
  if (out.size() > 1 &&
      std::abs(out.back()[0] - out[0][0]) + std::abs(out.back()[1] - out[0][1]) < 1e-9)
    out.pop_back();
  return out;
}

namespace {

Outline scaled(Outline o, const Vec3& origin, Plane plane, double deq) {
  for (auto& p : o) {
    p[0] = (p[0] - origin[plane.horizontal]) / deq;
    p[1] = (p[1] - origin[plane.vertical]) / deq;
  }
  return o;
}

}  // namespace

Motion motion(const std::vector<const body::Shape*>& shapes, const io::Trajectory& t, double deq,
              const Vec3& gravity, std::size_t count) {
  const auto& rows = t.bodies();
  if (shapes.size() != rows.size())
    throw std::invalid_argument("motion: one shape per body of the trajectory is needed");
  if (!(deq > 0)) throw std::invalid_argument("motion: d_eq must be positive");
  Motion m;
  if (rows.empty() || rows[0].empty() || count == 0) return m;
  const std::size_t n = rows[0].size(), nb = rows.size();
  const Vec3 down = gravity.norm() > 0 ? Vec3(gravity.normalized()) : Vec3(0, -1, 0);
  auto centre_at = [&](std::size_t i) {
    Vec3 c = Vec3::Zero();
    for (const auto& r : rows) c += r[i].pose.position;
    return Vec3(c / double(nb));
  };
  const Vec3 origin = centre_at(0);
  std::vector<double> fall(n);
  for (std::size_t i = 0; i < n; ++i) fall[i] = (centre_at(i) - origin).dot(down) / deq;
  m.total_fall = fall.back();

  // The rows: at equal marks of fall, or of row index where the bodies do not fall.
  std::vector<std::size_t> picked;
  const std::size_t want = std::min(count, n);
  if (m.total_fall > 1e-6 && want > 1) {
    std::size_t i = 0;
    for (std::size_t k = 0; k < want; ++k) {
      const double mark = m.total_fall * double(k) / double(want - 1);
      while (i + 1 < n && fall[i] < mark - 1e-12) ++i;
      if (picked.empty() || picked.back() != i) picked.push_back(i);
    }
  } else {
    for (std::size_t k = 0; k < want; ++k) {
      const std::size_t i = want > 1 ? (k * (n - 1) + (want - 1) / 2) / (want - 1) : n - 1;
      if (picked.empty() || picked.back() != i) picked.push_back(i);
    }
  }

  // The fall at any step, by linear interpolation between rows (episodes are logged per step).
  auto fall_at = [&](std::int64_t step) {
    const auto& r0 = rows[0];
    auto it = std::lower_bound(r0.begin(), r0.end(), step,
                               [](const io::BodyRow& r, std::int64_t s) { return r.step < s; });
    if (it == r0.begin()) return fall.front();
    if (it == r0.end()) return fall.back();
    const std::size_t j = std::size_t(it - r0.begin());
    const double w = double(step - r0[j - 1].step) / double(r0[j].step - r0[j - 1].step);
    return fall[j - 1] + w * (fall[j] - fall[j - 1]);
  };
  for (const auto& e : t.episodes())
    m.contacts.push_back({e.a, e.b, e.first, e.last, fall_at(e.first), fall_at(e.last)});

  for (const std::size_t i : picked) {
    MotionFrame f;
    f.row = i;
    f.step = rows[0][i].step;
    f.fall = fall[i];
    for (const auto& c : m.contacts)
      if (f.step >= c.first && f.step <= c.last) (c.a < 0 ? f.at_wall : f.touching) = true;
    for (std::size_t b = 0; b < nb; ++b) {
      const auto& pose = rows[b][i].pose;
      const Vec3 c = (pose.position - origin) / deq;
      f.centre.push_back({c.x(), c.y(), c.z()});
      f.yz.push_back(scaled(outline(*shapes[b], pose, kPlaneYZ), origin, kPlaneYZ, deq));
      f.xy.push_back(scaled(outline(*shapes[b], pose, kPlaneXY), origin, kPlaneXY, deq));
    }
    m.frames.push_back(std::move(f));
  }
  return m;
}

}  // namespace settler::analysis
