// Live plots on 2-D canvases: named series against time over a sliding window.
export class Plot {
  constructor(canvas, title, series, window = 10) {
    this.c = canvas; this.ctx = canvas.getContext('2d'); this.title = title;
    this.series = series;  // [{name, color, dash}]
    this.window = window; this.t = []; this.v = series.map(() => []);
  }
  clear() { this.t = []; this.v = this.series.map(() => []); }
  add(t, values) {
    if (this.t.length && t < this.t[this.t.length - 1]) this.clear();  // a reset or a seek back
    if (this.t.length && t === this.t[this.t.length - 1]) return;
    this.t.push(t); values.forEach((x, i) => this.v[i].push(x));
    while (this.t.length && this.t[0] < t - this.window) { this.t.shift(); this.v.forEach(a => a.shift()); }
  }
  draw() {
    const { ctx, c } = this, W = c.width, H = c.height, L = 34, R = 4, T = 16, B = 14;
    ctx.fillStyle = '#15171b'; ctx.fillRect(0, 0, W, H);
    ctx.fillStyle = '#ccd'; ctx.font = '11px sans-serif'; ctx.fillText(this.title, L, 11);
    let x = L + ctx.measureText(this.title).width + 10;
    for (const s of this.series) { ctx.fillStyle = s.color; ctx.fillText(s.name, x, 11); x += ctx.measureText(s.name).width + 8; }
    if (this.t.length < 2) return;
    let lo = Infinity, hi = -Infinity;
    for (const a of this.v) for (const y of a) { lo = Math.min(lo, y); hi = Math.max(hi, y); }
    if (hi - lo < 1e-3) { hi += 5e-4; lo -= 5e-4; }
    const pad = 0.08 * (hi - lo); lo -= pad; hi += pad;
    const t1 = this.t[this.t.length - 1], t0 = t1 - this.window;
    const px = t => L + (W - L - R) * (t - t0) / this.window, py = y => T + (H - T - B) * (hi - y) / (hi - lo);
    ctx.strokeStyle = '#333a44'; ctx.lineWidth = 1; ctx.beginPath();
    for (let k = 0; k <= 4; k++) { const y = T + (H - T - B) * k / 4; ctx.moveTo(L, y); ctx.lineTo(W - R, y); } ctx.stroke();
    ctx.fillStyle = '#889'; ctx.fillText(hi.toFixed(2), 2, T + 4); ctx.fillText(lo.toFixed(2), 2, H - B);
    ctx.fillText(`${t1.toFixed(1)} s`, W - 44, H - 2);
    this.series.forEach((s, i) => {
      ctx.strokeStyle = s.color; ctx.setLineDash(s.dash || []); ctx.lineWidth = 1.4; ctx.beginPath();
      this.t.forEach((t, k) => { const X = px(t), Y = py(this.v[i][k]); k ? ctx.lineTo(X, Y) : ctx.moveTo(X, Y); });
      ctx.stroke();
    });
    ctx.setLineDash([]);
  }
}
