"""The one-screen summary of a :class:`~execute.physics.trial.Rollout`."""

from __future__ import annotations


def _coordinate(figures: dict) -> str:
    c = figures["coordinate"]
    fmt = "{:.1f}" if c["unit"] == "deg" else "{:.3f}"
    planned = ", ".join(fmt.format(v) for v in c["planned_end"])
    achieved = ", ".join(fmt.format(v) for v in c["achieved_end"])
    return (f"{c['kind']}: {achieved} {c['unit']} against the plan's {planned} "
            f"(error end {fmt.format(c['error_end'])}, max {fmt.format(c['error_max'])})")


def summary(rollout) -> str:
    f = rollout.figures
    turn, pads, couple = f["turn_in_hand_deg"], f["pad_force_N"], f["couple_Nm"]
    lost = f"lost at t = {f['grasp_lost_t']:.2f} s" if f["grasp_lost"] else "held"
    lines = [
        f"rollout: {rollout.strategy} plan, {rollout.mode} mode, {rollout.mechanism['name']} "
        f"({rollout.mechanism['kind']} joint), grip x{rollout.grip_scale:g}",
        f"  {_coordinate(f)}",
        f"  handle turn in the hand: {turn['achieved_end']:.1f} deg against the plan's {turn['planned_end']:.1f} deg "
        f"(error max {turn['error_max']:.1f} deg)",
        f"  handle drift along its axis: {f['drift_along_axis_m'] * 1e3:.1f} mm; off the grasp point up to "
        f"{f['offset_in_grasp_max_m'] * 1e3:.1f} mm",
        f"  pad normal force: left {pads['left_mean']:.1f} N, right {pads['right_mean']:.1f} N against "
        f"{pads['commanded_mean']:.1f} N commanded",
        f"  couple to turn the handle: {couple['p95']:.2f} N·m (95th percentile; peak {couple['max']:.2f} N·m; "
        f"plan allows {couple['allowed']:.2f} N·m)",
        f"  grasp: {lost}; peak contact force on the environment: {f['environment_force_max_N']:.1f} N",
        f"  hand tracking: {f['hand_tracking']['position_max_mm']:.1f} mm, "
        f"{f['hand_tracking']['orientation_max_deg']:.1f} deg",
    ]
    if rollout.arm is not None:
        arm = rollout.arm
        lines.append(f"  arm: tracking {arm['tracking_error_max_mm']:.1f} mm, joint error "
                     f"{arm['joint_error_max_deg']:.2f} deg, torque saturated on "
                     f"{arm['saturated_fraction'] * 100:.1f} % of steps")
    if rollout.creep:
        c = rollout.creep
        lines.append(f"  creep (static hold at {c['grip_N']:.0f} N, {c['load_N']:.0f} N load): "
                     f"{c['speed_mm_s']:.4f} mm/s, {c['turn_deg_s']:.4f} deg/s")
    s = rollout.speed
    lines.append(f"  simulated {s['simulated_s']:.2f} s in {s['wall_s']:.2f} s "
                 f"({s['real_time_factor']:.0f}x real time, one thread; {s['real_time_factor_cpu']:.0f}x per CPU second)")
    verdict = "SUCCESS" if rollout.success else "FAILURE"
    lines.append(f"verdict: {verdict}" + ("" if rollout.success else ": " + "; ".join(rollout.reasons)))
    return "\n".join(lines)
