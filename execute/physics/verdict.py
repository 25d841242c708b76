"""Whether the handle really did what the plan promised, and why not.

A rollout succeeds when none of these holds (each gives one reason):

- the grasp was lost;
- the mechanism's coordinate left the plan by more than the tolerance
  (``angle_tolerance_deg`` for a door or crank, ``travel_tolerance_m`` for a
  drawer or a block) at any time;
- the handle's turn in the hand left the plan's by more than
  ``slip_tolerance_deg`` (slip, free) or ``rigid_tolerance_deg`` (rigid);
- slip: turning the handle in the fingers took a larger couple than the
  ``handle_torque_Nm`` the plan's grip assumes (the couple's 95th percentile): the handle locks and the door
  fights the hand;
- the plan breaks its own strategy: a slip plan whose hand turns about the
  slip axis by more than ``hand_turn_tolerance_deg`` (unless the plan says its hand
  turns by the friction cone's schedule, ``metrics.slip.bounded_by_cone``: then one
  whose handle is planned to turn in the hand by no more than that), a rigid one whose hand
  does not turn with the handle (planned turn in hand beyond ``rigid_tolerance_deg``);
- the handle slid along its axis by more than ``drift_tolerance_m``;
- the gripper (arm mode: the arm) pressed on the door, frame, drawer, cabinet or
  surface with more than ``environment_tolerance_N``: the plan keeps clear of them;
- arm mode: a joint's torque sat at its limit on more than 2 % of the steps, or the
  tool missed its planned position by more than 5 mm.
"""

from __future__ import annotations


def reasons(strategy: str, kind: str, figures: dict, settings, arm: dict | None = None,
            slip_bounded: bool = False) -> list[str]:
    """The failures of a rollout in words; empty when it succeeded."""
    out = []
    if figures["grasp_lost"]:
        out.append(f"the grasp was lost at t = {figures['grasp_lost_t']:.2f} s ({figures['grasp_lost_how']})")
    coordinate = figures["coordinate"]
    tolerance = settings.angle_tolerance_deg if kind == "hinge" else settings.travel_tolerance_m
    if coordinate["error_max"] > tolerance:
        unit = "deg" if kind == "hinge" else "m"
        out.append(f"the {coordinate['kind']} left the plan by {coordinate['error_max']:.3g} {unit} "
                   f"(end {coordinate['error_end']:.3g} {unit}; tolerance {tolerance:g} {unit})")
    turn = figures["turn_in_hand_deg"]
    turn_tolerance = settings.rigid_tolerance_deg if strategy == "rigid" else settings.slip_tolerance_deg
    if turn["error_max"] > turn_tolerance:
        out.append(f"the handle turned {turn['achieved_end']:.1f} deg in the hand against the plan's "
                   f"{turn['planned_end']:.1f} deg (off by up to {turn['error_max']:.1f} deg; "
                   f"tolerance {turn_tolerance:g} deg)")
    couple = figures["couple_Nm"]
    if strategy != "rigid" and couple["p95"] > couple["allowed"]:
        out.append(f"the handle locks: turning it in the fingers took {couple['p95']:.2f} N·m, more than the "
                   f"{couple['allowed']:.2f} N·m the plan's grip allows (the door fights the hand)")
    out += _strategy_broken(strategy, figures, settings, slip_bounded)
    if figures["drift_along_axis_m"] > settings.drift_tolerance_m:
        out.append(f"the handle slid {figures['drift_along_axis_m'] * 1e3:.1f} mm along its axis "
                   f"(tolerance {settings.drift_tolerance_m * 1e3:g} mm)")
    if figures["environment_force_max_N"] > settings.environment_tolerance_N:
        out.append(f"the robot pressed on the environment with {figures['environment_force_max_N']:.1f} N "
                   f"(the plan keeps clear of it; tolerance {settings.environment_tolerance_N:g} N)")
    if arm is not None:
        out += arm_reasons(arm)
    return out


def _strategy_broken(strategy: str, figures: dict, settings, slip_bounded: bool) -> list[str]:
    hand_turn = figures["hand_turn_planned_deg"]
    planned_slip = abs(figures["turn_in_hand_deg"]["planned_end"])
    if strategy == "slip" and slip_bounded:
        if planned_slip > settings.hand_turn_tolerance_deg:
            return []
        return [f"the planned hand turns {hand_turn:.1f} deg about the slip axis and the handle only "
                f"{planned_slip:.1f} deg in it: a rigid plan at a slip plan's grip "
                f"(tolerance {settings.hand_turn_tolerance_deg:g} deg)"]
    if strategy == "slip" and hand_turn > settings.hand_turn_tolerance_deg:
        return [f"the planned hand turns {hand_turn:.1f} deg about the slip axis; a slip plan keeps it "
                f"still (tolerance {settings.hand_turn_tolerance_deg:g} deg)"]
    planned_turn = abs(figures["turn_in_hand_deg"]["planned_end"])
    if strategy == "rigid" and planned_turn > settings.rigid_tolerance_deg:
        return [f"the planned hand does not turn with the handle: the handle would turn {planned_turn:.1f} deg "
                f"in a rigid grasp (tolerance {settings.rigid_tolerance_deg:g} deg)"]
    return []


#: Share of the steps a joint torque may sit at its limit (a contact's transient) before it counts.
SATURATION_ALLOWED = 0.02


def arm_reasons(arm: dict) -> list[str]:
    out = []
    if arm["saturated_fraction"] > SATURATION_ALLOWED:
        out.append(f"joint torques saturated on {arm['saturated_fraction'] * 100:.1f} % of the steps "
                   f"(worst: {arm['worst_joint']})")
    if arm["tracking_error_max_mm"] > arm["tolerance_mm"]:
        out.append(f"the arm missed the planned tool position by {arm['tracking_error_max_mm']:.1f} mm "
                   f"(tolerance {arm['tolerance_mm']:g} mm)")
    return out
