// velocity_field: the world of rules/velocity_merge.gapps (the paper's
// potential-field robot), for `gapps cosim rules/velocity_merge.gapps --plant
// sim/plants/velocity_field.cpp`.
//
// A holonomic robot (a disc of radius 10 cm that moves at the velocity the
// circuit asks for) in a 400 x 300 cm room, a round pillar of radius 25 cm at
// (200, 150) between it and the destination (340, 150). Units as the
// program's declarations say: offsets in cm, x east and y north, velocities in
// mm/s. The inputs: dest-dx/dy, the destination relative to the robot;
// obst-dx/dy, the nearest point of the pillar's surface relative to the
// robot's center (rounded; the range of (int 12) holds the whole room). Each
// step is 0.1 s. The goal: within 8 cm of the destination without touching
// the pillar or a wall. A start exactly on the line through the pillar and the
// destination would stop in front of the pillar (the field's saddle: the
// attraction and the repulsion cancel), the known weakness of potential
// fields; the start poses are off that line, and the field takes them round.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "plant.h"

namespace {

constexpr double kRoomW = 400, kRoomH = 300, kRadius = 10, kDt = 0.1;
constexpr double kPillarX = 200, kPillarY = 150, kPillarR = 25;
constexpr double kDestX = 340, kDestY = 150, kArrive = 8;

struct Start {
  const char* name;
  double x, y;
};
const Start kStarts[] = {
    {"west, a little south", 60, 140},
    {"west, further south", 60, 120},
    {"west, north", 60, 180},
    {"south-west", 80, 100},
};

class VelocityField final : public gapps::sim::Plant {
public:
  std::string name() const override { return "velocity_field"; }
  int startCount() const override { return static_cast<int>(std::size(kStarts)); }
  std::string startName(int k) const override { return kStarts[k].name; }
  double stepSeconds() const override { return kDt; }
  void reset(int k) override {
    x_ = kStarts[k].x;
    y_ = kStarts[k].y;
    failed_.clear();
  }
  void sense(gapps::sim::Signals& s) const override {
    s["dest-dx"] = std::lround(kDestX - x_);
    s["dest-dy"] = std::lround(kDestY - y_);
    double d = std::hypot(kPillarX - x_, kPillarY - y_);
    double k = d > 0 ? (d - kPillarR) / d : 0;
    s["obst-dx"] = std::lround((kPillarX - x_) * k);
    s["obst-dy"] = std::lround((kPillarY - y_) * k);
  }
  void step(const gapps::sim::Signals& a, const std::map<std::string, std::string>&) override {
    auto get = [&](const char* n) {
      auto it = a.find(n);
      if (it == a.end()) throw std::runtime_error(std::string("no field '") + n + "' in the program");
      return static_cast<double>(it->second);
    };
    double vx = get("vx") / 10, vy = get("vy") / 10;  // cm/s
    x_ += vx * kDt;
    y_ += vy * kDt;
    if (!failed_.empty()) return;
    if (std::hypot(kPillarX - x_, kPillarY - y_) < kPillarR + kRadius) failed_ = "bumped into the pillar";
    else if (x_ < kRadius || y_ < kRadius || x_ > kRoomW - kRadius || y_ > kRoomH - kRadius)
      failed_ = "bumped into a wall";
  }
  gapps::sim::PlantStatus status() const override {
    if (!failed_.empty()) return {gapps::sim::PlantStatus::Failed, failed_};
    if (std::hypot(kDestX - x_, kDestY - y_) <= kArrive)
      return {gapps::sim::PlantStatus::Reached, "reached the destination, never bumped"};
    return {};
  }
  gapps::sim::Pose pose() const override {
    return {x_, y_, std::atan2(kDestX - x_, kDestY - y_) * 180 / M_PI};
  }
  gapps::sim::Scene scene() const override {
    gapps::sim::Scene s;
    s.title = "rules/velocity_merge.gapps in sim/plants/velocity_field.cpp (400 x 300 cm)";
    s.width = kRoomW;
    s.height = kRoomH;
    s.walls = {{0, 0, kRoomW, 0}, {kRoomW, 0, kRoomW, kRoomH}, {kRoomW, kRoomH, 0, kRoomH}, {0, kRoomH, 0, 0}};
    s.discs = {{kPillarX, kPillarY, kPillarR}};
    s.target = {kDestX, kDestY, kArrive};
    s.bodyRadius = kRadius;
    return s;
  }

private:
  double x_ = 0, y_ = 0;
  std::string failed_;
};

}  // namespace

GAPPS_PLANT(VelocityField)
