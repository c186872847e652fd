// Scenes shared by the physics and validation tests.
#pragma once

#include "scene.h"

namespace slosh {

// The paper's tank and oil (DESIGN.md section 2), still, no baffle.
inline SceneDesc oil_tank() {
  SceneDesc sc;
  sc.name = "test_oil_tank";
  sc.tank_width = 0.609;
  sc.tank_height = 0.345;
  sc.density = 917;
  sc.viscosity = 5.0e-5;
  sc.fluid_blocks.push_back({{0, 0}, {0.609, 0.115}});
  return sc;
}

}  // namespace slosh
