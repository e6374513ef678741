// faulty: a plant for rules/diff_drive.gapps that goes wrong on purpose at
// step 5, for tests/cosim/plant.sh: how it goes wrong is chosen at compile
// time by the FAULT macro the test writes in front of this file (1: step()
// throws; 2: sense() gives range-front 5000, outside (uint 12); 3: sense()
// leaves out target-dist). Before step 5 it is a robot that does not move.
#include <stdexcept>

#include "plant.h"

namespace {

class Faulty final : public gapps::sim::Plant {
public:
  std::string name() const override { return "faulty"; }
  int startCount() const override { return 1; }
  void reset(int) override { steps_ = 0; }
  void sense(gapps::sim::Signals& s) const override {
    s = {{"bumper-left", 0}, {"bumper-right", 0}, {"range-front", 500}, {"range-left", 500}, {"range-right", 500},
         {"heading", 0},     {"target-bearing", 90}, {"target-dist", 300}, {"battery-low", 0}};
    if (FAULT == 2 && steps_ == 5) s["range-front"] = 5000;
    if (FAULT == 3 && steps_ == 5) s.erase("target-dist");
  }
  void step(const gapps::sim::Signals&, const std::map<std::string, std::string>&) override {
    if (FAULT == 1 && steps_ == 5) throw std::runtime_error("the wheels fell off");
    ++steps_;
  }
  gapps::sim::PlantStatus status() const override { return {}; }
  gapps::sim::Pose pose() const override { return {10, 10, 0}; }
  gapps::sim::Scene scene() const override {
    gapps::sim::Scene s;
    s.width = s.height = 100;
    return s;
  }

private:
  int steps_ = 0;
};

}  // namespace

GAPPS_PLANT(Faulty)
