// diff_drive_room: the world of the demo robot, rules/diff_drive.gapps, for
// `gapps cosim rules/diff_drive.gapps --plant sim/plants/diff_drive_room.cpp`.
//
// A differential-drive robot (a disc of radius 12 cm, wheels 20 cm apart) in a
// 400 x 300 cm room with a 60 x 40 cm box between it and the target, a circle
// of radius 20 cm (the program's *arrive-dist*) around (340, 150). Units as the
// program's header says: positions and ranges in cm, angles in compass degrees
// (0 = +y, clockwise positive, -180..179), wheel speeds in mm/s, positive forward.
//   - heading: the robot's, rounded; target-bearing: the compass bearing from
//     the robot's center to the target's; target-dist: the distance between them;
//   - range-front: the nearest wall or box along three rays from the center at
//     -10, 0 and +10 degrees from the heading, less the body radius (a sonar
//     beam about as wide as the body at short range); range-left/right: one
//     ray each at -45 / +45 degrees, less the radius: sonars that look ahead to
//     the sides, so that "keep clear of the side walls" also steers around the
//     box's corners. All clamped to 0..4095 (uint 12); 400 cm at most;
//   - bumper-left/right: the body touches something on that side of the nose;
//     battery-low: false.
// Motion: each step is 0.1 s; forward speed (left + right) / 2, turn rate
// (left - right) / wheelbase (clockwise), integrated at the step's midpoint.
// The goal: target-dist at most 20 cm (the program's *arrive-dist*, where it stops)
// without ever touching a wall or the box; touching anything fails the run.
// The program cannot get round a box it meets head-on (it turns back and forth
// at the danger range: its obstacle level has no memory), so the start poses
// are ones whose straight line to the target crosses the box off its middle:
// the side sonar sees a corner first and the robot veers round it.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "plant.h"

namespace {

constexpr double kRoomW = 400, kRoomH = 300;
constexpr double kRadius = 12, kWheelBaseMm = 200, kDt = 0.1, kMaxRange = 400;
constexpr double kBox[4] = {170, 130, 230, 170};  // x0, y0, x1, y1
constexpr double kTargetX = 340, kTargetY = 150, kArrive = 20;

struct Start {
  const char* name;
  double x, y, heading;
};
const Start kStarts[] = {
    {"west, facing east", 60, 110, 90},
    {"north-west, facing north", 40, 200, 0},
    {"south-west, facing south", 80, 120, 180},
    {"north-west, facing north-west", 60, 190, -45},
};

double rad(double deg) { return deg * M_PI / 180; }

// Compass degrees folded into -180..179.
long compass(double deg) {
  long d = std::lround(deg);
  d = ((d + 180) % 360 + 360) % 360 - 180;
  return d;
}

// Distance from (x, y) along compass direction `deg` to the first wall or box face.
double ray(double x, double y, double deg) {
  const double dx = std::sin(rad(deg)), dy = std::cos(rad(deg));
  double best = kMaxRange;
  if (dx > 1e-12) best = std::min(best, (kRoomW - x) / dx);
  if (dx < -1e-12) best = std::min(best, -x / dx);
  if (dy > 1e-12) best = std::min(best, (kRoomH - y) / dy);
  if (dy < -1e-12) best = std::min(best, -y / dy);
  // The box, by slabs.
  double tmin = -1e18, tmax = 1e18;
  bool miss = false;
  const double o[2] = {x, y}, d[2] = {dx, dy}, lo[2] = {kBox[0], kBox[1]}, hi[2] = {kBox[2], kBox[3]};
  for (int k = 0; k < 2; ++k) {
    if (std::fabs(d[k]) < 1e-12) {
      if (o[k] < lo[k] || o[k] > hi[k]) miss = true;
    } else {
      double t1 = (lo[k] - o[k]) / d[k], t2 = (hi[k] - o[k]) / d[k];
      tmin = std::max(tmin, std::min(t1, t2));
      tmax = std::min(tmax, std::max(t1, t2));
    }
  }
  if (!miss && tmax >= tmin && tmax >= 0) best = std::min(best, std::max(tmin, 0.0));
  return std::max(0.0, best);
}

int64_t sonar(double r) { return std::clamp<int64_t>(static_cast<int64_t>(std::floor(r - kRadius)), 0, 4095); }

class DiffDriveRoom final : public gapps::sim::Plant {
public:
  std::string name() const override { return "diff_drive_room"; }
  int startCount() const override { return static_cast<int>(std::size(kStarts)); }
  std::string startName(int k) const override { return kStarts[k].name; }
  double stepSeconds() const override { return kDt; }

  void reset(int k) override {
    x_ = kStarts[k].x;
    y_ = kStarts[k].y;
    h_ = kStarts[k].heading;
    bumped_.clear();
  }

  void sense(gapps::sim::Signals& s) const override {
    s["heading"] = compass(h_);
    s["target-bearing"] = compass(std::atan2(kTargetX - x_, kTargetY - y_) * 180 / M_PI);
    s["target-dist"] = std::min<int64_t>(4095, static_cast<int64_t>(std::hypot(kTargetX - x_, kTargetY - y_)));
    s["range-front"] = sonar(std::min({ray(x_, y_, h_ - 10), ray(x_, y_, h_), ray(x_, y_, h_ + 10)}));
    s["range-left"] = sonar(ray(x_, y_, h_ - 45));
    s["range-right"] = sonar(ray(x_, y_, h_ + 45));
    // A bumper is the contact point's side of the nose (the run fails at contact anyway).
    double cx, cy;
    bool touch = contact(&cx, &cy);
    double side = touch ? std::sin(rad(compass(std::atan2(cx - x_, cy - y_) * 180 / M_PI) - h_)) : 0;
    s["bumper-left"] = touch && side <= 0;
    s["bumper-right"] = touch && side >= 0;
    s["battery-low"] = 0;
  }

  void step(const gapps::sim::Signals& a, const std::map<std::string, std::string>&) override {
    auto get = [&](const char* n) {
      auto it = a.find(n);
      if (it == a.end()) throw std::runtime_error(std::string("no field '") + n + "' in the program");
      return static_cast<double>(it->second);
    };
    double l = get("left-wheel"), r = get("right-wheel");
    double v = (l + r) / 2 / 10;                             // cm/s
    double w = (l - r) / kWheelBaseMm * 180 / M_PI;          // degrees/s, clockwise
    h_ += w * kDt / 2;
    x_ += v * kDt * std::sin(rad(h_));
    y_ += v * kDt * std::cos(rad(h_));
    h_ += w * kDt / 2;
    h_ = std::remainder(h_, 360.0);
    double cx, cy;
    if (bumped_.empty() && contact(&cx, &cy))
      bumped_ = (cx <= 0 || cx >= kRoomW || cy <= 0 || cy >= kRoomH) ? "bumped into a wall" : "bumped into the box";
  }

  gapps::sim::PlantStatus status() const override {
    if (!bumped_.empty()) return {gapps::sim::PlantStatus::Failed, bumped_};
    // As the distance sensor reads it (whole cm, rounded down): where the program stops.
    if (std::floor(std::hypot(kTargetX - x_, kTargetY - y_)) <= kArrive)
      return {gapps::sim::PlantStatus::Reached, "reached the target, never bumped"};
    return {};
  }

  gapps::sim::Pose pose() const override { return {x_, y_, h_}; }

  gapps::sim::Scene scene() const override {
    gapps::sim::Scene s;
    s.title = "rules/diff_drive.gapps in sim/plants/diff_drive_room.cpp (400 x 300 cm)";
    s.width = kRoomW;
    s.height = kRoomH;
    s.walls = {{0, 0, kRoomW, 0}, {kRoomW, 0, kRoomW, kRoomH}, {kRoomW, kRoomH, 0, kRoomH}, {0, kRoomH, 0, 0}};
    s.obstacles = {{kBox[0], kBox[1], kBox[2], kBox[3]}};
    s.target = {kTargetX, kTargetY, kArrive};
    s.bodyRadius = kRadius;
    return s;
  }

private:
  // Whether the body overlaps a wall or the box; the nearest such point.
  bool contact(double* cx, double* cy) const {
    if (x_ < kRadius) return *cx = 0, *cy = y_, true;
    if (x_ > kRoomW - kRadius) return *cx = kRoomW, *cy = y_, true;
    if (y_ < kRadius) return *cx = x_, *cy = 0, true;
    if (y_ > kRoomH - kRadius) return *cx = x_, *cy = kRoomH, true;
    double px = std::clamp(x_, kBox[0], kBox[2]), py = std::clamp(y_, kBox[1], kBox[3]);
    if (std::hypot(px - x_, py - y_) < kRadius) return *cx = px, *cy = py, true;
    return false;
  }

  double x_ = 0, y_ = 0, h_ = 0;
  std::string bumped_;
};

}  // namespace

GAPPS_PLANT(DiffDriveRoom)
