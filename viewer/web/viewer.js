// The MBot viewer's page: one WebSocket to mbot_viewer (docs/viewer.md), a canvas of the map and
// everything on it, the side panel (state, plots, camera, channels) and the actions. No library,
// no build step. window.viewer exposes the state for tests.
'use strict';

const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);
const token = params.get('token');

// ---- what the page knows -------------------------------------------------------------------
const S = {
  connected: false, source: '', counts: {}, map: null, poses: {}, scan: null, particles: null,
  path: null, frontiers: null, target: null, mission: null, exploration: null, slam: null,
  forklift: null, detections: null, truePallets: null, planner: null, collision: null,
  command: null, channels: [], acks: [], playback: null, limits: { v: 0.3, w: 1.5 },
  goal: null, latency: [], sentBytes: {},
};
window.viewer = S;

const LAYERS = [
  ['map', 'map', true], ['slam', 'SLAM pose', true], ['truth', 'true pose', true],
  ['odometry', 'odometry', false], ['particles', 'particles', true], ['scan', 'lidar scan', true],
  ['path', 'planned path', true], ['frontiers', 'frontiers', true], ['mission', 'mission plan', true],
  ['pallets', 'pallets known', true], ['truePallets', 'true pallets', true],
  ['detections', 'detections', true], ['zones', 'drop zones', true], ['trail', 'trails', true],
];
const show = {};
for (const [key, label, on] of LAYERS) {
  show[key] = on;
  const l = document.createElement('label');
  l.innerHTML = `<input type="checkbox" ${on ? 'checked' : ''} data-layer="${key}"> ${label}`;
  $('layers').appendChild(l);
}
$('fit').addEventListener('click', () => { view.auto = true; if (S.map) fitView(); });
$('layers').addEventListener('change', (e) => { show[e.target.dataset.layer] = e.target.checked; dirty = true; });

// ---- map image -------------------------------------------------------------------------------
const mapCanvas = document.createElement('canvas');
let mapImage = null;
function b64bytes(s) {
  const bin = atob(s);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) out[i] = bin.charCodeAt(i);
  return out;
}
function onMap(m) {
  if (m.full || !S.map || S.map.width !== m.width || S.map.height !== m.height) {
    S.map = { width: m.width, height: m.height, origin: m.origin, resolution: m.resolution,
              cells: new Int8Array(m.width * m.height), updates: 0, cellsChanged: 0 };
    mapCanvas.width = m.width; mapCanvas.height = m.height;
    mapImage = mapCanvas.getContext('2d').createImageData(m.width, m.height);
  }
  const map = S.map;
  map.updates++;
  for (const [first, data] of m.runs) {
    const bytes = b64bytes(data);
    for (let i = 0; i < bytes.length; ++i) {
      const c = first + i;
      const v = (bytes[i] << 24) >> 24;  // int8 log-odds
      map.cells[c] = v;
      // image rows go down, map rows go up
      const x = c % map.width, y = map.height - 1 - Math.floor(c / map.width);
      const g = v === 0 ? 150 : Math.max(0, Math.min(255, 200 - v * 2));
      const p = (y * map.width + x) * 4;
      mapImage.data[p] = mapImage.data[p + 1] = mapImage.data[p + 2] = v < 0 ? Math.min(255, 230 - v / 4) : g;
      mapImage.data[p + 3] = 255;
    }
    map.cellsChanged += bytes.length;
  }
  mapCanvas.getContext('2d').putImageData(mapImage, 0, 0);
  if (view.auto) fitView();
}

// ---- the view: world (m, y up) to canvas pixels ------------------------------------------------
const canvas = $('map');
const ctx = canvas.getContext('2d');
// auto: the view follows the known part of the map until the user zooms or pans
const view = { cx: 0, cy: 0, scale: 60, auto: true };
let dirty = true;
/// Fits the view to the part of the map that is known (cells not 0), at least 4 m across.
function fitView() {
  const m = S.map;
  let x0 = m.width, x1 = -1, y0 = m.height, y1 = -1;
  for (let i = 0; i < m.cells.length; ++i) {
    if (m.cells[i] === 0) continue;
    const x = i % m.width, y = Math.floor(i / m.width);
    x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
  }
  if (x1 < 0) { x0 = 0; x1 = m.width - 1; y0 = 0; y1 = m.height - 1; }
  const w = Math.max(4, (x1 - x0 + 1) * m.resolution), h = Math.max(4, (y1 - y0 + 1) * m.resolution);
  view.cx = m.origin[0] + (x0 + x1 + 1) / 2 * m.resolution;
  view.cy = m.origin[1] + (y0 + y1 + 1) / 2 * m.resolution;
  view.scale = Math.min(canvas.width / w, canvas.height / h) * 0.9;
  dirty = true;
}
const toScreen = (x, y) => [canvas.width / 2 + (x - view.cx) * view.scale, canvas.height / 2 - (y - view.cy) * view.scale];
const toWorld = (px, py) => [view.cx + (px - canvas.width / 2) / view.scale, view.cy - (py - canvas.height / 2) / view.scale];
/// How many canvas pixels show the map (free or occupied cells, not the background): for tests.
function mapPixels() {
  const d = ctx.getImageData(0, 0, canvas.width, canvas.height).data;
  let n = 0;
  for (let i = 0; i < d.length; i += 4) if (d[i] > 200 || d[i] < 100) n++;
  return n;
}
window.viewerView = { toScreen, toWorld, view, mapPixels };
function resize() {
  const r = canvas.getBoundingClientRect();
  canvas.width = Math.max(100, r.width); canvas.height = Math.max(100, r.height);
  dirty = true;
}
window.addEventListener('resize', resize);
resize();

function drawRobot(p, color, radius) {
  const [x, y] = toScreen(p.x, p.y);
  const r = Math.max(4, radius * view.scale);
  ctx.strokeStyle = color; ctx.lineWidth = 2;
  ctx.beginPath(); ctx.arc(x, y, r, 0, 2 * Math.PI); ctx.stroke();
  ctx.beginPath(); ctx.moveTo(x, y); ctx.lineTo(x + r * Math.cos(p.theta), y - r * Math.sin(p.theta)); ctx.stroke();
}
function polyline(points, color, width, dash) {
  if (!points || points.length < 1) return;
  ctx.strokeStyle = color; ctx.lineWidth = width; ctx.setLineDash(dash || []);
  ctx.beginPath();
  points.forEach((p, i) => { const [x, y] = toScreen(p[0], p[1]); if (i) ctx.lineTo(x, y); else ctx.moveTo(x, y); });
  ctx.stroke(); ctx.setLineDash([]);
}
function dot(x, y, color, r) {
  const [sx, sy] = toScreen(x, y);
  ctx.fillStyle = color; ctx.beginPath(); ctx.arc(sx, sy, r, 0, 2 * Math.PI); ctx.fill();
}
function pallet(p, color, label) {
  const [x, y] = toScreen(p.x, p.y);
  const h = 0.075 * view.scale;
  ctx.save(); ctx.translate(x, y); ctx.rotate(-p.theta);
  ctx.strokeStyle = color; ctx.lineWidth = 2; ctx.strokeRect(-h, -h, 2 * h, 2 * h);
  ctx.beginPath(); ctx.moveTo(h, 0); ctx.lineTo(h * 1.6, 0); ctx.stroke();  // opening face
  ctx.restore();
  ctx.fillStyle = color; ctx.font = '11px sans-serif'; ctx.fillText(label, x + h + 2, y - h);
}
const trails = { SLAM_POSE: [], TRUE_POSE: [] };

function draw() {
  dirty = false;
  ctx.fillStyle = '#777'; ctx.fillRect(0, 0, canvas.width, canvas.height);
  const m = S.map;
  if (m && show.map) {
    const [x0, y1] = toScreen(m.origin[0], m.origin[1] + m.height * m.resolution);
    ctx.imageSmoothingEnabled = false;
    ctx.drawImage(mapCanvas, x0, y1, m.width * m.resolution * view.scale, m.height * m.resolution * view.scale);
  }
  if (show.particles && S.particles) {
    ctx.fillStyle = '#f0f';
    const a = S.particles;
    for (let i = 0; i + 2 < a.length; i += 3) {
      const [x, y] = toScreen(a[i], a[i + 1]);
      ctx.fillRect(x - 1, y - 1, 2, 2);
    }
  }
  const slam = S.poses.SLAM_POSE;
  if (show.scan && S.scan && slam) {
    ctx.fillStyle = '#f33';
    const s = S.scan;
    for (let i = 0; i < s.ranges.length; ++i) {
      if (s.ranges[i] <= 0) continue;
      const a = slam.theta + s.angle_sign * s.thetas[i];
      const [x, y] = toScreen(slam.x + s.ranges[i] * Math.cos(a), slam.y + s.ranges[i] * Math.sin(a));
      ctx.fillRect(x - 1.5, y - 1.5, 3, 3);
    }
  }
  if (show.trail) {
    polyline(trails.TRUE_POSE, '#2c2', 1.5);
    polyline(trails.SLAM_POSE, '#39f', 1.5);
  }
  if (show.frontiers && S.frontiers) {
    for (const f of S.frontiers) dot(f[0], f[1], '#fa0', 4);
    if (S.target) dot(S.target[0], S.target[1], '#f50', 6);
  }
  if (show.path && S.goal) {
    const [gx, gy] = toScreen(S.goal.x, S.goal.y);
    ctx.strokeStyle = '#0ff'; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.moveTo(gx - 7, gy - 7); ctx.lineTo(gx + 7, gy + 7); ctx.moveTo(gx + 7, gy - 7); ctx.lineTo(gx - 7, gy + 7); ctx.stroke();
  }
  if (show.path && S.controllerTarget && Date.now() - S.controllerTarget.seen < 1000) {
    const [tx, ty] = toScreen(S.controllerTarget.x, S.controllerTarget.y);  // the controller's target
    ctx.fillStyle = '#f0f'; ctx.beginPath();
    ctx.moveTo(tx, ty - 6); ctx.lineTo(tx + 6, ty); ctx.lineTo(tx, ty + 6); ctx.lineTo(tx - 6, ty); ctx.closePath(); ctx.fill();
  }
  if (show.path && S.path) {
    polyline(S.path, '#0ff', 2);
    if (S.path.length) dot(S.path[S.path.length - 1][0], S.path[S.path.length - 1][1], '#0ff', 5);
  }
  if (show.mission && S.mission && S.mission.plan.length) polyline(S.mission.plan, '#ff0', 2, [6, 4]);
  if (show.zones && S.mission && S.mission.zones) {
    for (const z of S.mission.zones) {
      const [x0, y0] = toScreen(z.cx - z.width / 2, z.cy + z.height / 2);
      ctx.strokeStyle = '#3f8'; ctx.lineWidth = 2; ctx.setLineDash([5, 4]);
      ctx.strokeRect(x0, y0, z.width * view.scale, z.height * view.scale); ctx.setLineDash([]);
      ctx.fillStyle = '#3f8'; ctx.font = '12px sans-serif'; ctx.fillText(`zone ${z.name}`, x0 + 3, y0 + 13);
    }
  }
  if (show.truePallets && S.truePallets) for (const p of S.truePallets.pallets) pallet(p, '#2c2', `${p.id}${p.on >= 0 ? ' on ' + p.on : ''}`);
  if (show.pallets && S.mission) for (const p of S.mission.pallets) pallet(p, p.delivered ? '#8f8' : '#fc0', `#${p.id}`);
  if (show.detections && S.detections) for (const d of S.detections.detections) if (d.map) dot(d.map[0], d.map[1], '#f0f', 4);
  if (show.odometry && S.poses.ODOMETRY) drawRobot(S.poses.ODOMETRY, '#aaa', 0.1);
  if (show.truth && S.poses.TRUE_POSE) drawRobot(S.poses.TRUE_POSE, '#2c2', 0.1);
  if (show.slam && slam) drawRobot(slam, '#39f', 0.1);
  if (drag && drag.pose) {
    const [x, y] = toScreen(drag.x, drag.y);
    ctx.strokeStyle = '#fff'; ctx.lineWidth = 3;
    ctx.beginPath(); ctx.moveTo(x, y); ctx.lineTo(drag.px, drag.py); ctx.stroke();
  }
}
function frame() { if (dirty) draw(); requestAnimationFrame(frame); }
requestAnimationFrame(frame);

// ---- plots -----------------------------------------------------------------------------------
const plots = { speed: [], error: [], spread: [] };
function addPoint(name, t, v) {
  const p = plots[name];
  p.push([t, v]);
  while (p.length && p[0][0] < t - 60) p.shift();
}
function drawPlot(id, series, label, unit, color) {
  const c = $(id), g = c.getContext('2d');
  g.fillStyle = '#15181b'; g.fillRect(0, 0, c.width, c.height);
  g.fillStyle = '#aaa'; g.font = '11px sans-serif';
  if (!series.length) { g.fillText(label + ': no data', 4, 12); return; }
  const t1 = series[series.length - 1][0], t0 = t1 - 60;
  let hi = 1e-6, lo = 0;
  for (const [, v] of series) { hi = Math.max(hi, v); lo = Math.min(lo, v); }
  g.strokeStyle = color; g.lineWidth = 1.5; g.beginPath();
  series.forEach(([t, v], i) => {
    const x = (t - t0) / 60 * c.width, y = c.height - 4 - (v - lo) / (hi - lo) * (c.height - 18);
    if (i) g.lineTo(x, y); else g.moveTo(x, y);
  });
  g.stroke();
  const last = series[series.length - 1][1];
  g.fillText(`${label}: ${last.toFixed(3)} ${unit} (max ${hi.toFixed(3)})`, 4, 12);
}
setInterval(() => {
  drawPlot('plot-speed', plots.speed, 'speed', 'm/s', '#6cf');
  drawPlot('plot-error', plots.error, 'SLAM pose error', 'm', '#f96');
  drawPlot('plot-spread', plots.spread, 'particle spread', 'm', '#c6f');
}, 500);

// ---- state panel, channels, camera -----------------------------------------------------------
function stateRows() {
  const rows = [];
  const p = S.poses.SLAM_POSE, t = S.poses.TRUE_POSE;
  if (p) rows.push(['SLAM pose', `${p.x.toFixed(3)}, ${p.y.toFixed(3)}, ${(p.theta * 180 / Math.PI).toFixed(1)}&deg;`]);
  if (t) rows.push(['true pose', `${t.x.toFixed(3)}, ${t.y.toFixed(3)}, ${(t.theta * 180 / Math.PI).toFixed(1)}&deg;`]);
  if (p && p.error_m !== undefined) rows.push(['pose error', `${(p.error_m * 1000).toFixed(0)} mm`]);
  if (S.slam) rows.push(['SLAM', `${S.slam.mode}, ${S.slam.scans} scans, spread ${S.slam.spread_m.toFixed(3)} m, fit ${S.slam.fit.toFixed(2)}`]);
  if (S.exploration) rows.push(['exploration', `${S.exploration.state} (${S.exploration.status})`]);
  if (S.explorationMessage) rows.push(['', S.explorationMessage]);
  if (S.mission) {
    const m = S.mission;
    rows.push(['mission', `${m.task}: ${m.state}${m.pick_state ? ' / ' + m.pick_state : ''}${m.paused ? ' <span class="bad">(paused)</span>' : ''}`]);
    if (m.message) rows.push(['', m.message]);
    if (m.failure) rows.push(['failure', `<span class="bad">${m.failure}</span>`]);
    rows.push(['delivered', `${m.delivered}, waypoints ${m.waypoints_reached}`]);
  }
  if (S.planner) rows.push(['planner', S.planner.found ? `path, ${S.planner.waypoints} waypoints, ${S.planner.plan_ms.toFixed(1)} ms` : `<span class="bad">${S.planner.reason}</span>`]);
  if (S.forklift) rows.push(['forks', `${S.forklift.height_mm.toFixed(1)} mm (target ${S.forklift.target_mm.toFixed(0)})${S.forklift.fault ? ' <span class="bad">' + S.forklift.error + '</span>' : ''}, load ${S.forklift.lifted_n.toFixed(2)} N`]);
  if (S.truePallets) rows.push(['fork (truth)', `${S.truePallets.fork_height_mm.toFixed(1)} mm; pushes ${S.truePallets.pushes}, drops ${S.truePallets.drops}`]);
  if (S.collision) rows.push(['collisions', `${S.collision.total}${S.collision.in_contact ? ' <span class="bad">in contact</span>' : ''}`]);
  if (S.command) rows.push(['command', `${S.command.v.toFixed(2)} m/s, ${S.command.w.toFixed(2)} rad/s`]);
  return rows;
}
setInterval(() => {
  $('state').innerHTML = stateRows().map(([k, v]) => `<tr><td>${k}</td><td>${v}</td></tr>`).join('');
  $('channels').tBodies[0].innerHTML = S.channels.map((c) =>
    `<tr class="${c.silent ? 'silent' : ''}" data-channel="${c.name}"><td>${c.name}</td><td>${c.type}</td><td>${c.rate_hz.toFixed(1)}</td><td>${c.age_s.toFixed(1)}</td></tr>`).join('');
}, 250);
let lastImage = null;
function onImage(m) {
  $('camera-box').hidden = false;
  const px = b64bytes(m.gray), img = new ImageData(m.width, m.height);
  for (let i = 0; i < px.length; ++i) { img.data[4 * i] = img.data[4 * i + 1] = img.data[4 * i + 2] = px[i]; img.data[4 * i + 3] = 255; }
  lastImage = { utime: m.utime, img, tagsDrawn: false };
  S.imageFrames = (S.imageFrames || 0) + 1;
  drawCamera();
}
/// The last camera frame and the tags the detector used in it (its PALLET_DETECTIONS carries the
/// image's utime and may come after the frame).
function drawCamera() {
  if (!lastImage) return;
  const c = $('camera');
  if (c.width !== lastImage.img.width) { c.width = lastImage.img.width; c.height = lastImage.img.height; }
  const g = c.getContext('2d');
  g.putImageData(lastImage.img, 0, 0);
  const d = recentDetections.find((r) => r.utime === lastImage.utime);
  if (!d) return;
  g.lineWidth = 2; g.font = 'bold 12px sans-serif';
  for (const t of d.tags) {
    const k = t.corners.map((v) => v / 2);  // the frame is sent halved
    g.strokeStyle = '#0f0'; g.beginPath(); g.moveTo(k[0], k[1]);
    for (let i = 2; i < 8; i += 2) g.lineTo(k[i], k[i + 1]);
    g.closePath(); g.stroke();
    g.fillStyle = '#ff0'; g.fillText(String(t.id), (k[0] + k[4]) / 2 - 6, (k[1] + k[5]) / 2 + 4);
  }
  if (d.tags.length && !lastImage.tagsDrawn) { lastImage.tagsDrawn = true; S.tagFramesDrawn = (S.tagFramesDrawn || 0) + 1; }
}
const recentDetections = [];  // the last second of PALLET_DETECTIONS, to match camera frames

// ---- actions and their confirmation by what comes back on the bus ---------------------------
let ws = null;
const pending = [];  // {li, until, check(type, msg)}
function act(msg, confirm) {
  if (!ws || ws.readyState !== 1) return;
  ws.send(JSON.stringify(msg));
  if (confirm) pending.push({ op: msg.op, until: Date.now() + 8000, check: confirm, li: null });
}
function ackLine(text, cls) {
  const li = document.createElement('li');
  li.textContent = text; if (cls) li.className = cls;
  $('acks').prepend(li);
  while ($('acks').children.length > 30) $('acks').lastChild.remove();
  return li;
}
function onAck(m) {
  S.acks.push(m);
  const li = ackLine(m.text, m.ok ? '' : 'bad');
  const p = pending.find((q) => q.op === m.op && !q.li);
  if (p) { if (m.ok) p.li = li; else pending.splice(pending.indexOf(p), 1); }
}
function confirmations(type, msg) {
  for (let i = pending.length - 1; i >= 0; --i) {
    const p = pending[i];
    if (!p.li) continue;
    const said = p.check(type, msg);
    if (said) { p.li.textContent += ' — ' + said; p.li.className = 'confirmed'; pending.splice(i, 1); S.confirmed = (S.confirmed || 0) + 1; }
    else if (Date.now() > p.until) { p.li.textContent += ' — nothing came back'; p.li.className = 'bad'; pending.splice(i, 1); }
  }
}
function sendGoal(x, y) {
  S.clicked = { x, y };
  act({ op: 'goal', x, y, theta: 0 }, (type, m) => {
    if (type === 'planner') return m.found ? `planner: a path of ${m.waypoints} waypoints` : `planner: ${m.reason}`;
    return null;
  });
}
function sendPose(x, y, theta) {
  act({ op: 'set_pose', x, y, theta }, (type, m) =>
    type === 'pose' && m.channel === 'SLAM_POSE' && Math.hypot(m.x - x, m.y - y) < 0.3 && S.slam && S.slam.mode === 'localization'
      ? `SLAM localizes at (${m.x.toFixed(2)}, ${m.y.toFixed(2)})` : null);
}
$('slam-mode-send').addEventListener('click', () => {
  const mode = $('slam-mode').value;
  act({ op: 'slam_mode', mode }, (type, m) => (type === 'slam_status' && m.mode === mode ? `SLAM in ${mode} mode` : null));
});
for (const b of document.querySelectorAll('[data-forks]')) {
  b.addEventListener('click', () => {
    const before = S.forklift ? S.forklift.target_mm : null;
    act({ op: 'forks', name: b.dataset.forks }, (type, m) =>
      (type === 'forklift' && (before === null || m.target_mm !== before) ? `forks going to ${m.target_mm.toFixed(0)} mm` : null));
  });
}

for (const b of document.querySelectorAll('[data-mission]')) {
  b.addEventListener('click', () => {
    const pause = b.dataset.mission === 'pause';
    act({ op: 'mission', command: b.dataset.mission }, (type, m) =>
      (type === 'mission' && m.paused === pause ? `the mission ${pause ? 'paused' : 'running'}` : null));
  });
}

// keyboard driving: commands at 10 Hz while a key is held (the firmware's watchdog stops the
// robot if they stop coming), one stop when released
const keys = new Set();
const driveKeys = { ArrowUp: [1, 0], KeyW: [1, 0], ArrowDown: [-1, 0], KeyS: [-1, 0], ArrowLeft: [0, 1], KeyA: [0, 1], ArrowRight: [0, -1], KeyD: [0, -1] };
window.addEventListener('keydown', (e) => { if ($('drive').checked && driveKeys[e.code]) { keys.add(e.code); e.preventDefault(); } });
window.addEventListener('keyup', (e) => { if (keys.delete(e.code) && keys.size === 0) act({ op: 'drive', v: 0, w: 0 }); });
setInterval(() => {
  if (!$('drive').checked || keys.size === 0) { $('drive-state').textContent = ''; return; }
  let v = 0, w = 0;
  for (const k of keys) { v += driveKeys[k][0]; w += driveKeys[k][1]; }
  v = Math.sign(v) * S.limits.v; w = Math.sign(w) * S.limits.w;
  ws && ws.readyState === 1 && ws.send(JSON.stringify({ op: 'drive', v, w }));
  $('drive-state').textContent = `${v.toFixed(2)} m/s ${w.toFixed(2)} rad/s`;
}, 100);

// mouse: wheel zoom, right-drag pan, click goal, shift-drag (or the pose tool) set pose
let drag = null;
canvas.addEventListener('contextmenu', (e) => e.preventDefault());
canvas.addEventListener('wheel', (e) => {
  e.preventDefault();
  view.auto = false;
  const [wx, wy] = toWorld(e.offsetX, e.offsetY);
  view.scale *= Math.exp(-e.deltaY * 0.001);
  const [nx, ny] = toWorld(e.offsetX, e.offsetY);
  view.cx += wx - nx; view.cy += wy - ny; dirty = true;
}, { passive: false });
canvas.addEventListener('mousedown', (e) => {
  const [x, y] = toWorld(e.offsetX, e.offsetY);
  const poseTool = document.querySelector('input[name=tool]:checked').value === 'pose';
  drag = { button: e.button, x, y, px: e.offsetX, py: e.offsetY, sx: e.offsetX, sy: e.offsetY, pose: e.button === 0 && (e.shiftKey || poseTool) };
});
canvas.addEventListener('mousemove', (e) => {
  const [x, y] = toWorld(e.offsetX, e.offsetY);
  $('cursor').textContent = `${x.toFixed(2)}, ${y.toFixed(2)} m`;
  if (!drag) return;
  if (drag.button === 2 || drag.button === 1) {
    view.auto = false;
    view.cx -= (e.offsetX - drag.px) / view.scale; view.cy += (e.offsetY - drag.py) / view.scale;
  }
  drag.px = e.offsetX; drag.py = e.offsetY; dirty = true;
});
canvas.addEventListener('mouseup', (e) => {
  if (!drag) return;
  const d = drag; drag = null; dirty = true;
  if (d.button !== 0) return;
  if (d.pose) {
    const [x, y] = toWorld(e.offsetX, e.offsetY);
    const theta = Math.hypot(x - d.x, y - d.y) > 0.02 ? Math.atan2(y - d.y, x - d.x) : (S.poses.SLAM_POSE ? S.poses.SLAM_POSE.theta : 0);
    sendPose(d.x, d.y, theta);
  } else if (Math.hypot(e.offsetX - d.sx, e.offsetY - d.sy) < 5) {
    sendGoal(d.x, d.y);
  }
});

// playback (a log)
$('play').addEventListener('click', () => act({ op: 'playback', action: S.playback && S.playback.playing ? 'pause' : 'play' }));
$('seek').addEventListener('change', (e) => act({ op: 'playback', action: 'seek', t_s: parseFloat(e.target.value) }));
$('speed').addEventListener('change', (e) => act({ op: 'playback', action: 'speed', speed: parseFloat(e.target.value) }));
let seeking = false;
$('seek').addEventListener('input', () => { seeking = true; });
$('seek').addEventListener('change', () => { seeking = false; });
function onPlayback(m) {
  S.playback = m;
  $('playback').hidden = false;
  $('play').innerHTML = m.playing ? '&#10074;&#10074;' : '&#9654;';
  $('seek').max = m.duration_s.toFixed(1);
  if (!seeking) $('seek').value = m.t_s.toFixed(1);
  $('ptime').textContent = `${m.t_s.toFixed(1)} / ${m.duration_s.toFixed(1)} s`;
}

// ---- messages --------------------------------------------------------------------------------
let lastOdom = null;
function onMessage(m) {
  S.counts[m.type] = (S.counts[m.type] || 0) + 1;
  if (m.rx_ms) { S.latency.push(Date.now() - m.rx_ms); if (S.latency.length > 5000) S.latency.shift(); }
  switch (m.type) {
    case 'hello':
      S.source = m.source; S.limits = { v: m.max_drive_v, w: m.max_drive_w };
      $('source').textContent = m.source === 'live' ? 'live bus' : 'log: ' + m.source;
      break;
    case 'reset':
      S.map = null; S.poses = {}; S.particles = null; S.path = null; trails.SLAM_POSE = []; trails.TRUE_POSE = [];
      for (const k in plots) plots[k] = [];
      lastOdom = null;
      break;
    case 'map': onMap(m); break;
    case 'pose': {
      S.poses[m.channel] = m;
      const trail = trails[m.channel];
      if (trail) { trail.push([m.x, m.y]); if (trail.length > 5000) trail.shift(); }
      const t = m.utime * 1e-6;
      if (m.channel === 'ODOMETRY') {
        if (lastOdom && t > lastOdom.t + 0.05) { addPoint('speed', t, Math.hypot(m.x - lastOdom.x, m.y - lastOdom.y) / (t - lastOdom.t)); lastOdom = { t, x: m.x, y: m.y }; }
        if (!lastOdom || t < lastOdom.t) lastOdom = { t, x: m.x, y: m.y };
      }
      if (m.channel === 'SLAM_POSE' && m.error_m !== undefined) addPoint('error', t, m.error_m);
      break;
    }
    case 'scan': S.scan = m; break;
    case 'particles': {
      const b = b64bytes(m.xyt);
      S.particles = new Float32Array(b.buffer, 0, Math.floor(b.length / 4));
      S.particleCount = m.n;
      break;
    }
    case 'path': S.path = m.points; break;
    case 'exploration_info': S.frontiers = m.frontiers; S.target = m.target; S.explorationMessage = m.message; break;
    case 'exploration_status': S.exploration = m; break;
    case 'mission': S.mission = m; break;
    case 'slam_status': S.slam = m; if (S.poses.SLAM_POSE) addPoint('spread', S.poses.SLAM_POSE.utime * 1e-6, m.spread_m); break;
    case 'forklift': S.forklift = m; break;
    case 'detections':
      S.detections = m; recentDetections.push(m); if (recentDetections.length > 30) recentDetections.shift();
      if (lastImage && m.utime === lastImage.utime) drawCamera(); $('detections').textContent = m.detections.map((d) => `pallet ${d.id} at ${d.range_m.toFixed(2)} m${d.reliable ? '' : ' (unreliable)'}`).join('; ') || 'no pallet seen'; break;
    case 'true_pallets': S.truePallets = m; break;
    case 'image': onImage(m); break;
    case 'planner': S.planner = m; break;
    case 'collision': S.collision = m; break;
    case 'command': S.command = m; break;
    case 'channels':
      S.channels = m.list; S.badMessages = m.bad_messages; S.sentBytes = m.sent_bytes;
      S.mapMessages = m.map_messages; S.wholeMapBytes = m.whole_map_bytes;
      break;
    case 'goal': S.goal = m; break;
    case 'target': S.controllerTarget = { ...m, seen: Date.now() }; break;
    case 'ack': onAck(m); break;
    case 'playback': onPlayback(m); break;
    default: break;
  }
  if (m.type === 'ack' && m.op === 'playback' && m.state) onPlayback(m.state);
  confirmations(m.type, m);
  dirty = true;
}

function connect() {
  const url = `${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws${token ? '?token=' + encodeURIComponent(token) : ''}`;
  ws = new WebSocket(url);
  ws.onopen = () => { S.connected = true; $('conn').textContent = 'connected'; $('conn').className = 'ok'; };
  ws.onclose = () => {
    S.connected = false; $('conn').textContent = 'disconnected: reconnecting'; $('conn').className = 'bad';
    setTimeout(connect, 1000);
  };
  ws.onmessage = (e) => { try { onMessage(JSON.parse(e.data)); } catch (err) { S.errors = (S.errors || 0) + 1; console.error(err); } };
}
connect();
