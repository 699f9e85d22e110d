// cpwalk live viewer: WebSocket client (docs/serve.md), inputs (keyboard, sliders, gamepad,
// push by dragging or buttons, hand pulls), status, plots, and the replay of a run directory.
import { View3D } from './view3d.js';
import { Plot } from './plots.js';

const $ = id => document.getElementById(id);
const QP = ['optimal', 'infeasible', 'iteration limit', 'time limit', 'numerical failure', 'invalid input'];
const app = window.cpwalk = { hello: null, state: null, frames: 0, rateHz: 0, errors: [], sent: 0,
  dropped: 0, connected: false, keyLatency: null, webgl: true, saved: null };

let view;
try { view = new View3D($('view')); } catch (e) { app.webgl = false; $('view').textContent = 'WebGL unavailable: ' + e; }
const plotCp = new Plot($('plot-cp'), 'CP / ZMP x (m)', [
  { name: 'cp', color: '#ff4a4a' }, { name: 'zmp', color: '#4aff7a' }, { name: 'zmp ref', color: '#2f9e55', dash: [3, 3] }]);
const plotVel = new Plot($('plot-vel'), 'velocity (m/s)', [
  { name: 'cmd vx', color: '#7a8cff', dash: [4, 3] }, { name: 'vx', color: '#7a8cff' },
  { name: 'cmd vy', color: '#ffd24a', dash: [4, 3] }, { name: 'vy', color: '#ffd24a' }]);

// ---------- connection ----------
let ws = null, seq = 0;
// A message for a closed socket is not queued (a command or push from before a reconnect would
// act on a robot the user no longer sees): it is counted in `dropped` and the page says so.
function send(msg) {
  if (!ws || ws.readyState !== 1) {
    app.dropped++;
    showMessage(`not connected: ${msg.type} not sent (${app.dropped} dropped); retrying…`);
    return -1;
  }
  msg.seq = ++seq; ws.send(JSON.stringify(msg)); app.sent++; return msg.seq;
}
function showMessage(text, bad = true) { const m = $('message'); m.textContent = text; m.style.color = bad ? '#f99' : '#9f9'; }

function connect() {
  ws = new WebSocket(`ws://${location.host}/ws`);
  ws.onmessage = ev => {
    const m = JSON.parse(ev.data);
    if (m.type === 'hello') onHello(m);
    else if (m.type === 'state') onState(m);
    else if (m.type === 'error') { app.errors.push(m); showMessage(m.error); }
    else if (m.type === 'saved') { app.saved = m.dir; showMessage('saved ' + m.dir, false); }
  };
  ws.onopen = () => {
    app.connected = true; lastSent = null;  // the command is state: sent again once connected
    document.body.classList.remove('disconnected');
  };
  ws.onclose = () => {
    app.connected = false; document.body.classList.add('disconnected');
    showMessage('disconnected; retrying…' + (app.dropped ? ` (${app.dropped} not sent)` : ''));
    setTimeout(connect, 1000);
  };
}

function onHello(m) {
  app.hello = m;
  $('mode').textContent = m.mode === 'replay' ? 'replay' : `live · ${m.scene.sim}`;
  if (m.mode === 'replay') return startReplay();
  for (const k of ['vx', 'vy', 'wz']) { const s = $('sl-' + k); s.min = -m.limits[k]; s.max = m.limits[k]; s.step = 'any'; s.value = 0; }
  $('sl-push').max = Math.min(20, m.limits.max_impulse); $('sl-pull').max = Math.min(60, m.limits.max_force);
  if (view) view.setScene(m.scene);
}

let rateCount = 0, rateStart = performance.now();
function onState(s) {
  app.state = s; app.frames++; rateCount++;
  const now = performance.now();
  if (now - rateStart >= 1000) { app.rateHz = 1000 * rateCount / (now - rateStart); rateCount = 0; rateStart = now; }
  if (pendingKey && s.loop.cmd_seq >= pendingKey.seq) {
    app.keyLatency = { ms: now - pendingKey.t0, cycles: s.loop.cmd_latency_cycles, seq: pendingKey.seq };
    app.keyServerMs = s.loop.cmd_latency_ms;
    pendingKey = null;
  }
  show(s, s.loop.velocity);
}

// One state (live or replayed) on screen.
function show(s, velocity) {
  if (view) view.update(s);
  plotCp.add(s.t, [s.cp[0], s.zmp[0], s.zmp_ref[0]]);
  plotVel.add(s.t, [s.cmd.vx, velocity[0], s.cmd.vy, velocity[1]]);
  $('st-time').textContent = `${s.t.toFixed(2)} s` + (s.loop ? (s.loop.paused ? ' (paused)' : ` ×${s.loop.speed}`) : '');
  $('st-fallen').innerHTML = s.fallen ? '<span class="bad">FALLEN</span> (reset)' : '<span class="good">standing</span>';
  $('st-qp').textContent = QP[s.qp_status] || s.qp_status;
  $('st-cycle').textContent = `${s.cycle_us.toFixed(0)} µs` + (s.loop ? ` (whole step ${s.loop.step_us_median.toFixed(0)} µs)` : '');
  $('st-recovery').textContent = s.push_recovery ? 'ON' : 'off';
  $('st-cmd').textContent = `${s.cmd.vx.toFixed(2)}, ${s.cmd.vy.toFixed(3)} m/s, ${s.cmd.wz.toFixed(2)} rad/s`;
  $('st-vel').textContent = `${velocity[0].toFixed(3)}, ${velocity[1].toFixed(3)} m/s`;
  if (s.loop) {
    $('st-clients').textContent = `${s.loop.clients}` + (s.loop.driver > 0 ? `, driver #${s.loop.driver}` : '') + (app.hello ? ` (you #${app.hello.client})` : '');
    $('st-stream').textContent = `${app.rateHz.toFixed(0)} Hz` + (app.keyLatency ? `, key → cycle ${app.keyLatency.ms.toFixed(0)} ms` : '');
    $('btn-pause').textContent = s.loop.paused ? 'run' : 'pause';
  }
}

// ---------- velocity inputs: keys, sliders, gamepad ----------
const keys = new Set();
let lastSent = null, lastSendTime = 0, pendingKey = null;
const axis = (plus, minus) => (keys.has(plus) ? 1 : 0) - (keys.has(minus) ? 1 : 0);

function gamepadAxes() {
  const pads = navigator.getGamepads ? Array.from(navigator.getGamepads()).filter(p => p) : [];
  if (!pads.length) return null;
  const a = pads[0].axes, dz = v => (Math.abs(v) < 0.15 ? 0 : v);
  const g = { vx: -dz(a[1] || 0), vy: -dz(a[0] || 0), wz: -dz(a[2] || 0) };
  return g.vx || g.vy || g.wz ? g : null;
}

function currentCommand() {
  const lim = app.hello.limits, cmd = {};
  const k = { vx: axis('w', 's'), vy: axis('a', 'd'), wz: axis('q', 'e') };
  const pad = gamepadAxes();
  for (const n of ['vx', 'vy', 'wz']) {
    let v = parseFloat($('sl-' + n).value);
    if (pad) v = pad[n] * lim[n];
    if (k[n]) v = k[n] * lim[n];
    cmd[n] = Math.max(-lim[n], Math.min(lim[n], v));
  }
  return cmd;
}

function pumpCommand(force = false) {
  if (!app.hello || app.hello.mode !== 'live' || !app.connected) return -1;  // resent on reconnect
  const c = currentCommand(), now = performance.now();
  const changed = !lastSent || c.vx !== lastSent.vx || c.vy !== lastSent.vy || c.wz !== lastSent.wz;
  const moving = c.vx || c.vy || c.wz;
  if (!force && !changed && !(moving && now - lastSendTime > 250)) return -1;  // refresh: keeps the drive
  lastSent = c; lastSendTime = now;
  for (const n of ['vx', 'vy', 'wz']) $('v-' + n).textContent = c[n].toFixed(3);
  return send({ type: 'command', vx: c.vx, vy: c.vy, wz: c.wz });
}

const KEYS = new Set(['w', 'a', 's', 'd', 'q', 'e']);
window.addEventListener('keydown', ev => {
  if (ev.target.tagName === 'INPUT' && ev.target.type !== 'range') return;
  const k = ev.key.toLowerCase();
  if (k === ' ') {
    keys.clear(); for (const n of ['vx', 'vy', 'wz']) $('sl-' + n).value = 0;
    pumpCommand(true); ev.preventDefault(); return;
  }
  if (!KEYS.has(k) || keys.has(k)) return;
  keys.add(k);
  const t0 = performance.now(), s = pumpCommand(true);
  if (s > 0) pendingKey = { seq: s, t0 };
});
window.addEventListener('keyup', ev => { if (keys.delete(ev.key.toLowerCase())) pumpCommand(true); });
window.addEventListener('blur', () => { if (keys.size) { keys.clear(); pumpCommand(true); } });
for (const n of ['vx', 'vy', 'wz']) $('sl-' + n).addEventListener('input', () => pumpCommand(true));
setInterval(() => pumpCommand(false), 50);

// ---------- pushes and pulls ----------
const DIRS = [['↖', -1, 1], ['↑', 0, 1], ['↗', 1, 1], ['←', -1, 0], ['', 0, 0], ['→', 1, 0], ['↙', -1, -1], ['↓', 0, -1], ['↘', 1, -1]];
// Screen-like directions in the robot's frame: ↑ is forward (+x of the robot), ← is its left.
function worldDir(fwd, left) {
  const yaw = app.state ? app.state.yaw : 0, n = Math.hypot(fwd, left) || 1;
  return [(Math.cos(yaw) * fwd - Math.sin(yaw) * left) / n, (Math.sin(yaw) * fwd + Math.cos(yaw) * left) / n];
}
function push(ix, iy) {
  send({ type: 'push', ix, iy });
  if (view && app.state) view.arrow(app.state.com, [ix / 20, iy / 20], 0xff3af0);
}
function pull(fx, fy) {
  send({ type: 'pull', fx, fy, duration: 2.0 });
  if (view && app.state) view.arrow([app.state.com[0], app.state.com[1], app.state.com[2] + 0.15], [fx / 60, fy / 60], 0x3af0ff, 2);
}
function makeButtons(id, onClick) {
  for (const [label, dx, dy] of DIRS) {
    const b = document.createElement('button'); b.textContent = label || '·';
    if (label) b.onclick = () => { const [x, y] = worldDir(dy, -dx); onClick(x, y); };
    $(id).appendChild(b);
  }
}
makeButtons('push-buttons', (x, y) => { const J = parseFloat($('sl-push').value); push(J * x, J * y); });
makeButtons('pull-buttons', (x, y) => { const F = parseFloat($('sl-pull').value); pull(F * x, F * y); });
$('sl-push').oninput = () => { $('v-push').textContent = $('sl-push').value; };
$('sl-pull').oninput = () => { $('v-pull').textContent = $('sl-pull').value; };

// Drag on the robot: the impulse is 20 N·s per metre of drag on the floor, drawn as an arrow.
let drag = null;
if (view) {
  const el = view.renderer.domElement;
  el.addEventListener('pointerdown', ev => {
    if (!app.state || app.hello.mode !== 'live' || !view.onRobot(ev, app.state.com)) return;
    drag = { start: [app.state.com[0], app.state.com[1]] }; view.controls.enabled = false; ev.preventDefault();
  }, true);
  window.addEventListener('pointermove', ev => { if (drag) drag.end = view.floorPoint(ev); });
  window.addEventListener('pointerup', () => {
    if (!drag) return;
    view.controls.enabled = true;
    if (drag.end) {
      const max = app.hello.limits.max_impulse;
      let ix = 20 * (drag.end.x - drag.start[0]), iy = 20 * (drag.end.y - drag.start[1]);
      const n = Math.hypot(ix, iy); if (n > max) { ix *= max / n; iy *= max / n; }
      if (n > 0.2) push(ix, iy);
    }
    drag = null;
  });
}

// ---------- loop controls ----------
$('btn-pause').onclick = () => send({ type: 'pause', paused: !(app.state && app.state.loop.paused) });
$('btn-step').onclick = () => send({ type: 'step' });
$('btn-reset').onclick = () => { send({ type: 'reset' }); if (view) view.clearSteps(); };
$('btn-save').onclick = () => { send({ type: 'save' }); if (view) view.clearSteps(); };
$('speed').onchange = () => send({ type: 'speed', factor: parseFloat($('speed').value) });
$('follow').onchange = () => { if (view) view.follow = $('follow').checked; };

// ---------- replay of a run directory (cpwalk view DIR) ----------
const replay = { rows: [], i: 0, t: 0, playing: true, last: 0 };
async function startReplay() {
  $('live-controls').hidden = true; $('replay-controls').hidden = false;
  const text = await (await fetch('/run/log.csv')).text();
  const lines = text.trim().split('\n'), cols = lines[0].split(',');
  replay.rows = lines.slice(1).map(l => { const v = l.split(',').map(Number), r = {}; cols.forEach((c, i) => { r[c] = v[i]; }); return r; });
  let summary = {}; try { summary = await (await fetch('/run/summary.json')).json(); } catch (e) { /* optional */ }
  const sole = summary.sole_polygon || [];
  if (view) view.setScene({ sim: summary.sim || 'replay', geoms: [], sole, com_height: 0.53 });
  $('mode').textContent = `replay · ${summary.scenario || ''} (${summary.sim || '?'})`;
  $('rp-play').onclick = () => { replay.playing = !replay.playing; $('rp-play').textContent = replay.playing ? 'pause' : 'play'; };
  $('rp-seek').oninput = () => { replay.t = replay.rows.length ? replay.rows[replay.rows.length - 1].t * $('rp-seek').value / 1000 : 0; view && view.clearSteps(); plotCp.clear(); plotVel.clear(); };
  replay.last = performance.now();
}
function replayState(k) {
  const r = replay.rows[k], g = n => (r[n] === undefined ? 0 : r[n]);
  const back = replay.rows[Math.max(0, k - 32)];  // stride average over 2 T_sp = 32 cycles
  const dt = r.t - back.t, c = Math.cos(g('yaw')), s = Math.sin(g('yaw'));
  const dx = dt > 0 ? (r.com_x - back.com_x) / dt : 0, dy = dt > 0 ? (r.com_y - back.com_y) / dt : 0;
  return [{ t: r.t, com: [r.com_x, r.com_y, g('com_z') || 0.53], cp: [r.cp_x, r.cp_y], zmp: [r.zmp_x, r.zmp_y],
    zmp_ref: [r.zmp_ref_x, r.zmp_ref_y], yaw: g('yaw'), lfoot: [r.lfoot_x, r.lfoot_y, r.lfoot_yaw],
    rfoot: [r.rfoot_x, r.rfoot_y, r.rfoot_yaw], landing: [r.next_x, r.next_y, r.next_yaw], plan: [],
    support: g('support'), swing: [g('swing_x'), g('swing_y'), g('swing_z')], fallen: !!g('fallen'),
    qp_status: g('qp_status'), cycle_us: g('cycle_us'), push_recovery: !!g('push_recovery'),
    cmd: { vx: g('cmd_sum_vx') || g('cmd_vx'), vy: g('cmd_sum_vy') || g('cmd_vy'), wz: g('cmd_sum_wz') || g('cmd_wz') }, geoms: [] },
  [c * dx + s * dy, -s * dx + c * dy]];
}
function replayTick(now) {
  if (!replay.rows.length) return;
  if (replay.playing) replay.t += (now - replay.last) / 1000 * parseFloat($('rp-speed').value);
  replay.last = now;
  const end = replay.rows[replay.rows.length - 1].t;
  if (replay.t > end) replay.t = end;
  let k = replay.i; if (replay.rows[k].t > replay.t) k = 0;
  while (k + 1 < replay.rows.length && replay.rows[k + 1].t <= replay.t) k++;
  replay.i = k; $('rp-seek').value = end > 0 ? 1000 * replay.t / end : 0;
  const [s, v] = replayState(k); app.state = s; show(s, v);
}

// ---------- frame loop ----------
function frame(now) {
  if (app.hello && app.hello.mode === 'replay') replayTick(now);
  if (view) view.render();
  plotCp.draw(); plotVel.draw();
  requestAnimationFrame(frame);
}
connect();
requestAnimationFrame(frame);
