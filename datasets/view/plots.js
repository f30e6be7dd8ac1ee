// crisp view: the panel's plots, drawn on 2D canvases (no plotting library: the page must
// work offline with what crisp serves).
"use strict";

// A line plot of the last `span` seconds of one or more series, each with its own colour.
class TimePlot {
  constructor(canvas, series, span) {
    this.canvas = canvas;
    this.series = series;  // [{label, color, unit}]
    this.span = span;
    this.samples = [];     // [t, v0, v1, ...]
  }
  clear() { this.samples = []; }
  add(t, values) {
    this.samples.push([t, ...values]);
    while (this.samples.length > 0 && this.samples[0][0] < t - this.span) this.samples.shift();
  }
  draw() {
    const c = this.canvas.getContext("2d");
    const w = this.canvas.width, h = this.canvas.height;
    c.clearRect(0, 0, w, h);
    c.fillStyle = "#fafafa";
    c.fillRect(0, 0, w, h);
    if (this.samples.length < 2) return;
    const t1 = this.samples[this.samples.length - 1][0], t0 = t1 - this.span;
    this.series.forEach((s, k) => {
      let max = 1e-12;
      for (const sample of this.samples) max = Math.max(max, Math.abs(sample[k + 1] || 0));
      c.strokeStyle = s.color;
      c.beginPath();
      this.samples.forEach((sample, i) => {
        const x = ((sample[0] - t0) / this.span) * w;
        const y = h - 4 - ((sample[k + 1] || 0) / max) * (h - 20);
        if (i === 0) c.moveTo(x, y); else c.lineTo(x, y);
      });
      c.stroke();
      c.fillStyle = s.color;
      c.fillText(`${s.label} (max ${(max * s.scale).toPrecision(3)} ${s.unit})`, 4 + 200 * k, 12);
    });
  }
}

// One bar per joint: |value| / limit, red beyond 90 %.
function drawBars(canvas, values, limits, label) {
  const c = canvas.getContext("2d");
  const w = canvas.width, h = canvas.height;
  c.clearRect(0, 0, w, h);
  c.fillStyle = "#fafafa";
  c.fillRect(0, 0, w, h);
  const n = values.length, bw = (w - 10) / Math.max(n, 1);
  for (let i = 0; i < n; ++i) {
    const limit = limits && limits[i] > 0 ? limits[i] : 1;
    const f = Math.min(1, Math.abs(values[i] || 0) / limit);
    c.fillStyle = f > 0.9 ? "#b00020" : "#4a7ab0";
    c.fillRect(5 + i * bw + 2, h - 14 - f * (h - 28), bw - 4, f * (h - 28));
    c.fillStyle = "#333";
    c.fillText(`${i + 1}: ${Math.round(f * 100)}%`, 5 + i * bw + 2, h - 2);
  }
  c.fillStyle = "#666";
  c.fillText(label, 5, 11);
}

// Log-spaced histogram (1 us .. 100 ms) of two timing series, counts since the page opened.
class TimingHistogram {
  constructor(canvas) {
    this.canvas = canvas;
    this.bins = 40;
    this.wake = new Array(this.bins).fill(0);
    this.compute = new Array(this.bins).fill(0);
  }
  clear() {
    this.wake.fill(0);
    this.compute.fill(0);
  }
  bin(us) {
    const b = Math.floor((Math.log10(Math.max(us, 1)) / 5) * this.bins);
    return Math.min(this.bins - 1, Math.max(0, b));
  }
  add(wake_us, compute_us) {
    ++this.wake[this.bin(wake_us)];
    ++this.compute[this.bin(compute_us)];
  }
  draw(overruns) {
    const c = this.canvas.getContext("2d");
    const w = this.canvas.width, h = this.canvas.height;
    c.clearRect(0, 0, w, h);
    c.fillStyle = "#fafafa";
    c.fillRect(0, 0, w, h);
    const max = Math.max(1, ...this.wake, ...this.compute);
    const bw = (w - 10) / this.bins;
    [[this.wake, "rgba(200,120,0,0.6)"], [this.compute, "rgba(40,90,170,0.6)"]].forEach(([counts, color]) => {
      c.fillStyle = color;
      counts.forEach((n, i) => {
        const bh = (Math.log1p(n) / Math.log1p(max)) * (h - 30);
        c.fillRect(5 + i * bw, h - 14 - bh, bw - 1, bh);
      });
    });
    c.fillStyle = "#333";
    ["1 us", "10 us", "100 us", "1 ms", "10 ms", "100 ms"].forEach((label, k) => {
      c.fillText(label, 5 + (k / 5) * (w - 30), h - 2);
    });
    c.fillStyle = "rgba(200,120,0,1)";
    c.fillText("wake-up latency", 5, 11);
    c.fillStyle = "rgba(40,90,170,1)";
    c.fillText("compute", 110, 11);
    c.fillStyle = overruns > 0 ? "#b00020" : "#333";
    c.fillText(`overruns ${overruns}`, 200, 11);
  }
}
