// The probes.csv format of the run driver (DESIGN.md section 4).
#include <gtest/gtest.h>

#include "run_driver.h"

using slosh::app::probes_header;
using slosh::app::probes_row;

TEST(ProbesCsv, HeaderIsTheContract) {
  EXPECT_EQ(probes_header(false),
            "t,roll_deg,tip_dx,tip_dy,wave_right,wave_left,p_right,broken_bonds,kinetic_energy");
  EXPECT_EQ(probes_header(true),
            "t,roll_deg,tip_dx,tip_dy,wave_right,wave_left,p_right,broken_bonds,kinetic_energy,"
            "front_x");
}

TEST(ProbesCsv, MissingValuesAreEmptyCells) {
  slosh::Probes p;
  p.roll_deg = 1.5;
  p.wave_right = 0.01;
  p.wave_left = -0.01;
  p.p_right = 1034.5;
  p.broken_bonds = 3;
  p.kinetic_energy = 0.25;
  EXPECT_EQ(probes_row(p, 0.5, false), "0.5,1.5,,,0.01,-0.01,1034.5,3,0.25");
  EXPECT_EQ(probes_row(p, 0.5, true), "0.5,1.5,,,0.01,-0.01,1034.5,3,0.25,");
  p.tip_dx = 0.012;
  p.tip_dy = -0.001;
  p.front_x = 0.3;
  EXPECT_EQ(probes_row(p, 0, true), "0,1.5,0.012,-0.001,0.01,-0.01,1034.5,3,0.25,0.3");
}
