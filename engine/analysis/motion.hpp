// The motion as pictures: each body's true outline projected on the y-z and x-y planes at
// chosen rows of a trajectory (the paper's sequential snapshots, Figures 9 and 16), and the
// contact episodes on the same scale of fall.
//
// A disk or a sphere is convex, so its outline in a plane is traced by its support function:
// for each direction u in the plane the shape's farthest point along u, projected. Coordinates
// are in d_eq, relative to the bodies' mean starting centre; "fall" is the mean centre's
// distance travelled along gravity, in d_eq.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "body/shape.hpp"
#include "io/trajectory.hpp"

namespace settler::analysis {

// A picture's plane: its horizontal and vertical world axes (0 x, 1 y, 2 z).
struct Plane {
  int horizontal, vertical;
};
inline constexpr Plane kPlaneYZ{2, 1}, kPlaneXY{0, 1};

using Outline = std::vector<std::array<double, 2>>;  // a closed polygon (last point != first)

// The outline of `shape` at `pose` projected on `plane`: `points` directions around the plane.
Outline outline(const body::Shape& shape, const body::Pose& pose, Plane plane, int points = 48);

struct MotionFrame {
  std::size_t row = 0;  // index into the trajectory's rows
  std::int64_t step = 0;
  double fall = 0;                            // d_eq
  bool touching = false;                      // inside a body-body contact episode
  bool at_wall = false;                       // inside a body-wall contact episode
  std::vector<std::array<double, 3>> centre;  // per body, d_eq, from the mean starting centre
  std::vector<Outline> yz, xy;                // per body
};

struct ContactSpan {
  int a = 0, b = 0;  // body indices; a < 0 for a wall
  std::int64_t first = 0, last = 0;
  double fall_first = 0, fall_last = 0;
};

struct Motion {
  double total_fall = 0;
  std::vector<MotionFrame> frames;
  std::vector<ContactSpan> contacts;
};

// `count` frames at equal intervals of fall from the first row to the last (each the first row
// at or past its mark; equal intervals of step where the bodies do not fall), fewer where the
// trajectory has fewer rows. `shapes` has one entry per body of the trajectory.
Motion motion(const std::vector<const body::Shape*>& shapes, const io::Trajectory& t, double deq,
              const body::Vec3& gravity, std::size_t count);

}  // namespace settler::analysis
