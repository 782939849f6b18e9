// Narrow phase (our own searches; FCL was tried and dropped, contact_geometry.hpp) and the patch
// centre of flat contacts (see contact_geometry.hpp).
#include "contact/contact_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <vector>

namespace settler::contact {

namespace {

using body::Cylinder;
using body::Pose;
using body::Shape;
using body::Sphere;

// Separation of the two bodies along a unit direction n (from a towards b): the signed gap is
// its largest value over all directions (section comment in contact_geometry.hpp).
double separation(const Shape& a, const Pose& pa, const Shape& b, const Pose& pb, const Vec3& n) {
  return n.dot(support_point(b, pb, -n)) - n.dot(support_point(a, pa, n));
}

// Pattern search on the sphere from n: sixteen trial directions at angle h, turned a little each
// iteration so a ridge of the (non-smooth) separation cannot stall it; h grows after a success
// and halves after a failure, down to 1e-13 rad.
std::pair<double, Vec3> climb(const Shape& a, const Pose& pa, const Shape& b, const Pose& pb,
                              Vec3 n, double h) {
  double value = separation(a, pa, b, pb, n);
  for (int iteration = 0; h > 1e-13 && iteration < 2000; ++iteration) {
    const Vec3 t1 = n.unitOrthogonal(), t2 = n.cross(t1);
    double trial_value = value;
    Vec3 trial_n = n;
    for (int j = 0; j < 16; ++j) {
      const double phi = j * (std::numbers::pi / 8) + 0.37 * iteration;
      const Vec3 d = (n + h * (std::cos(phi) * t1 + std::sin(phi) * t2)).normalized();
      const double v = separation(a, pa, b, pb, d);
      if (v > trial_value) trial_value = v, trial_n = d;
    }
    if (trial_value > value) {
      value = trial_value, n = trial_n;
      h *= 1.5;
    } else {
      h *= 0.5;
    }
  }
  return {value, n};
}

// Largest separation along the great circle normal to `axis` (where a cylinder's support
// function has its ridge: the side faces the partner): a scan of 720 directions, then golden
// sections around the best three.
// With a `near` direction only the arc within `half_width` of it is scanned (40 directions).
std::pair<double, Vec3> best_on_circle(const Shape& a, const Pose& pa, const Shape& b,
                                       const Pose& pb, const Vec3& axis, const Vec3* near = nullptr,
                                       double half_width = 0.1) {
  const Vec3 u = axis.unitOrthogonal(), v = axis.cross(u);
  auto dir = [&](double phi) { return Vec3(std::cos(phi) * u + std::sin(phi) * v); };
  auto f = [&](double phi) { return separation(a, pa, b, pb, dir(phi)); };
  const int n = near ? 40 : 720;
  const double start = near ? std::atan2(near->dot(v), near->dot(u)) - half_width : 0.0;
  const double step = near ? 2 * half_width / n : 2 * std::numbers::pi / n;
  std::vector<std::pair<double, double>> scan;
  for (int i = 0; i <= n; ++i) scan.push_back({f(start + i * step), start + i * step});
  std::partial_sort(scan.begin(), scan.begin() + 3, scan.end(),
                    [](const auto& x, const auto& y) { return x.first > y.first; });
  std::pair<double, Vec3> best{-1e300, dir(0)};
  constexpr double golden = 0.6180339887498949;
  for (int k = 0; k < 3; ++k) {
    double lo = scan[k].second - step, hi = scan[k].second + step;
    double x1 = hi - golden * (hi - lo), x2 = lo + golden * (hi - lo);
    double f1 = f(x1), f2 = f(x2);
    while (hi - lo > 1e-13) {
      if (f1 < f2) {
        lo = x1, x1 = x2, f1 = f2, x2 = lo + golden * (hi - lo), f2 = f(x2);
      } else {
        hi = x2, x2 = x1, f2 = f1, x1 = hi - golden * (hi - lo), f1 = f(x1);
      }
    }
    const double phi = 0.5 * (lo + hi), value = f(phi);
    if (value > best.first) best = {value, dir(phi)};
  }
  return best;
}

// Tracking a contact from one step to the next: the maximum moves little, so the same strata
// are searched near last step's normal only (a climb from it, the cone points, the arcs of
// the ridge circles close to it).
Vec3 best_direction_near(const Shape& a, const Pose& pa, const Shape& b, const Pose& pb,
                         const Vec3& hint) {
  std::pair<double, Vec3> best = climb(a, pa, b, pb, hint, 1e-3);
  auto consider = [&](const std::pair<double, Vec3>& c) {
    if (c.first > best.first) best = c;
  };
  for (const auto* sp : {&pa, &pb}) {
    const Shape& s = sp == &pa ? a : b;
    if (!dynamic_cast<const Cylinder*>(&s)) continue;
    const Vec3 axis = sp->orientation * Vec3::UnitZ();
    consider({separation(a, pa, b, pb, axis), axis});
    consider({separation(a, pa, b, pb, -axis), -axis});
    if (std::abs(hint.dot(axis)) < 0.1) consider(best_on_circle(a, pa, b, pb, axis, &hint));
  }
  return best.second;
}

// Largest separation over the unit sphere. The separation is smooth except where a cylinder's
// support point jumps: along its axis (the face, a cone point) and on the great circle normal
// to it (the side, a ridge). A climb on the sphere finds smooth maxima and cone points but can
// stall on a ridge, so the maximum is taken over every stratum: the climbs from the best six of
// 400 spread directions and the seeds, the two axes both ways, the common normal of the axes,
// and a 1-D search along each cylinder's ridge circle. Every candidate is a lower bound of the
// gap (weak duality), and one of them is the maximum. Deterministic.
Vec3 best_direction(const Shape& a, const Pose& pa, const Shape& b, const Pose& pb,
                    const Vec3* hint) {
  if (hint && hint->norm() > 0) return best_direction_near(a, pa, b, pb, hint->normalized());
  std::vector<Vec3> seeds;
  const Vec3 centres = pb.position - pa.position;
  if (centres.norm() > 0) seeds.push_back(centres.normalized());
  if (hint && hint->norm() > 0) seeds.push_back(hint->normalized());
  const bool cyl_a = dynamic_cast<const Cylinder*>(&a), cyl_b = dynamic_cast<const Cylinder*>(&b);
  const Vec3 ax = pa.orientation * Vec3::UnitZ(), bx = pb.orientation * Vec3::UnitZ();
  std::vector<Vec3> special;
  if (cyl_a) special.push_back(ax);
  if (cyl_b) special.push_back(bx);
  if (cyl_a && cyl_b && ax.cross(bx).norm() > 1e-12) special.push_back(ax.cross(bx).normalized());
  for (const Vec3& d : special) {
    seeds.push_back(d);
    seeds.push_back(-d);
  }
  constexpr int spread = 400;
  for (int i = 0; i < spread; ++i) {
    const double z = 1 - (2 * i + 1.0) / spread, r = std::sqrt(1 - z * z);
    const double phi = i * 2.399963229728653;  // golden angle
    seeds.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  std::vector<std::pair<double, Vec3>> ranked;
  for (const Vec3& d : seeds) ranked.push_back({separation(a, pa, b, pb, d), d});
  constexpr int starts = 6;
  std::partial_sort(ranked.begin(), ranked.begin() + starts, ranked.end(),
                    [](const auto& x, const auto& y) { return x.first > y.first; });
  std::pair<double, Vec3> best = ranked[0];
  auto consider = [&](const std::pair<double, Vec3>& c) {
    if (c.first > best.first) best = c;
  };
  for (int k = 0; k < starts; ++k) consider(climb(a, pa, b, pb, ranked[k].second, 0.1));
  for (const Vec3& d : special) {
    consider({separation(a, pa, b, pb, d), d});
    consider({separation(a, pa, b, pb, -d), -d});
  }
  if (cyl_a) consider(best_on_circle(a, pa, b, pb, ax));
  if (cyl_b) consider(best_on_circle(a, pa, b, pb, bx));
  return best.second;
}

// The plane of mirror symmetry of a pair, if it has one through both centres: a cylinder is
// its own mirror image in every plane through its axis, a sphere in every plane through its
// centre. Returned as the plane's unit normal. Such a pair's separation is the same along n and
// along n's mirror image, so where its maximum is unique (always when the bodies are apart) it
// lies in the plane; the searches above end 1e-14..1e-8 off it, by an amount their world-fixed
// trial directions decide, which gave a pair released in the plane an out-of-plane contact
// force (issue 35). Only shapes known to have these symmetries qualify.
std::optional<Vec3> mirror_plane(const Shape& a, const Pose& pa, const Shape& b, const Pose& pb) {
  const Vec3 c = pb.position - pa.position;
  const bool cyl_a = dynamic_cast<const Cylinder*>(&a), cyl_b = dynamic_cast<const Cylinder*>(&b);
  const bool sph_a = dynamic_cast<const Sphere*>(&a), sph_b = dynamic_cast<const Sphere*>(&b);
  if (!(cyl_a || sph_a) || !(cyl_b || sph_b) || !(c.norm() > 0)) return std::nullopt;
  const Vec3 ax = pa.orientation * Vec3::UnitZ(), bx = pb.orientation * Vec3::UnitZ();
  constexpr double tiny = 1e-12;
  std::optional<Vec3> m;
  auto plane_through = [&](const Vec3& axis) -> std::optional<Vec3> {  // the axis and c
    const Vec3 v = axis.cross(c);
    if (!(v.norm() > tiny * c.norm())) return std::nullopt;  // c along the axis: any plane
    return Vec3(v.normalized());
  };
  if (cyl_a && cyl_b) {
    const Vec3 v = ax.cross(bx);  // unit axes: dimensionless
    m = v.norm() > tiny ? std::optional<Vec3>(v.normalized()) : plane_through(ax);
  } else if (cyl_a || cyl_b) {
    m = plane_through(cyl_a ? ax : bx);
  }
  if (!m || std::abs(c.dot(*m)) > tiny * c.norm()) return std::nullopt;
  if ((cyl_a && std::abs(ax.dot(*m)) > tiny) || (cyl_b && std::abs(bx.dot(*m)) > tiny))
    return std::nullopt;
  return m;
}

// x moved into the plane through `on` with unit normal m.
Vec3 into_plane(const Vec3& x, const Vec3& on, const Vec3& m) {
  return x - (x - on).dot(m) * m;
}

// The feature a shape presents along a world direction d (unit): a face (disk of centre c,
// radius r), a side (segment c0-c1) or a single point.
struct Patch {
  Feature kind;
  Vec3 c, c1;  // face: centre; side: the two ends; point: c
  double r = 0;
};

Patch feature_along(const Shape& s, const Pose& p, const Vec3& d, double tol) {
  if (auto* cyl = dynamic_cast<const Cylinder*>(&s)) {
    const Vec3 axis = p.orientation * Vec3::UnitZ();
    const double along = d.dot(axis);
    if (std::abs(along) >= std::cos(tol))
      return {Feature::face,
              p.position + std::copysign(0.5 * cyl->length(), along) * axis,
              {},
              cyl->radius()};
    if (std::abs(along) <= std::sin(tol)) {
      const Vec3 out = (d - along * axis).normalized() * cyl->radius();
      const Vec3 half = 0.5 * cyl->length() * axis;
      return {Feature::side, p.position + out - half, p.position + out + half, 0};
    }
    return {Feature::rim, support_point(s, p, d), {}, 0};
  }
  return {Feature::sphere, support_point(s, p, d), {}, 0};
}

// 2D helpers in the contact plane.
using V2 = Eigen::Vector2d;

// Centroid of the overlap of two circles (a lens), or nothing if they do not overlap.
std::optional<V2> lens_centroid(V2 c1, double r1, V2 c2, double r2) {
  const double d = (c2 - c1).norm();
  if (d >= r1 + r2) return std::nullopt;
  if (d <= std::abs(r1 - r2)) return r1 < r2 ? c1 : c2;
  const V2 u = (c2 - c1) / d;
  const double x0 = (d * d + r1 * r1 - r2 * r2) / (2 * d);  // chord, from c1 along u
  auto cap = [](double r, double x) {                       // area and centroid beyond x
    const double h = std::sqrt(std::max(0.0, r * r - x * x));
    const double area = r * r * std::acos(std::clamp(x / r, -1.0, 1.0)) - x * h;
    return std::pair{area, area > 0 ? 2 * h * h * h / (3 * area) : x};
  };
  const auto [a1, x1] = cap(r1, x0);      // part of circle 1 beyond the chord
  const auto [a2, x2] = cap(r2, d - x0);  // part of circle 2 beyond the chord, towards c1
  const double along = (a1 * x1 + a2 * (d - x2)) / (a1 + a2);
  return c1 + along * u;
}

// Midpoint of the part of segment p0-p1 inside a circle, or nothing.
std::optional<V2> segment_in_circle(V2 p0, V2 p1, V2 c, double r) {
  const V2 d = p1 - p0;
  const double a = d.squaredNorm(), b = d.dot(p0 - c), k = (p0 - c).squaredNorm() - r * r;
  if (a < 1e-300) return k <= 0 ? std::optional<V2>(p0) : std::nullopt;
  const double disc = b * b - a * k;
  if (disc < 0) return std::nullopt;
  const double s = std::sqrt(disc);
  const double t0 = std::max(0.0, (-b - s) / a), t1 = std::min(1.0, (-b + s) / a);
  if (t0 > t1) return std::nullopt;
  return p0 + 0.5 * (t0 + t1) * d;
}

// Overlap of two segments: the middle of the shared part when parallel, else their crossing.
std::optional<V2> segment_overlap(V2 a0, V2 a1, V2 b0, V2 b1, double tol) {
  const V2 da = a1 - a0, db = b1 - b0;
  const double la = da.norm(), lb = db.norm();
  if (la < 1e-300 || lb < 1e-300) return std::nullopt;
  const double cross = da.x() * db.y() - da.y() * db.x();
  if (std::abs(cross) <= std::sin(tol) * la * lb) {
    const V2 u = da / la;
    double lo = std::max(0.0, std::min(u.dot(b0 - a0), u.dot(b1 - a0)));
    double hi = std::min(la, std::max(u.dot(b0 - a0), u.dot(b1 - a0)));
    if (lo > hi) return std::nullopt;
    // Halfway between the two lines, in the middle of the shared stretch.
    const V2 on_a = a0 + 0.5 * (lo + hi) * u;
    const V2 off = (b0 - a0) - u.dot(b0 - a0) * u;
    return on_a + 0.5 * off;
  }
  const V2 w = b0 - a0;
  const double t = (w.x() * db.y() - w.y() * db.x()) / cross;
  const double s = (w.x() * da.y() - w.y() * da.x()) / cross;
  if (t < -1e-9 || t > 1 + 1e-9 || s < -1e-9 || s > 1 + 1e-9) return std::nullopt;
  return a0 + t * da;
}

// The point where the force acts: centre of the overlap of the two features, placed in the
// plane through `mid` normal to n; the closest-point midpoint if the features do not meet.
Vec3 patch_centre(const Patch& pa, const Patch& pb, const Vec3& n, const Vec3& mid, double tol) {
  const Vec3 e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  auto flat = [&](const Vec3& x) { return V2((x - mid).dot(e1), (x - mid).dot(e2)); };
  auto lift = [&](const V2& q) { return Vec3(mid + q.x() * e1 + q.y() * e2); };
  const bool point_a = pa.kind == Feature::rim || pa.kind == Feature::sphere;
  const bool point_b = pb.kind == Feature::rim || pb.kind == Feature::sphere;
  if (point_a && point_b) return mid;
  if (point_a) return lift(flat(pa.c));
  if (point_b) return lift(flat(pb.c));
  std::optional<V2> q;
  if (pa.kind == Feature::face && pb.kind == Feature::face)
    q = lens_centroid(flat(pa.c), pa.r, flat(pb.c), pb.r);
  else if (pa.kind == Feature::face)
    q = segment_in_circle(flat(pb.c), flat(pb.c1), flat(pa.c), pa.r);
  else if (pb.kind == Feature::face)
    q = segment_in_circle(flat(pa.c), flat(pa.c1), flat(pb.c), pb.r);
  else
    q = segment_overlap(flat(pa.c), flat(pa.c1), flat(pb.c), flat(pb.c1), tol);
  return q ? lift(*q) : mid;
}

}  // namespace

Vec3 support_point(const Shape& s, const Pose& p, const Vec3& d) {
  return p.position + p.orientation * s.support(p.orientation.conjugate() * d);
}

ContactGeometry between(const Shape& a, const Pose& pa, const Shape& b, const Pose& pb, double tol,
                        const Vec3* hint) {
  ContactGeometry g;
  const auto* sa = dynamic_cast<const Sphere*>(&a);
  const auto* sb = dynamic_cast<const Sphere*>(&b);
  Vec3 qa, qb;  // closest points (deepest points when overlapping)
  std::optional<Vec3> mirror = sa && sb ? std::nullopt : mirror_plane(a, pa, b, pb);
  if (sa && sb) {
    const Vec3 d = pb.position - pa.position;
    const double dist = d.norm();
    g.normal = dist > 0 ? Vec3(d / dist) : Vec3::UnitZ();
    g.gap = dist - sa->radius() - sb->radius();
    qa = pa.position + sa->radius() * g.normal;
    qb = pb.position - sb->radius() * g.normal;
  } else {
    g.normal = best_direction(a, pa, b, pb, hint);
    // Into the mirror plane, unless the search found one of two mirror-image maxima off it
    // (overlapping bodies can have them): then the plane's direction is no maximum.
    if (mirror) {
      const Vec3 in = into_plane(g.normal, Vec3::Zero(), *mirror);
      if (in.norm() > 0.5 &&
          separation(a, pa, b, pb, in.normalized()) >= separation(a, pa, b, pb, g.normal) - 1e-9)
        g.normal = in.normalized();
      else
        mirror.reset();
    }
    g.gap = separation(a, pa, b, pb, g.normal);
    qa = support_point(a, pa, g.normal);
    qb = support_point(b, pb, -g.normal);
  }
  const Vec3 mid = 0.5 * (qa + qb);
  const Patch fa = feature_along(a, pa, g.normal, tol), fb = feature_along(b, pb, -g.normal, tol);
  g.first = fa.kind;
  g.second = fb.kind;
  g.point = patch_centre(fa, fb, g.normal, mid, tol);
  if (mirror) g.point = into_plane(g.point, pa.position, *mirror);
  return g;
}

ContactGeometry against_wall(const Wall& w, const Shape& s, const Pose& p, double tol) {
  ContactGeometry g;
  g.normal = w.normal.normalized();
  const Vec3 lowest = support_point(s, p, -g.normal);
  g.gap = g.normal.dot(lowest - w.point);
  const Vec3 mid = lowest - 0.5 * g.gap * g.normal;  // halfway to the wall
  const Patch fb = feature_along(s, p, -g.normal, tol);
  g.first = Feature::wall;
  g.second = fb.kind;
  Vec3 at = mid;
  if (fb.kind == Feature::face) at = fb.c;
  if (fb.kind == Feature::side) at = 0.5 * (fb.c + fb.c1);
  g.point = at - g.normal.dot(at - mid) * g.normal;
  return g;
}

}  // namespace settler::contact
