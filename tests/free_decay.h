// VALIDATION.md 3, the free-decay period of mode 1, as the physics and validation tests measure
// it. At l0 = 4 mm the wave (a <= 2.3 mm) is under one spacing: the lattice starts it as the top
// row left out over the right third or so of the width (a step: mode 1 near a, mode 2 about half
// of it). The measure is the mean over three amplitudes (a / h = 0.014, 0.017, 0.020 as asked; the
// step moves with them), each run fitted with a damped sine (every sample counts, unlike a few
// crossings). The three start from nearly the same lattice and particle noise and move together,
// so the mean of three still moves with round-off alone (standard deviation about 0.85 % for the
// shipped scene, VALIDATION.md, free decay). The fit starts one period T1 in: over the first
// period the sway of the lattice's step start runs 2 to 7 % fast, and the fit of a whole record is
// pulled by it.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "sim/io/probe_analysis.h"
#include "sim/simulation.h"

namespace slosh {

struct FreeDecayResult {
  double period = 0;       // s, the mean of the three runs
  double theory = 0;       // s, linear theory's T1 for the scene's tank and depth
  std::string runs;        // each run's error, "%+.2f, ..." (percent)
  bool oscillated = true;  // every run's fit stood clear of its residual
  double error() const { return period / theory - 1; }
};

// sc: the oil tank (0.609 m wide, 0.115 m deep) at rest; its surface wave is set here
inline FreeDecayResult free_decay_period(SceneDesc sc) {
  const double k = M_PI / 0.609, h = 0.115;
  FreeDecayResult out;
  out.theory = 2 * M_PI / std::sqrt(sc.gravity * k * std::tanh(k * h));
  const double amplitudes[] = {0.0016, 0.00195, 0.0023};
  for (double amplitude : amplitudes) {
    sc.tank_moving = false;
    sc.surface_wave_amplitude = amplitude;
    sc.surface_wave_mode = 1;
    sc.t_end = 3.3 * out.theory;
    Simulation sim(sc);
    // the fluid's centre of mass sways with mode 1; it integrates out the particle noise
    auto centre_x = [&] {
      const ParticleState& s = sim.state();
      double total = 0;
      long n = 0;
      for (Eigen::Index i = 0; i < s.size(); ++i)
        if (s.kind[i] == Kind::Fluid) total += s.x(0, i), ++n;
      return total / n - 0.304;
    };
    Series sway;
    while (sim.time() < sc.t_end) {
      sim.step();
      if (sim.time() > out.theory) sway.add(sim.time(), centre_x());
    }
    const DampedSine fit = fit_damped_sine(sway, 0.7 / out.theory, 1.3 / out.theory);
    out.oscillated = out.oscillated && fit.amplitude > 10 * fit.rms_residual;
    const double measured = 1 / fit.frequency;
    std::printf("a = %.2f mm: free-decay period %.4f s (%+.2f %%), decay %.3f 1/s\n",
                1e3 * amplitude, measured, 100 * (measured / out.theory - 1), fit.decay);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%s%+.2f", out.runs.empty() ? "" : ", ",
                  100 * (measured / out.theory - 1));
    out.runs += buf;
    out.period += measured / 3;
  }
  std::printf("mean period %.4f s, linear theory %.4f s (%+.2f %%)\n", out.period, out.theory,
              100 * out.error());
  return out;
}

}  // namespace slosh
