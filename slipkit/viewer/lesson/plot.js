"use strict";
// Small SVG plots drawn from the data the page holds, so that the time cursor
// and the sliders can move them: lines, shaded bands and areas, bars, a
// horizontal level, a vertical cursor. Linear or log10 y axis.
const SlipkitPlot = (() => {
  const SVG = "http://www.w3.org/2000/svg";
  const MARGIN = { left: 58, right: 12, top: 26, bottom: 36 };

  function element(name, attributes, parent) {
    const node = document.createElementNS(SVG, name);
    for (const [key, value] of Object.entries(attributes || {})) node.setAttribute(key, value);
    if (parent) parent.appendChild(node);
    return node;
  }

  function niceTicks(low, high, count) {
    const span = high - low || 1;
    const step0 = Math.pow(10, Math.floor(Math.log10(span / count)));
    const step = [1, 2, 5, 10].map((m) => m * step0).find((s) => span / s <= count) || 10 * step0;
    const ticks = [];
    for (let v = Math.ceil(low / step) * step; v <= high + 1e-9 * span; v += step) ticks.push(+v.toPrecision(12));
    return ticks;
  }

  function label(value) {
    const a = Math.abs(value);
    if (a !== 0 && (a < 0.01 || a >= 1e4)) return value.toExponential(0);
    return String(+value.toPrecision(3));
  }

  class Plot {
    // options: {title, xlabel, ylabel, x: [lo, hi], y: [lo, hi], log, width, height}
    constructor(container, options) {
      this.options = options;
      this.width = options.width || 460;
      this.height = options.height || 210;
      const figure = document.createElement("figure");
      figure.className = "plot";
      container.appendChild(figure);
      this.svg = element("svg", { viewBox: `0 0 ${this.width} ${this.height}`, role: "img",
        "aria-label": options.title || "" }, figure);
      this.legendBox = document.createElement("figcaption");
      figure.appendChild(this.legendBox);
      this.x0 = MARGIN.left; this.x1 = this.width - MARGIN.right;
      this.y0 = this.height - MARGIN.bottom; this.y1 = MARGIN.top;
      const clip = `clip${Plot.count = (Plot.count || 0) + 1}`;
      const defs = element("defs", {}, this.svg);
      element("rect", { x: this.x0, y: this.y1, width: this.x1 - this.x0, height: this.y0 - this.y1 },
        element("clipPath", { id: clip }, defs));
      this.background = element("g", { "clip-path": `url(#${clip})` }, this.svg);
      this.axes = element("g", { class: "axes" }, this.svg);
      this.content = element("g", { "clip-path": `url(#${clip})` }, this.svg);
      this.layers = {};
      this.cursorLine = element("line", { class: "cursor", y1: this.y1, y2: this.y0, x1: -10, x2: -10 }, this.svg);
      this.drawAxes();
    }

    sx(x) {
      const [lo, hi] = this.options.x;
      return this.x0 + (x - lo) / ((hi - lo) || 1) * (this.x1 - this.x0);
    }

    sy(y) {
      let [lo, hi] = this.options.y;
      if (this.options.log) { y = Math.log10(Math.max(y, lo)); lo = Math.log10(lo); hi = Math.log10(hi); }
      return this.y0 - (y - lo) / ((hi - lo) || 1) * (this.y0 - this.y1);
    }

    drawAxes() {
      const o = this.options, g = this.axes;
      element("rect", { x: this.x0, y: this.y1, width: this.x1 - this.x0, height: this.y0 - this.y1, class: "frame" }, g);
      for (const v of niceTicks(o.x[0], o.x[1], 6)) {
        element("line", { x1: this.sx(v), x2: this.sx(v), y1: this.y0, y2: this.y0 + 4, class: "tick" }, g);
        element("text", { x: this.sx(v), y: this.y0 + 15, class: "tick-label", "text-anchor": "middle" }, g)
          .textContent = label(v);
      }
      const yTicks = o.log ? this.logTicks() : niceTicks(o.y[0], o.y[1], 4);
      for (const v of yTicks) {
        element("line", { x1: this.x0, x2: this.x1, y1: this.sy(v), y2: this.sy(v), class: "grid" }, g);
        element("text", { x: this.x0 - 5, y: this.sy(v) + 4, class: "tick-label", "text-anchor": "end" }, g)
          .textContent = label(v);
      }
      element("text", { x: this.x0, y: 16, class: "title" }, g).textContent = o.title || "";
      element("text", { x: (this.x0 + this.x1) / 2, y: this.height - 4, class: "axis-label", "text-anchor": "middle" }, g)
        .textContent = o.xlabel || "";
      const ylabel = element("text", { x: 0, y: 0, class: "axis-label", "text-anchor": "middle",
        transform: `translate(13 ${(this.y0 + this.y1) / 2}) rotate(-90)` }, g);
      ylabel.textContent = o.ylabel || "";
    }

    logTicks() {
      const ticks = [];
      for (let e = Math.floor(Math.log10(this.options.y[0])); e <= Math.ceil(Math.log10(this.options.y[1])); e++) {
        const v = Math.pow(10, e);
        if (v >= this.options.y[0] && v <= this.options.y[1]) ticks.push(v);
      }
      return ticks;
    }

    // A group cleared and redrawn when a slider moves (`name`), or the fixed content.
    layer(name) {
      if (!name) return this.content;
      if (!this.layers[name]) this.layers[name] = element("g", {}, this.content);
      while (this.layers[name].firstChild) this.layers[name].removeChild(this.layers[name].firstChild);
      return this.layers[name];
    }

    path(xs, ys) {
      let d = "", pen = false;
      for (let i = 0; i < xs.length; i++) {
        const ok = xs[i] !== null && ys[i] !== null && Number.isFinite(ys[i]) && (!this.options.log || ys[i] > 0);
        if (!ok) { pen = false; continue; }
        d += `${pen ? "L" : "M"}${this.sx(xs[i]).toFixed(1)},${this.sy(ys[i]).toFixed(1)}`;
        pen = true;
      }
      return d;
    }

    line(xs, ys, style, group) {
      element("path", { d: this.path(xs, ys), fill: "none", stroke: style.color, "stroke-width": style.width || 1.6,
        "stroke-dasharray": style.dash || "", class: style.className || "" }, group || this.content);
      if (style.label) this.legend(style.color, style.label, style.dash);
    }

    level(y, style, group) { this.line(this.options.x, [y, y], Object.assign({ dash: "5 4" }, style), group); }

    // Shaded vertical span [x0, x1] (the engaged part), behind everything.
    span(x0, x1, style) {
      element("rect", { x: this.sx(x0), y: this.y1, width: Math.max(this.sx(x1) - this.sx(x0), 0),
        height: this.y0 - this.y1, fill: style.color, opacity: style.opacity || 0.15 }, this.background);
      if (style.label) this.legend(style.color, style.label, null, true);
    }

    // Area between lows and highs over xs (the grip window).
    area(xs, lows, highs, style, group) {
      let d = "";
      xs.forEach((x, i) => { d += `${i ? "L" : "M"}${this.sx(x).toFixed(1)},${this.sy(highs[i]).toFixed(1)}`; });
      for (let i = xs.length - 1; i >= 0; i--) d += `L${this.sx(xs[i]).toFixed(1)},${this.sy(lows[i]).toFixed(1)}`;
      element("path", { d: d + "Z", fill: style.color, opacity: style.opacity || 0.25, stroke: "none" }, group || this.content);
    }

    bars(edges, heights, style) {
      heights.forEach((h, i) => {
        if (h === null) return;
        element("rect", { x: this.sx(edges[i]), width: Math.max(this.sx(edges[i + 1]) - this.sx(edges[i]) - 0.5, 0.5),
          y: this.sy(h), height: this.y0 - this.sy(h), fill: style.color, opacity: 0.8 }, this.content);
      });
      if (style.label) this.legend(style.color, style.label, null, true);
    }

    legend(color, text, dash, box) {
      const item = document.createElement("span");
      item.className = "key";
      const mark = document.createElement("i");
      mark.className = box ? "box" : dash ? "dashed" : "solid";
      mark.style.setProperty("--key", color);
      item.append(mark, text);
      this.legendBox.appendChild(item);
    }

    setCursor(x) {
      const at = this.sx(Math.min(Math.max(x, this.options.x[0]), this.options.x[1]));
      this.cursorLine.setAttribute("x1", at);
      this.cursorLine.setAttribute("x2", at);
      this.cursorX = x;
    }
  }

  return { Plot, element };
})();
