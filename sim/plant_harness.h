// The entry of a closed-loop model (`gapps cosim FILE --plant PLANT.cpp`): the
// glue's main() calls plantHarnessMain with the Verilated circuit (model.h)
// and the plant's factory (plant.h). plant_harness.cpp documents the loop and
// the command line.
#pragma once

#include "model.h"
#include "plant.h"

namespace gapps::sim {

using PlantFactory = std::unique_ptr<Plant> (*)();

int plantHarnessMain(int argc, char** argv, const ModelInfo& info, ModelFactory make, PlantFactory makePlant);

}  // namespace gapps::sim
