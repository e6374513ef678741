// The plant interface of closed-loop co-simulation (`gapps cosim FILE --plant
// PLANT.cpp`): a small C++ model of the world the circuit controls.
//
// A plant source defines one class derived from Plant and names it with
// GAPPS_PLANT(Class). `gapps cosim` compiles it with the Verilated circuit
// (the model cache keys on its text and on this header), and the plant harness
// (sim/plant_harness.cpp) runs, for each start pose k (or the one --start
// names):
//
//   reset(k); reset the circuit (two clocks with rst)
//   for step = 0, 1, ... until status() is no longer Running or --steps:
//     sense(s)              s[name] for every input of the program, by its source name
//     the circuit gets s for one clock; the reference evaluator gets s too, and
//     the two must agree (a disagreement is a mismatch, reported with the step)
//     step(a)               a[name] for every field: the circuit's outputs
//
// Values cross as int64_t: a bool is 0 or 1, an int its value (a sensor value
// outside the input's declared type is an error naming the step: the plant's
// units disagree with the program's), a string field the index into its table
// (0 = the default; `gapps emit`'s manifest lists the tables), also available
// as text in `text`. A plant that throws (any std::exception) stops the run
// with an error naming the step; nothing is written then.
//
// The goal predicate is status(): Reached when the plant's goal holds (the run
// for that start ends there, counted as a success at that step), Failed with a
// reason (a collision, say: the run ends as a failure), Running otherwise; a
// run still Running after --steps steps failed to reach the goal. The harness
// draws each run's path (pose() after every step, colored by the pair the
// circuit chose) over scene() in an SVG picture.
//
// This header is the seam between the plant and the harness: it includes only
// the standard library, so a plant compiles in a second.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace gapps::sim {

using Signals = std::map<std::string, int64_t>;

struct PlantStatus {
  enum Kind { Running, Reached, Failed };
  Kind kind = Running;
  std::string why;  // Reached / Failed: one line for the report ("reached the target", "bumped into the obstacle")
};

// Where the plant is, for the trace and the picture: a position in the scene's
// units (x to the right, y up) and a heading in compass degrees (0 = +y, clockwise).
struct Pose {
  double x = 0, y = 0, headingDeg = 0;
};

// What the picture shows, in the plant's length unit (x to the right, y up).
struct Scene {
  struct Segment {
    double x0, y0, x1, y1;
  };
  struct Box {
    double x0, y0, x1, y1;  // x0 < x1, y0 < y1
  };
  struct Disc {
    double x, y, r;
  };
  std::string title;
  std::string unit = "cm";
  double width = 0, height = 0;  // the drawing covers [0, width] x [0, height]
  std::vector<Segment> walls;
  std::vector<Box> obstacles;
  std::vector<Disc> discs;       // round obstacles
  Disc target{0, 0, 0};          // r = 0: no target drawn
  double bodyRadius = 0;         // the plant's footprint, drawn at each start
};

class Plant {
public:
  virtual ~Plant() = default;
  virtual std::string name() const = 0;
  // Start poses 0 .. startCount() - 1; startName(k) labels them in the report.
  virtual int startCount() const = 0;
  virtual std::string startName(int k) const { return "start " + std::to_string(k); }
  virtual void reset(int start) = 0;
  // Fills s[input name] for every input of the program.
  virtual void sense(Signals& s) const = 0;
  // The circuit's outputs: a[field name]; string fields also as text[field name].
  virtual void step(const Signals& a, const std::map<std::string, std::string>& text) = 0;
  virtual PlantStatus status() const = 0;
  virtual Pose pose() const = 0;
  virtual Scene scene() const = 0;
  // Seconds of plant time per control step, for the report (0: not stated).
  virtual double stepSeconds() const { return 0; }
};

// Defined by GAPPS_PLANT in the plant's source; the harness calls it once.
std::unique_ptr<Plant> makePlant();

}  // namespace gapps::sim

#define GAPPS_PLANT(Class) \
  std::unique_ptr<gapps::sim::Plant> gapps::sim::makePlant() { return std::make_unique<Class>(); }
