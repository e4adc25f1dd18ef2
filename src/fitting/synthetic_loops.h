#pragma once
// The project's own test-rig simulator: a sinusoidal displacement x = X sin(2 pi f t),
// starting at rest with z = 0, through a spring with the Bouc–Wen law of model/bouc_wen.h
// (exact |z|^n, no smoothing) and a viscous damper, sampled uniformly, with Gaussian
// measurement noise on the force. Used to make the shipped example data and the tests'
// loops; it shares no integration code with the fit (continuous-time RK4 with the exact
// sinusoidal velocity, many steps per sample).
#include <cstdint>

#include "fitting/fit_parameters.h"
#include "fitting/loop_data.h"

namespace halfcar {

struct SyntheticLoopSpec {
  double amplitude = 0.02;        // X [m]
  double frequency = 1.0;         // f [Hz]
  double cycles = 3.0;            // length of the record in periods
  int samples = 2000;             // number of samples (uniform, first at t = 0)
  double force_noise = 0.0;       // noise standard deviation / force range of the clean loop
  double displacement_noise = 0.0;  // [m] noise standard deviation on the recorded x
  uint64_t seed = 1;              // noise stream (mt19937_64 + Box–Muller, portable)
  int steps_per_sample = 20;      // RK4 steps of the simulator per sample interval
};

// `p` holds the true parameters (force_offset included; initial z is 0).
LoopData SimulateLoop(const SharedVector& p, const SyntheticLoopSpec& spec);

}  // namespace halfcar
