"use strict";
// The lesson page: the scene driven by one time slider, the evidence with a
// cursor at that time, the decision in steps, and rigid against slip with a mu
// and a grip-force slider. All data is in #slipkit-lesson (written by
// slipkit.viewer.lesson); nothing is fetched.
(() => {
  const data = JSON.parse(document.getElementById("slipkit-lesson").textContent);
  const COLORS = { rigid: "#2e8b3e", slip: "#1f6fc2", free: "#c62f2f", axial: "#e08a0b", prismatic: "#7b4fb0",
    planar: "#8a5a2b", level: "#222", engaged: "#f2c14e", window: "#58b368", lost: "#c62f2f" };
  const VERDICT_WORDS = {
    lost: "is lost: the pads cannot pass the pull, the handle slides out",
    turns: "turns in the fingers (slip): held, but the couple turns it",
    locks: "locks: it turns with the hand (rigid)",
  };
  const state = { time: data.scene.clock.start, mu: null, force: null, playing: false };
  const timePlots = [];
  const byId = (id) => document.getElementById(id);

  function text(tag, content, className) {
    const node = document.createElement(tag);
    if (className) node.className = className;
    node.textContent = content;
    return node;
  }

  // -- the scene (scene.js) -------------------------------------------------
  const pane = byId("meshcat-pane");
  const scene = SlipkitScene.create(pane, data.scene);
  const clock = data.scene.clock;

  // -- one time for everything ---------------------------------------------
  const slider = byId("time");
  slider.min = clock.start; slider.max = clock.end; slider.step = 1 / clock.fps; slider.value = clock.start;
  function setTime(time) {
    state.time = Math.min(clock.end, Math.max(clock.start, time));
    slider.value = state.time;
    byId("time-readout").textContent = `t = ${state.time.toFixed(2)} s`;
    scene.draw(state.time);
    timePlots.forEach((plot) => plot.setCursor(state.time));
    updateVerdicts();
  }
  slider.addEventListener("input", () => { pause(); setTime(parseFloat(slider.value)); });
  let last = null;
  function frame(now) {
    if (!state.playing) return;
    if (last !== null) {
      const next = state.time + (now - last) / 1000;
      setTime(next > clock.end ? clock.start : next);
    }
    last = now;
    requestAnimationFrame(frame);
  }
  function pause() { state.playing = false; byId("play").textContent = "Play"; }
  byId("play").addEventListener("click", () => {
    if (state.playing) return pause();
    state.playing = true; last = null; byId("play").textContent = "Pause";
    requestAnimationFrame(frame);
  });

  // -- summary and legend ----------------------------------------------------
  const summary = data.summary;
  const named = summary.source && !summary.source.startsWith("<") && summary.source !== "result";
  byId("summary").textContent = `${named ? `From ${summary.source}: r` : "R"}ecognized ${summary.base}, interaction ${summary.interaction}; `
    + `planned on the ${summary.robot} as ${summary.strategies.join(" and ")}. Move the time slider (or press Play): `
    + "the person's tongs, the handle and both robot arms move together, and every plot's cursor follows.";
  byId("scene-caption").textContent = `Left to right: ${summary.strategies.map((s) => `the ${s} plan`).join(", ")}, `
    + "each labelled above its arm, with its grip gauge beside the label. Drag to turn the view, scroll to zoom.";
  for (const [color, words] of data.legend) {
    const item = document.createElement("li");
    const swatch = text("span", "", "swatch");
    swatch.style.background = color;
    item.append(swatch, words);
    byId("legend").appendChild(item);
  }

  // -- the decision in steps (steps.js) ---------------------------------------
  SlipkitSteps.render(byId("steps"), data.steps, COLORS);

  // -- the evidence (paper Fig. 4) -------------------------------------------
  const evidence = data.evidence;
  const timeRange = [clock.start, clock.end];
  function timePlot(container, options, engaged = true) {
    const plot = new SlipkitPlot.Plot(container, Object.assign({ x: timeRange, xlabel: "time (s)" }, options));
    if (engaged && evidence.engaged) plot.span(evidence.engaged[0], evidence.engaged[1], { color: COLORS.engaged, opacity: 0.18,
      label: "engaged part (fitted)" });
    timePlots.push(plot);
    return plot;
  }
  function logRange(seriesList, level) {
    const values = seriesList.flat().filter((v) => v !== null && v > 0);
    if (level) values.push(level);
    const hi = Math.max(...values, 1e-3);
    return [Math.max(Math.min(...values, hi / 10), hi / 1e5), hi * 1.5];
  }
  function residualPanel(container, channel, models, title, unit, describe) {
    const residuals = evidence.residuals;
    const series = models.map((m) => [m, residuals.series[m] && residuals.series[m][channel]]).filter(([, s]) => s);
    if (!series.length) return;
    const level = evidence.levels[channel] && evidence.levels[channel].value;
    const plot = timePlot(container, { title, ylabel: unit, log: true, y: logRange(series.map(([, s]) => s), level) });
    for (const [model, values] of series) {
      plot.line(residuals.t, values, { color: COLORS[describe(model)], label: model,
        width: model.startsWith(`${evidence.base}/`) && describe(model) === evidence.base ? 2.4 : 1.5 });
    }
    if (level) plot.level(level, { color: COLORS.level, label: `error level ${+level.toPrecision(3)} ${unit}` });
  }
  const panels = byId("evidence-panels");
  byId("evidence-lead").textContent = "Each model predicts where the tongs should be and how they should turn; the residual "
    + "is how far the measurement is from that prediction. A model that stays under the dashed error level explains the "
    + "recording. The pads also measure how hard the handle was pulled along them against how hard it was squeezed.";
  evidence.missing.forEach((words) => panels.appendChild(text("p", words, "note")));
  if (evidence.residuals) {
    const bases = ["axial", "prismatic", "planar"].map((b) => `${b}/free`);
    residualPanel(panels, "position", bases, "position residual of each base (its free model)", "mm",
      (m) => m.split("/")[0]);
    const chosen = ["rigid", "slip", "free"].map((i) => `${evidence.base}/${i}`);
    residualPanel(panels, "orientation", chosen, `orientation residual on the ${evidence.base} base`, "deg",
      (m) => m.split("/")[1]);
    residualPanel(panels, "moment", chosen, `moment residual on the ${evidence.base} base`, "N m",
      (m) => m.split("/")[1]);
  }
  const friction = evidence.friction;
  if (friction) {
    const finite = friction.mu.filter((v) => v !== null);
    const top = Math.max(friction.mu_k_expected * 1.6, ...finite.map((v) => Math.min(v, 3)));
    const over = timePlot(panels, { title: "friction-to-grip ratio over time", ylabel: "F_f / F_g",
      y: [Math.min(0, ...finite), top] });
    over.line(friction.t, friction.mu, { color: "#555", width: 1.2, label: "per sample" });
    over.level(friction.mu_k_expected, { color: COLORS.slip, label: `sliding pads: ${friction.mu_k_expected}` });
    const densityTop = Math.max(...friction.density.filter((v) => v !== null)) * 1.1 || 1;
    const histogram = new SlipkitPlot.Plot(panels, { title: "its histogram and the three models' curves",
      xlabel: "F_f / F_g", ylabel: "density", x: [friction.edges[0], friction.edges[friction.edges.length - 1]],
      y: [0, densityTop] });
    histogram.bars(friction.edges, friction.density, { color: "#bbb", label: `${friction.samples} samples` });
    const curveTop = Math.max(...["rigid", "slip", "free"].flatMap((m) => friction.curves[m])) || 1;
    for (const model of ["rigid", "slip", "free"]) {
      const p = friction.probabilities && friction.probabilities[model];
      histogram.line(friction.grid, friction.curves[model].map((v) => v / curveTop * densityTop * 0.95),
        { color: COLORS[model], width: 2.2, label: `${model}${p !== undefined && p !== null ? `: P = ${p.toFixed(2)}` : ""}` });
    }
  }

  // -- rigid against slip ------------------------------------------------------
  const grip = data.grip;
  const plans = data.plans.map((plan) => Object.assign({}, plan, {
    ft: grip && plan.window_t ? SlipkitGrip.tangentialForce(plan.window_t, plan.window_positions, grip) : null,
  }));
  const muStart = plans.map((p) => p.mu).find((m) => typeof m === "number") || (grip ? grip.default_mu : 0.58);
  state.mu = muStart;
  const planPanels = byId("plan-panels");
  const turns = plans.flatMap((p) => p.hand_turn_deg.filter((v) => v !== null));
  const turnPlot = timePlot(planPanels, { title: "how far the robot's hand has turned", ylabel: "deg",
    y: [Math.min(0, ...turns) * 1.1, Math.max(5, ...turns) * 1.1] }, false);
  plans.forEach((plan) => turnPlot.line(plan.t.map((t) => t + plan.start), plan.hand_turn_deg,
    { color: COLORS[plan.strategy] || "#444", width: 2.2, label: `${plan.strategy} plan` }));

  function windowAt(plan, mu) {
    const hold = plan.ft.map((f) => SlipkitGrip.holdingForce(f, mu));
    const turn = plan.ft.map((f) => SlipkitGrip.turningForce(f, mu, grip));
    return { hold, turn };
  }
  function sampleAt(plan, time) {
    const local = time - plan.start;
    let i = 0;
    while (i + 1 < plan.window_t.length && plan.window_t[i + 1] <= local) i++;
    return i;
  }
  const forceTop = Math.max(20, ...plans.flatMap((p) => (p.grip_force_N || []).filter((v) => v !== null)),
    ...plans.filter((p) => p.ft).map((p) => 1.3 * Math.max(...windowAt(p, 0.25).turn))) ;
  const forceSlider = byId("force");
  const forceMax = Math.ceil(forceTop);
  forceSlider.max = forceMax;
  const muSlider = byId("mu");
  muSlider.value = state.mu;
  const gripPlots = plans.map((plan) => {
    const plot = timePlot(planPanels, { title: `${plan.strategy} plan: grip force and the grip window`,
      ylabel: "N", y: [0, forceMax] }, false);
    if (plan.grip_force_N && commandsGrip(plan)) plot.line(plan.grip_t.map((t) => t + plan.start), plan.grip_force_N,
      { color: COLORS[plan.strategy] || "#444", width: 2.4, label: "planned grip" });
    plot.legend(COLORS.window, "window: held, and the handle can turn", null, true);
    plot.legend("#000", "your grip (slider)", "4 3");
    return plot;
  });
  // The slider starts at the slip plan's own grip, or, for a slip plan that commands none (no
  // start held the handle), at what a slip grip would need at the largest pull: at the clock's
  // start the pull is 0, and a slider at 0 N would show every plan losing the handle.
  const slipPlan = plans.find((p) => p.strategy === "slip" && p.ft);
  state.force = !slipPlan ? 10 : commandsGrip(slipPlan) ? slipPlan.window_force_N[0]
    : Math.max(...slipPlan.ft.map((ft) => SlipkitGrip.plannedForce("slip", ft, state.mu, grip, slipPlan.min_force_N)));
  forceSlider.value = state.force;
  byId("grip-lead").textContent = grip
    ? "Two pads squeeze the handle with force N. They can pass a pull of up to 2 mu N along themselves, so below the "
      + "holding force the handle slides out. A twist tau about the handle also needs friction: up to the turning force "
      + "the handle turns between the pads (slip), above it the handle turns with the hand (rigid). Between the two is the "
      + `grip window. The planner squeezes ${grip.safety_factor} x the holding force for slip and ${grip.safety_factor} x `
      + "the turning force for rigid, and never less than what keeps the far pad pressed where the plan runs off the "
      + `mechanism's path along the finger travel (${grip.safety_factor} x K |e| / 2, K = ${(grip.arm_stiffness_N_m / 1000).toFixed(0)} `
      + "kN/m the arm's stiffness pressing the handle across it). Each plan's card says what its planner commanded. "
      + "Move mu and the grip to see the window and the verdict change. While the handle "
      + "turns, both pads slide and their friction goes into the turn: the pull then passes only within atan(mu) of the "
      + "direction the fingers close in, whatever the grip. A still hand holds a pull that turns by at most 2 atan(mu); "
      + "where it turns further (a wide door, a crank) the slip plan's hand turns about the handle only as far as keeps "
      + "the pull within 0.8 atan(mu) of it, and the handle turns the rest in the fingers. A slip plan whose pull "
      + "leaves the cone is infeasible."
    : "The grip window needs the planner's grip settings, which this page was not given.";

  // What the comparison that made these plans recommends, in its own words.
  const recommendation = byId("recommendation");
  if (data.comparison) {
    recommendation.textContent = `The comparison (slipkit compare) recommends ${data.comparison.recommended || "none"}: `
      + `${data.comparison.reason}. The plans share one base placement: ${data.comparison.placement}.`;
  } else {
    recommendation.remove();
  }

  function redrawWindows() {
    plans.forEach((plan, index) => {
      const plot = gripPlots[index];
      const group = plot.layer("window");
      if (plan.ft) {
        const { hold, turn } = windowAt(plan, state.mu);
        const times = plan.window_t.map((t) => t + plan.start);
        plot.area(times, hold, turn, { color: COLORS.window, opacity: 0.28 }, group);
        plot.area(times, hold.map(() => 0), hold, { color: COLORS.lost, opacity: 0.1 }, group);
        plot.line(times, hold, { color: COLORS.window, width: 1 }, group);
        plot.line(times, turn, { color: COLORS.window, width: 1 }, group);
      }
      plot.line(plot.options.x, [state.force, state.force], { color: "#000", dash: "4 3", width: 1.2 }, group);
    });
  }

  function updateVerdicts() {
    const box = byId("verdicts");
    box.textContent = "";
    for (const plan of plans) {
      const card = document.createElement("article");
      card.className = "verdict";
      card.id = `verdict-${plan.strategy}`;
      card.appendChild(text("h3", `${plan.strategy} plan`));
      if (!plan.ft) {
        card.appendChild(text("p", "No grip window: this plan has no grasp-point path, or the page has no grip settings."));
        box.appendChild(card);
        continue;
      }
      const i = sampleAt(plan, state.time);
      const ft = plan.ft[i];
      const hold = SlipkitGrip.holdingForce(ft, state.mu), turn = SlipkitGrip.turningForce(ft, state.mu, grip);
      const verdict = SlipkitGrip.verdict(state.force, ft, state.mu, grip);
      // the planner's own number; none where it planned no grip (no start held the handle)
      const planned = commandsGrip(plan) ? plan.window_force_N[i] : null;
      const plannedVerdict = planned === null ? null : SlipkitGrip.verdict(planned, ft, state.mu, grip);
      card.dataset.verdict = verdict;
      card.dataset.sample = i;
      card.classList.add(verdict);
      card.append(
        text("p", `At t = ${state.time.toFixed(2)} s the pads must pass ${ft.toFixed(2)} N: held from `
          + `${hold.toFixed(2)} N, turning until ${turn.toFixed(2)} N (mu = ${state.mu.toFixed(2)}).`),
        text("p", `With ${state.force.toFixed(2)} N the handle ${VERDICT_WORDS[verdict]}.`, "says"),
        plannedText(plan, planned, plannedVerdict));
      appendRollouts(card, plan.strategy);
      box.appendChild(card);
    }
  }

  // Whether the planner commanded a grip force for the plan (a plan that no start holds has none:
  // its trajectory's forces are zeros, with no mu they were planned at).
  function commandsGrip(plan) {
    return Boolean(plan.window_force_N) && typeof plan.mu === "number";
  }

  // What the plan squeezes (the planner's force at this sample, planned at the plan's mu) and
  // where that leaves the handle at the slider's mu. The hand's turn is told only where the
  // trajectory has it (a plan that no start holds has none: its arm stays at rest).
  function plannedText(plan, planned, plannedVerdict) {
    const turn = plan.hand_turn_total_deg === null || plan.hand_turn_total_deg === undefined
      ? "" : `; its hand turns ${Math.abs(plan.hand_turn_total_deg).toFixed(0)} deg in all`;
    const pace = typeof plan.time_scale === "number" && plan.feasible !== false
      ? ` It takes ${plan.time_scale.toFixed(2)} times the demonstrated time.` : "";
    const infeasible = plan.feasible === false ? ` Infeasible: ${plan.infeasible || "see the plan"}.` : "";
    if (planned === null) return text("p", `The plan commands no grip force${turn}.${infeasible}`);
    return text("p", `The plan squeezes ${planned.toFixed(2)} N (planned at mu = ${plan.mu.toFixed(2)}), so at this mu the handle `
      + `${{ lost: "would be lost", turns: "turns in the fingers", locks: "locks" }[plannedVerdict]}${turn}.${pace}${infeasible}`);
  }

  function appendRollouts(card, strategy) {
    const rollouts = (data.rollouts || []).filter((r) => r.strategy === strategy
      || (r.strategy === null && data.rollouts.length === 1 && strategy === (slipPlan || plans[0]).strategy));
    for (const rollout of rollouts) {
      const physics = document.createElement("div");
      physics.className = "rollout";
      const verdict = rollout.success === true ? "succeeded" : rollout.success === false ? "failed" : "gave no verdict";
      physics.appendChild(text("h4", `Physics rollout (MuJoCo): ${verdict}`));
      rollout.reasons.forEach((reason) => physics.appendChild(text("p", reason)));
      if (rollout.figures.length) {
        const table = document.createElement("dl");
        rollout.figures.forEach(([name, value]) => table.append(text("dt", name), text("dd", value)));
        physics.appendChild(table);
      }
      card.appendChild(physics);
    }
  }

  function setMu(mu) {
    state.mu = mu; muSlider.value = mu;
    byId("mu-readout").textContent = mu.toFixed(3);
    redrawWindows(); updateVerdicts();
  }
  function setForce(force) {
    state.force = force; forceSlider.value = force;
    byId("force-readout").textContent = force.toFixed(2);
    redrawWindows(); updateVerdicts();
  }
  muSlider.addEventListener("input", () => setMu(parseFloat(muSlider.value)));
  forceSlider.addEventListener("input", () => setForce(parseFloat(forceSlider.value)));

  // The planner's forces, which the cards show, must be this window's formula at the plan's mu,
  // raised only by the arm's squeeze (at most its largest, from the plan's largest departure), or
  // the page says so.
  for (const plan of plans) {
    if (!plan.ft || !plan.window_force_N || typeof plan.mu !== "number") continue;
    const squeeze = SlipkitGrip.squeezeForce(plan.departure_max_mm || 0, grip);
    const own = plan.window_t.map((_, i) => SlipkitGrip.plannedForce(plan.strategy, plan.ft[i], plan.mu, grip, plan.min_force_N));
    const off = plan.window_force_N.map((f, i) => f < own[i] ? (own[i] - f) / Math.max(own[i], 1e-9)
      : Math.max(0, f - Math.max(own[i], squeeze)) / Math.max(f, 1e-9));
    const worst = Math.max(...off);
    plan.matches = worst < 1e-3;
    plan.squeezed = plan.window_force_N.some((f, i) => f > own[i] * (1 + 1e-3));
    if (!plan.matches) byId("grip-lead").textContent += ` Note: the ${plan.strategy} plan's grip force differs from this `
      + "window's formula by up to " + (100 * worst).toFixed(1) + " % (it was planned with other grip settings than the defaults shown here).";
    else if (plan.squeezed) byId("grip-lead").textContent += ` The ${plan.strategy} plan runs up to `
      + `${plan.departure_max_mm.toFixed(2)} mm off the mechanism's path along the finger travel, so its planner squeezes up to `
      + `${squeeze.toFixed(1)} N, above the window's formula.`;
  }

  byId("footer").textContent = "Made by slipkit (slipkit lesson). Formulas: execute/grip.py; method: Hagenow et al., "
    + "Recognizing Orientation Slip in Human Demonstrations.";
  setMu(state.mu);
  setForce(state.force);
  // lesson.html#t=2.5 opens at that time (a link to a moment of the demonstration).
  const linked = parseFloat((location.hash.match(/t=(-?[0-9.]+)/) || [])[1]);
  setTime(Number.isFinite(linked) ? linked : clock.start);
  window.slipkitLesson = { setTime, setMu, setForce, state, plans, ready: false };
  scene.load().then(() => { setTime(state.time); window.slipkitLesson.ready = true; }, (error) => {
    pane.textContent = `The 3D scene could not be shown: ${error}`;
    throw error;
  });
})();
