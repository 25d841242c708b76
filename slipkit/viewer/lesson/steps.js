"use strict";
// The decision in steps (steps.py): per step its title, two sentences, the nine
// probabilities as bars where the step has them, and its numbers.
const SlipkitSteps = (() => {
  function text(tag, content, className) {
    const node = document.createElement(tag);
    if (className) node.className = className;
    node.textContent = content;
    return node;
  }

  function probabilityBars(bars, colors) {
    const box = document.createElement("div");
    box.className = "bars";
    for (const [name, label] of [["residual", "residuals"], ["friction", "friction"], ["combined", "both (product)"]]) {
      const group = document.createElement("div");
      group.className = "bar-group";
      group.appendChild(text("h4", label));
      const values = bars[name];
      for (const model of ["rigid", "slip", "free"]) {
        const p = values ? values[model] : null;
        const row = document.createElement("div");
        row.className = "bar-row";
        const bar = text("span", "", "bar");
        bar.style.width = `${p === null || p === undefined ? 0 : 100 * p}%`;
        bar.style.background = colors[model];
        const track = text("span", "", "bar-track");
        track.appendChild(bar);
        row.append(text("span", model, "bar-name"), track,
          text("span", p === null || p === undefined ? "none" : p.toFixed(2), "bar-value"));
        group.appendChild(row);
      }
      box.appendChild(group);
    }
    return box;
  }

  function render(container, steps, colors) {
    for (const step of steps) {
      const box = document.createElement("article");
      box.className = "step";
      box.appendChild(text("h3", step.title));
      step.sentences.forEach((sentence) => box.appendChild(text("p", sentence)));
      if (step.bars) box.appendChild(probabilityBars(step.bars, colors));
      if (step.numbers.length) {
        const table = document.createElement("dl");
        for (const [name, value] of step.numbers) table.append(text("dt", name), text("dd", value));
        box.appendChild(table);
      }
      container.appendChild(box);
    }
  }

  return { render };
})();
