#pragma once
// An analytic stand-in for a parallel gripper's fingers, to test the gripper's loop without
// a simulator: the opening x as one mass (both fingers and their drive's reflected inertia)
// between hard stops at the range's ends, and optionally an object of width w as a stiff,
// damped spring the fingers squeeze. Integrated semi-implicitly in substeps.
#include <cmath>

namespace crisp::test {

struct FingerPlant {
  double mass = 0.2;   // kg, on the opening
  double x = 0.08;     // opening (m)
  double v = 0.0;      // its rate (m/s)
  double x_min = 0.0;  // hard stops (m)
  double x_max = 0.08;
  bool object = false;  // an object between the fingers
  double object_width = 0.05;
  double contact_k = 2e5;    // N/m: a firm object (40 N squeeze: 0.2 mm)
  double contact_d = 200;    // N s/m
  double contact_force = 0;  // N, the last substep's
  double damping = 0;        // N s/m on the opening's rate (a drive's drag; 0: none)

  // Advances dt under a closing force F (N, + closes).
  void step(double closing_force, double dt, int substeps = 10) {
    const double h = dt / substeps;
    for (int i = 0; i < substeps; ++i) {
      contact_force = 0.0;
      if (object && x < object_width)
        contact_force = std::fmax(0.0, contact_k * (object_width - x) - contact_d * v);
      const double a = (-closing_force + contact_force - damping * v) / mass;
      v += a * h;
      x += v * h;
      if (x < x_min) x = x_min, v = std::fmax(v, 0.0);
      if (x > x_max) x = x_max, v = std::fmin(v, 0.0);
    }
  }
};

}  // namespace crisp::test
