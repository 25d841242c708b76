"use strict";
// The grip window of execute/grip.py, computed in the page: the same formulas,
// in the same order of operations (tests/viewer/test_lesson_grip.py evaluates
// both at many points and requires equal values).
//
// Two flat pads hold a cylindrical handle of radius r with Coulomb friction mu:
// they pass a tangential force up to 2 mu N and a couple about the handle up to
// 2 mu N r. f_t(t) = F_load + m_handle |a(t)| (a: the grasp point's acceleration
// along the planned, time-scaled path, by numpy.gradient's finite differences).
//   holding force  N_hold = f_t / (2 mu): below it the handle slides out (lost);
//   turning force  N_turn = sqrt(f_t^2 + (tau / r)^2) / (2 mu): below it (and at
//   or above N_hold) the couple tau turns the handle in the fingers (turns); at or
//   above it the handle turns with the hand (locks).
// The planner squeezes s N_hold for slip and free (inside the window when it is
// below N_turn) and s N_turn for rigid, s the safety factor, at least the
// gripper's minimum, and at least s K |e . y| / 2 where the plan runs e off the
// mechanism's path along the finger travel y (the arm's stiffness K pressing
// the handle into the far pad: the squeeze). The page shows the planner's own
// force; these formulas draw the window and check that force.
const SlipkitGrip = (() => {
  // numpy.gradient of 1-D `values` at coordinates `t` (edge_order 1): uniform
  // spacing is numpy's scalar case, whose formula differs in rounding.
  function gradient(t, values) {
    const n = t.length;
    const out = new Array(n);
    const dx = [];
    for (let i = 0; i + 1 < n; i++) dx.push(t[i + 1] - t[i]);
    const uniform = dx.every((d) => d === dx[0]);
    for (let i = 1; i + 1 < n; i++) {
      if (uniform) {
        out[i] = (values[i + 1] - values[i - 1]) / (2.0 * dx[0]);
      } else {
        const dx1 = dx[i - 1], dx2 = dx[i];
        const a = -dx2 / (dx1 * (dx1 + dx2));
        const b = (dx2 - dx1) / (dx1 * dx2);
        const c = dx1 / (dx2 * (dx1 + dx2));
        out[i] = a * values[i - 1] + b * values[i] + c * values[i + 1];
      }
    }
    out[0] = (values[1] - values[0]) / dx[0];
    out[n - 1] = (values[n - 1] - values[n - 2]) / dx[n - 2];
    return out;
  }

  // |second time derivative| of positions (n x 3), m/s^2 (execute.grip.path_acceleration).
  function pathAcceleration(t, positions) {
    const n = t.length;
    if (n < 3) return new Array(n).fill(0.0);
    const columns = [0, 1, 2].map((k) => gradient(t, gradient(t, positions.map((p) => p[k]))));
    return columns[0].map((_, i) => Math.sqrt(columns[0][i] * columns[0][i] + columns[1][i] * columns[1][i]
      + columns[2][i] * columns[2][i]));
  }

  // Tangential force the grasp passes to the handle, N, per sample.
  function tangentialForce(t, positions, settings) {
    return pathAcceleration(t, positions).map((a) => settings.load_force_N + settings.handle_mass_kg * a);
  }

  function holdingForce(ft, mu) { return ft / (2 * mu); }

  function turningForce(ft, mu, settings) {
    return Math.hypot(ft, settings.handle_torque_Nm / settings.handle_radius_m) / (2 * mu);
  }

  // The grip that keeps the far pad pressed against the arm's squeeze for a plan
  // `departureMm` off the mechanism's path along the finger travel, N.
  function squeezeForce(departureMm, settings) {
    return settings.safety_factor * settings.arm_stiffness_N_m * (departureMm / 1000) / 2;
  }

  // The force the planner commands for `strategy` at tangential force ft, N, with the
  // squeeze's force `squeezeN` at that sample (0: none).
  function plannedForce(strategy, ft, mu, settings, minForce, squeezeN = 0) {
    const force = strategy === "rigid" ? settings.safety_factor * turningForce(ft, mu, settings)
      : settings.safety_factor * ft / (2 * mu);
    return Math.max(Math.max(force, minForce), squeezeN);
  }

  // What a grip of `force` N does at tangential force ft: "lost", "turns" or "locks".
  function verdict(force, ft, mu, settings) {
    if (force < holdingForce(ft, mu)) return "lost";
    if (force < turningForce(ft, mu, settings)) return "turns";
    return "locks";
  }

  return { gradient, pathAcceleration, tangentialForce, holdingForce, turningForce, squeezeForce, plannedForce,
    verdict };
})();
