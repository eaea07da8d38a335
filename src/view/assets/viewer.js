'use strict';
// socnav view: the browser side of the episode replay viewer.
// Data comes from the server's /api/* endpoints, or from window.SOCNAV_DATA in an exported file.

const FRAME_CACHE_LIMIT = 400;  // decoded frames kept, all kinds and views together
const PREFETCH_AHEAD = 20;      // steps requested ahead in the direction of play...
const PREFETCH_BEHIND = 5;      // ...and behind it
const MAX_IN_FLIGHT = 4;        // fewer than the browser's 6 connections, so a new step is never stuck behind prefetches
const MAX_TABLE_ROWS = 2000;
const HASH_THROTTLE_MS = 300;
const MAX_TICK_MS = 250;        // a stalled tab resumes playing instead of jumping ahead

const ROBOT_COLOUR = '#1f5fbf';
const GOAL_COLOUR = '#1c8a3a';
const COLLISION_COLOUR = '#d11a2a';
const OBSTACLE_COLOUR = '#966e46';  // (150, 110, 70), the camera's obstacle colour
const LEGEND_BAND_PX = 20;     // the map's legend row, above the drawing
// a scene this many times wider than tall gets the map across the view, its height following
// the scene's shape within these (CSS px), so that a corridor is no strip
const WIDE_SCENE_ASPECT = 2;
const MAP_MIN_HEIGHT_PX = 170;
const MAP_MAX_HEIGHT_SHARE = 0.5;  // of the window's height
const PEDESTRIAN_COLOURS = ['#d9822b', '#2a9d8f', '#c2417a', '#7a5cc2', '#8a9a2b', '#b5651d', '#5d7f99'];

const $ = (sel) => document.querySelector(sel);

// ---------- data sources ----------

async function fetchOrThrow(url) {
  const res = await fetch(url);
  if (!res.ok) {
    const text = (await res.text()).trim();
    throw new Error(`${res.status} ${text || res.statusText}`);
  }
  return res;
}

function httpSource() {
  return {
    episodes: async () => (await fetchOrThrow('api/episodes')).json(),
    episode: async (id) => (await fetchOrThrow(`api/episode?id=${encodeURIComponent(id)}`)).json(),
    frame: async (id, step, kind) =>
      (await fetchOrThrow(`api/frame?id=${encodeURIComponent(id)}&step=${step}&kind=${kind}`)).arrayBuffer(),
  };
}

function base64ToBuffer(b64) {
  const bin = atob(b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
  return bytes.buffer;
}

// An exported page carries everything; the same promise interface keeps the rest of the code unaware of it.
function embeddedSource(data) {
  const has = (obj, key) => obj != null && Object.prototype.hasOwnProperty.call(obj, key);
  return {
    episodes: async () => data.episodes,
    episode: async (id) => {
      if (!has(data.episode_data, id)) throw new Error(`episode ${id} is not in this export`);
      return data.episode_data[id];
    },
    frame: async (id, step, kind) => {
      const list = has(data.frames, id) ? data.frames[id][kind] : null;
      if (!Array.isArray(list) || typeof list[step] !== 'string') {
        throw new Error(`no ${kind} frame for step ${step} of ${id} in this export`);
      }
      return base64ToBuffer(list[step]);
    },
  };
}

// ---------- frame decoding ----------

// The depth colours come with the camera from the server (socnav render's: near warm, far
// cool, no return black): 256 steps from 0 to far_m.
function depthLut(camera) {
  if (!camera.lut) {
    camera.lut = new Uint8Array(256 * 3);
    camera.depth_colours.forEach((c, i) => camera.lut.set(c, i * 3));
  }
  return camera.lut;
}

function depthToImage(buffer, camera) {
  const w = camera.width_px, h = camera.height_px, n = w * h;
  if (buffer.byteLength !== n * 4) throw new Error(`depth frame has ${buffer.byteLength} bytes, expected ${n * 4}`);
  const src = new DataView(buffer);
  const img = new ImageData(w, h);
  const px = img.data;
  const scale = 255 / camera.far_m;
  const lut = depthLut(camera), none = camera.no_return_colour;
  for (let i = 0; i < n; i++) {
    const d = src.getFloat32(i * 4, true);
    // 0 (and anything not a positive number) means no return.
    const rgb = d > 0 ? Math.min(255, Math.round(d * scale)) * 3 : -1;
    px[i * 4] = rgb < 0 ? none[0] : lut[rgb];
    px[i * 4 + 1] = rgb < 0 ? none[1] : lut[rgb + 1];
    px[i * 4 + 2] = rgb < 0 ? none[2] : lut[rgb + 2];
    px[i * 4 + 3] = 255;
  }
  return img;
}

function rgbToImage(buffer, camera) {
  const w = camera.width_px, h = camera.height_px, n = w * h;
  if (buffer.byteLength !== n * 3) throw new Error(`rgb frame has ${buffer.byteLength} bytes, expected ${n * 3}`);
  const src = new Uint8Array(buffer);
  const img = new ImageData(w, h);
  const px = img.data;
  for (let i = 0; i < n; i++) {
    px[i * 4] = src[i * 3];
    px[i * 4 + 1] = src[i * 3 + 1];
    px[i * 4 + 2] = src[i * 3 + 2];
    px[i * 4 + 3] = 255;
  }
  return img;
}

// ---------- frame cache and loader ----------

// Keeps decoded frames (or their error) in a small LRU cache and loads the wanted ones, most wanted first.
class FrameLoader {
  constructor(source, onFrame) {
    this.source = source;
    this.onFrame = onFrame;
    this.cache = new Map();
    this.inFlight = new Set();
    this.queue = [];
  }

  static key(id, step, kind) {
    return `${kind}|${step}|${id}`;
  }

  lookup(id, step, kind) {
    const key = FrameLoader.key(id, step, kind);
    const entry = this.cache.get(key);
    if (entry) {  // re-insert: Map order is the LRU order
      this.cache.delete(key);
      this.cache.set(key, entry);
    }
    return entry;
  }

  // Replaces what is waiting to load: frames no longer near the shown step are never requested.
  want(items) {
    this.queue = items.filter((it) => {
      const key = FrameLoader.key(it.id, it.step, it.kind);
      return !this.cache.has(key) && !this.inFlight.has(key);
    });
    this.pump();
  }

  pump() {
    while (this.inFlight.size < MAX_IN_FLIGHT && this.queue.length > 0) this.load(this.queue.shift());
  }

  async load(item) {
    const key = FrameLoader.key(item.id, item.step, item.kind);
    this.inFlight.add(key);
    let entry;
    try {
      const buffer = await this.source.frame(item.id, item.step, item.kind);
      entry = { image: item.kind === 'depth' ? depthToImage(buffer, item.camera) : rgbToImage(buffer, item.camera) };
    } catch (err) {
      entry = { error: `${item.kind} frame ${item.step}: ${err.message}` };
    }
    this.inFlight.delete(key);
    this.cache.set(key, entry);
    while (this.cache.size > FRAME_CACHE_LIMIT) this.cache.delete(this.cache.keys().next().value);
    this.onFrame(item, entry);
    this.pump();
  }
}

// ---------- formatting helpers ----------

const isNumber = (v) => typeof v === 'number' && Number.isFinite(v);
// Where the simulator keeps a recorded person before they enter and after they leave
// (sim::offstage: x at half of kOffstageM or beyond): nothing to draw there.
const OFFSTAGE_M = 0.5e7;
const onStage = (st) => st && isNumber(st.x) && isNumber(st.y) && st.x < OFFSTAGE_M;
// Rounds tiny negatives to 0 so the readout never shows "-0.00".
const fmt = (v, digits, unit = '') =>
  (isNumber(v) ? (Math.abs(v) < 0.5 * 10 ** -digits ? 0 : v).toFixed(digits) + unit : '—');
const fmtPair = (a) => (Array.isArray(a) && a.length === 2 ? `${fmt(a[0], 2)}, ${fmt(a[1], 2)}` : '—');
const isCollision = (outcome) => typeof outcome === 'string' && (outcome.startsWith('collision') || outcome === 'obstacle_collision');
const clamp = (v, lo, hi) => Math.max(lo, Math.min(hi, v));

function outcomeClass(outcome) {
  if (isCollision(outcome)) return 'o-collision';
  return { reached_goal: 'o-goal', timeout: 'o-timeout', numerical_error: 'o-error' }[outcome] || '';
}

// ---------- top-down map ----------

function worldBounds(ep) {
  const b = { minX: Infinity, minY: Infinity, maxX: -Infinity, maxY: -Infinity };
  const grow = (x, y, r) => {
    if (!isNumber(x) || !isNumber(y)) return;
    b.minX = Math.min(b.minX, x - r); b.maxX = Math.max(b.maxX, x + r);
    b.minY = Math.min(b.minY, y - r); b.maxY = Math.max(b.maxY, y + r);
  };
  for (const [x0, y0, x1, y1] of ep.walls) { grow(x0, y0, 0); grow(x1, y1, 0); }
  for (const o of ep.obstacles || []) {
    for (const [x, y] of obstacleOutline(o)) grow(x, y, 0);
  }
  for (const s of ep.steps) {
    s.states.forEach((st, i) => {
      if (onStage(st)) grow(st.x, st.y, ep.agents[i] ? ep.agents[i].radius_m : 0);
    });
    const robot = s.states[0];
    if (robot) grow(robot.goal_x, robot.goal_y, 0.3);
  }
  if (!Number.isFinite(b.minX)) return { minX: -1, minY: -1, maxX: 1, maxY: 1 };
  const margin = 0.5;
  return { minX: b.minX - margin, minY: b.minY - margin, maxX: b.maxX + margin, maxY: b.maxY + margin };
}

// Members of each group (same non-null group index), as lists of agent indices.
function groupMembers(agents) {
  const groups = new Map();
  agents.forEach((a, i) => {
    if (a.group === null || a.group === undefined) return;
    if (!groups.has(a.group)) groups.set(a.group, []);
    groups.get(a.group).push(i);
  });
  return [...groups.values()].filter((m) => m.length > 1);
}

// A pedestrian wears on the map the colour the camera renders it in (the server says it).
function agentColour(agent, index) {
  if (index === 0) return ROBOT_COLOUR;
  return agent.colour || PEDESTRIAN_COLOURS[(index - 1) % PEDESTRIAN_COLOURS.length];
}

function drawMap(canvas, view, step) {
  const ctx = canvas.getContext('2d');
  const w = canvas.width, h = canvas.height;
  const dpr = window.devicePixelRatio || 1;
  const { episode: ep, bounds: b } = view;
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.fillStyle = '#fbfcfd';
  ctx.fillRect(0, 0, w, h);
  if (w === 0 || h === 0) return;

  const pad = 6 * dpr, top = LEGEND_BAND_PX * dpr;
  const s = Math.min((w - 2 * pad) / (b.maxX - b.minX), (h - 2 * pad - top) / (b.maxY - b.minY));
  const ox = w / 2 - s * (b.minX + b.maxX) / 2;
  const oy = (h + top) / 2 + s * (b.minY + b.maxY) / 2;
  // Draw in world metres with y up; px is one CSS pixel in metres, for line widths.
  ctx.setTransform(s, 0, 0, -s, ox, oy);
  const px = dpr / s;
  const states = ep.steps[step].states;
  const robot = states[0];

  drawGrid(ctx, b, px);
  drawWalls(ctx, ep.walls, px);
  drawObstacles(ctx, ep.obstacles || [], px);
  drawTrails(ctx, ep, step, px);
  drawGroupLinks(ctx, view.groups, states, px);
  if (robot) drawFieldOfView(ctx, robot, view.camera(), px);
  if (robot && isNumber(robot.goal_x) && isNumber(robot.goal_y)) drawGoal(ctx, robot.goal_x, robot.goal_y, px);
  ep.agents.forEach((agent, i) => {
    if (onStage(states[i])) drawAgent(ctx, agent, states[i], agentColour(agent, i), px, i === 0);
  });
  if (robot && view.collisionAt(step)) {
    ctx.strokeStyle = COLLISION_COLOUR;
    ctx.lineWidth = 3 * px;
    ctx.beginPath();
    ctx.arc(robot.x, robot.y, ep.agents[0].radius_m + 6 * px, 0, 2 * Math.PI);
    ctx.stroke();
  }

  ctx.setTransform(1, 0, 0, 1, 0, 0);
  drawScaleBar(ctx, s, dpr, h);
  drawMapLegend(ctx, dpr, w);
}

function drawWalls(ctx, walls, px) {
  ctx.lineCap = 'round';
  ctx.strokeStyle = '#2b313a';
  ctx.lineWidth = 3 * px;
  ctx.beginPath();
  for (const [x0, y0, x1, y1] of walls) { ctx.moveTo(x0, y0); ctx.lineTo(x1, y1); }
  ctx.stroke();
}

// A box's corners, or points around a cylinder, in world metres.
function obstacleOutline(o) {
  if (o.shape === 'box') {
    const c = Math.cos(o.yaw_rad), s = Math.sin(o.yaw_rad);
    return [[1, 1], [-1, 1], [-1, -1], [1, -1]].map(([u, v]) => {
      const lx = u * o.half_x_m, ly = v * o.half_y_m;
      return [o.x + c * lx - s * ly, o.y + s * lx + c * ly];
    });
  }
  return Array.from({ length: 32 }, (_, k) => {
    const a = (2 * Math.PI * k) / 32;
    return [o.x + o.radius_m * Math.cos(a), o.y + o.radius_m * Math.sin(a)];
  });
}

// Static obstacles, filled in the colour the camera renders them in.
function drawObstacles(ctx, obstacles, px) {
  ctx.fillStyle = OBSTACLE_COLOUR;
  ctx.strokeStyle = '#5f4327';
  ctx.lineWidth = 1.5 * px;
  for (const o of obstacles) {
    const outline = obstacleOutline(o);
    ctx.beginPath();
    outline.forEach(([x, y], k) => (k === 0 ? ctx.moveTo(x, y) : ctx.lineTo(x, y)));
    ctx.closePath();
    ctx.fill();
    ctx.stroke();
  }
}

// Where everyone has been up to this step, faded so the present stands out.
function drawTrails(ctx, ep, step, px) {
  ctx.globalAlpha = 0.35;
  ctx.lineWidth = 2 * px;
  ctx.lineJoin = 'round';
  ep.agents.forEach((agent, i) => {
    ctx.strokeStyle = agentColour(agent, i);
    ctx.beginPath();
    let penDown = false;
    for (let k = 0; k <= step; k++) {
      const st = ep.steps[k].states[i];
      if (!onStage(st)) { penDown = false; continue; }
      if (penDown) ctx.lineTo(st.x, st.y); else ctx.moveTo(st.x, st.y);
      penDown = true;
    }
    ctx.stroke();
  });
  ctx.globalAlpha = 1;
}

function drawGroupLinks(ctx, groups, states, px) {
  ctx.strokeStyle = '#6b7480';
  ctx.lineWidth = 1 * px;
  ctx.setLineDash([4 * px, 3 * px]);
  ctx.beginPath();
  for (const members of groups) {
    for (let a = 0; a < members.length; a++) {
      for (let c = a + 1; c < members.length; c++) {
        ctx.moveTo(states[members[a]].x, states[members[a]].y);
        ctx.lineTo(states[members[c]].x, states[members[c]].y);
      }
    }
  }
  ctx.stroke();
  ctx.setLineDash([]);
}

// The camera's wedge: what the depth frame can see.
function drawFieldOfView(ctx, robot, cam, px) {
  const half = (cam.hfov_deg * Math.PI) / 360;
  ctx.fillStyle = 'rgba(31, 95, 191, 0.12)';
  ctx.strokeStyle = 'rgba(31, 95, 191, 0.5)';
  ctx.lineWidth = 1 * px;
  ctx.beginPath();
  ctx.moveTo(robot.x, robot.y);
  ctx.arc(robot.x, robot.y, cam.far_m, robot.heading - half, robot.heading + half);
  ctx.closePath();
  ctx.fill();
  ctx.stroke();
}

function drawGrid(ctx, b, px) {
  ctx.strokeStyle = '#e6e9ee';
  ctx.lineWidth = 1 * px;
  ctx.beginPath();
  for (let x = Math.ceil(b.minX); x <= b.maxX; x++) { ctx.moveTo(x, b.minY); ctx.lineTo(x, b.maxY); }
  for (let y = Math.ceil(b.minY); y <= b.maxY; y++) { ctx.moveTo(b.minX, y); ctx.lineTo(b.maxX, y); }
  ctx.stroke();
}

function drawGoal(ctx, x, y, px) {
  const r = 7 * px;
  ctx.strokeStyle = GOAL_COLOUR;
  ctx.lineWidth = 2 * px;
  ctx.beginPath();
  ctx.arc(x, y, r, 0, 2 * Math.PI);
  ctx.moveTo(x - r * 1.5, y); ctx.lineTo(x + r * 1.5, y);
  ctx.moveTo(x, y - r * 1.5); ctx.lineTo(x, y + r * 1.5);
  ctx.stroke();
}

function drawAgent(ctx, agent, st, colour, px, isRobot) {
  const r = agent.radius_m;
  ctx.fillStyle = colour;
  ctx.globalAlpha = isRobot ? 0.9 : 0.75;
  ctx.beginPath();
  ctx.arc(st.x, st.y, r, 0, 2 * Math.PI);
  ctx.fill();
  ctx.globalAlpha = 1;
  ctx.strokeStyle = '#1d2430';
  ctx.lineWidth = 1 * px;
  ctx.stroke();
  // Heading tick, reaching past the body so it reads at a glance.
  const len = r + (isRobot ? 10 : 6) * px;
  ctx.lineWidth = (isRobot ? 3 : 2) * px;
  ctx.beginPath();
  ctx.moveTo(st.x, st.y);
  ctx.lineTo(st.x + len * Math.cos(st.heading), st.y + len * Math.sin(st.heading));
  ctx.stroke();
}

// What the map's marks are, in a row along its top edge (in CSS pixels times dpr).
function drawMapLegend(ctx, dpr, w) {
  const items = [
    ['robot', (x, y) => { ctx.fillStyle = ROBOT_COLOUR; ctx.beginPath(); ctx.arc(x, y, 4 * dpr, 0, 2 * Math.PI); ctx.fill(); }],
    ['person', (x, y) => { ctx.fillStyle = PEDESTRIAN_COLOURS[0]; ctx.beginPath(); ctx.arc(x, y, 4 * dpr, 0, 2 * Math.PI); ctx.fill(); }],
    ['goal', (x, y) => {
      ctx.strokeStyle = GOAL_COLOUR; ctx.lineWidth = 1.5 * dpr; ctx.beginPath(); ctx.arc(x, y, 3.5 * dpr, 0, 2 * Math.PI);
      ctx.moveTo(x - 5 * dpr, y); ctx.lineTo(x + 5 * dpr, y); ctx.moveTo(x, y - 5 * dpr); ctx.lineTo(x, y + 5 * dpr); ctx.stroke();
    }],
    ['camera', (x, y) => {
      ctx.fillStyle = 'rgba(31, 95, 191, 0.25)'; ctx.beginPath(); ctx.moveTo(x - 5 * dpr, y);
      ctx.arc(x - 5 * dpr, y, 10 * dpr, -0.6, 0.6); ctx.closePath(); ctx.fill();
    }],
    ['obstacle', (x, y) => { ctx.fillStyle = OBSTACLE_COLOUR; ctx.fillRect(x - 4 * dpr, y - 4 * dpr, 8 * dpr, 8 * dpr); }],
    ['collision', (x, y) => {
      ctx.strokeStyle = COLLISION_COLOUR; ctx.lineWidth = 2 * dpr; ctx.beginPath(); ctx.arc(x, y, 4 * dpr, 0, 2 * Math.PI); ctx.stroke();
    }],
  ];
  ctx.font = `${11 * dpr}px system-ui, sans-serif`;
  ctx.textBaseline = 'middle';
  const gap = 10 * dpr, mark = 12 * dpr, y = 10 * dpr;
  let x = w - 6 * dpr;
  for (const [label] of items) x -= mark + ctx.measureText(label).width + gap;
  for (const [label, draw] of items) {
    draw(x + mark / 2, y);
    ctx.fillStyle = '#5b6472';
    ctx.fillText(label, x + mark + 2 * dpr, y);
    x += mark + ctx.measureText(label).width + gap;
  }
  ctx.textBaseline = 'alphabetic';
}

function drawScaleBar(ctx, s, dpr, h) {
  const metres = s / dpr >= 40 ? 1 : s / dpr >= 8 ? 5 : 10;
  const x = 10 * dpr, y = h - 10 * dpr;
  ctx.strokeStyle = '#1d2430';
  ctx.fillStyle = '#1d2430';
  ctx.lineWidth = 2 * dpr;
  ctx.beginPath();
  ctx.moveTo(x, y - 4 * dpr); ctx.lineTo(x, y); ctx.lineTo(x + metres * s, y); ctx.lineTo(x + metres * s, y - 4 * dpr);
  ctx.stroke();
  ctx.font = `${11 * dpr}px system-ui, sans-serif`;
  ctx.fillText(`${metres} m`, x + 4 * dpr, y - 5 * dpr);
}

// ---------- one episode's map, cameras and readout ----------

// [name, tooltip]; the collision badge shares the step's row so the readout's height never changes.
const READOUT_FIELDS = [
  ['step', 'step k / last'],
  ['t', 'time (s)'],
  ['speed', "robot's speed (m/s)"],
  ['action', "policy's action: forward, left (fractions of top speed)"],
  ['expert', "expert's action in the same state: forward, left"],
  ['nearest', 'distance to the nearest person (m)'],
];

class EpisodeView {
  constructor(root, loader, onStatus) {
    this.root = root;
    this.loader = loader;
    this.onStatus = onStatus;
    this.head = root.querySelector('.view-head');
    this.mapCanvas = root.querySelector('.map-box canvas');
    [this.depthCanvas, this.rgbCanvas] = root.querySelectorAll('canvas.cam');
    this.episode = null;
    this.step = 0;
    this.frameErrors = { depth: null, rgb: null };
    this.buildReadout(root.querySelector('.readout'));
    new ResizeObserver(() => this.resizeMap()).observe(root.querySelector('.map-box'));
  }

  buildReadout(dl) {
    this.fields = {};
    for (const [name, title] of READOUT_FIELDS) {
      const dt = document.createElement('dt');
      dt.textContent = name;
      dt.title = title;
      const dd = document.createElement('dd');
      dd.className = 'mono';
      dl.append(dt, dd);
      this.fields[name] = dd;
    }
    this.stepText = document.createElement('span');
    this.collisionBadge = document.createElement('span');
    this.collisionBadge.className = 'collision-badge';
    this.collisionBadge.textContent = 'collision';
    this.collisionBadge.title = 'the episode ended in a collision at this step';
    this.collisionBadge.hidden = true;
    this.fields.step.append(this.stepText, this.collisionBadge);
  }

  setEpisode(ep, row, indexCamera) {
    this.episode = ep;
    this.indexCamera = indexCamera;
    this.bounds = worldBounds(ep);
    this.groups = groupMembers(ep.agents);
    this.collided = isCollision(ep.outcome && ep.outcome.result);
    this.step = 0;
    this.frameErrors = { depth: null, rgb: null };
    const cam = this.camera();
    for (const c of [this.depthCanvas, this.rgbCanvas]) {
      c.width = cam.width_px;
      c.height = cam.height_px;
      delete c.dataset.frame;
    }
    paintDepthLegend(this.root.querySelector('.legend'), cam);
    const result = (ep.outcome && ep.outcome.result) || (row && row.outcome) || '?';
    this.head.replaceChildren();
    const name = document.createElement('strong');
    name.textContent = ep.policy;
    const outcome = document.createElement('span');
    outcome.className = `outcome ${outcomeClass(result)}`;
    outcome.textContent = result;
    const extra = document.createElement('span');
    extra.className = 'muted';
    const o = ep.outcome || {};
    extra.textContent = ` min-dist ${fmt(o.min_dist_m, 2, ' m')}, travel ${fmt(o.travel_time_s, 2, ' s')}, ${ep.steps.length - 1} steps`;
    this.head.append(name, ' ', outcome, extra);
    this.root.hidden = false;
    this.root.dataset.episode = ep.id;
    this.resizeMap();
  }

  clear() {
    this.episode = null;
    this.frameErrors = { depth: null, rgb: null };
    this.root.hidden = true;
    delete this.root.dataset.episode;
  }

  camera() {
    return this.episode.camera || this.indexCamera;
  }

  lastStep() {
    return this.episode.steps.length - 1;
  }

  collisionAt(step) {
    return this.collided && step === this.lastStep();
  }

  resizeMap() {
    const box = this.mapCanvas.parentElement;
    const dpr = window.devicePixelRatio || 1;
    if (this.bounds) {
      const b = this.bounds;
      const wide = (b.maxX - b.minX) > WIDE_SCENE_ASPECT * (b.maxY - b.minY);
      this.root.classList.toggle('wide-map', wide);
      // a wide scene's map: as wide as the view, as tall as its shape asks (the observer calls again after)
      const want = (box.clientWidth - 12) * (b.maxY - b.minY) / (b.maxX - b.minX) + 12 + LEGEND_BAND_PX;
      const height = wide ? `${Math.round(clamp(want, MAP_MIN_HEIGHT_PX, window.innerHeight * MAP_MAX_HEIGHT_SHARE))}px` : '';
      if (box.style.height !== height) box.style.height = height;
    }
    const w = Math.round(box.clientWidth * dpr), h = Math.round(box.clientHeight * dpr);
    if (w !== this.mapCanvas.width || h !== this.mapCanvas.height) {
      this.mapCanvas.width = w;
      this.mapCanvas.height = h;
    }
    if (this.episode) drawMap(this.mapCanvas, this, this.step);
  }

  // Shows the given player step; past its own end the episode holds its last frame.
  show(playerStep) {
    const ep = this.episode;
    this.step = clamp(playerStep, 0, this.lastStep());
    drawMap(this.mapCanvas, this, this.step);
    const s = ep.steps[this.step];
    const ended = playerStep > this.lastStep() ? ' (ended)' : '';
    this.stepText.textContent = `${this.step} / ${this.lastStep()}${ended}`;
    this.fields.t.textContent = fmt(s.t_s, 2, ' s');
    this.fields.action.textContent = fmtPair(s.action);
    this.fields.expert.textContent = fmtPair(s.expert_action);
    this.fields.nearest.textContent = fmt(s.nearest_m, 2, ' m');
    this.fields.speed.textContent = fmt(s.speed_mps, 2, ' m/s');
    const collision = this.collisionAt(this.step);
    this.collisionBadge.hidden = !collision;
    this.root.classList.toggle('collision-step', collision);
    // Cached frames draw now; the others keep the previous picture until they arrive.
    for (const kind of ['depth', 'rgb']) {
      const entry = this.loader.lookup(ep.id, this.step, kind);
      if (entry) this.paintFrame(kind, entry);
    }
  }

  paintFrame(kind, entry) {
    const canvas = kind === 'depth' ? this.depthCanvas : this.rgbCanvas;
    const ctx = canvas.getContext('2d');
    if (entry.image) {
      ctx.putImageData(entry.image, 0, 0);
      canvas.dataset.frame = String(this.step);
    } else {
      ctx.fillStyle = '#9aa3ad';
      ctx.fillRect(0, 0, canvas.width, canvas.height);
      delete canvas.dataset.frame;
    }
    const error = entry.error || null;
    if (error !== this.frameErrors[kind]) {
      this.frameErrors[kind] = error;
      this.onStatus();
    }
  }

  // A frame arrived: draw it only if this view still shows that step (late answers are dropped).
  frameArrived(item, entry) {
    if (this.episode && item.id === this.episode.id && item.step === this.step) this.paintFrame(item.kind, entry);
  }
}

// ---------- application state ----------

const app = {
  source: window.SOCNAV_DATA ? embeddedSource(window.SOCNAV_DATA) : httpSource(),
  exported: Boolean(window.SOCNAV_DATA),
  loader: null,
  index: null,        // the /api/episodes object
  byId: new Map(),
  sort: { key: null, dir: 1 },
  views: [],
  row: null,          // index row of the open episode
  compare: '',        // policy compared against, '' for none
  step: 0,
  maxStep: 0,
  direction: 1,
  playing: false,
  lastTick: 0,
  elapsed: 0,
  message: { text: '', error: false },
  openToken: 0,
  compareToken: 0,
  hashTimer: null,
};

function setMessage(text, error = false) {
  app.message = { text, error };
  renderStatus();
}

// Last resort for the async entry points: malformed data shows up in the status line, not as an uncaught error.
function reportError(err) {
  setMessage(`error: ${err && err.message ? err.message : err}`, true);
}

// One status line: the last general message plus any frame error of the shown step.
function renderStatus() {
  const parts = [];
  let error = app.message.error;
  if (app.message.text) parts.push(app.message.text);
  for (const v of app.views) {
    if (!v.episode) continue;
    for (const e of Object.values(v.frameErrors)) {
      if (e) { parts.push(app.views.length > 1 && app.compare ? `${v.episode.policy}: ${e}` : e); error = true; }
    }
  }
  const el = $('#status');
  el.textContent = parts.join(' · ');
  el.classList.toggle('error', error);
}

// ---------- episode table ----------

function fillSelect(select, values) {
  for (const v of values) {
    const opt = document.createElement('option');
    opt.value = v;
    opt.textContent = v;
    select.append(opt);
  }
}

function uniqueValues(episodes, key) {
  return [...new Set(episodes.map((e) => e[key]))];
}

function filteredEpisodes() {
  const scenario = $('#f-scenario').value, policy = $('#f-policy').value;
  const outcome = $('#f-outcome').value, set = $('#f-set').value;
  const rows = app.index.episodes.filter((e) =>
    (!scenario || e.scenario === scenario) &&
    (!policy || e.policy === policy) &&
    (!set || e.set === set) &&
    (!outcome || (outcome === 'collision' ? isCollision(e.outcome) : e.outcome === outcome)));
  const { key, dir } = app.sort;
  if (key) {
    // Missing values (no travel time) always sort last.
    rows.sort((a, b) => {
      const x = a[key], y = b[key];
      if (!isNumber(x) || !isNumber(y)) return (isNumber(x) ? 0 : 1) - (isNumber(y) ? 0 : 1);
      return dir * (x - y);
    });
  }
  return rows;
}

function buildRow(e) {
  const tr = document.createElement('tr');
  tr.dataset.id = e.id;
  if (app.row && app.row.id === e.id) tr.className = 'selected';
  const cells = [
    [e.policy], [e.scenario], [e.seed, 'seed'], [e.set],
    [e.outcome, `outcome ${outcomeClass(e.outcome)}`],
    [String(e.collisions), 'num'], [fmt(e.min_dist_m, 2), 'num'], [fmt(e.travel_time_s, 2), 'num'],
  ];
  for (const [text, cls] of cells) {
    const td = document.createElement('td');
    td.textContent = text;
    if (cls) td.className = cls;
    tr.append(td);
  }
  return tr;
}

function renderTable() {
  const rows = filteredEpisodes();
  const frag = document.createDocumentFragment();
  const shown = rows.slice(0, MAX_TABLE_ROWS);
  for (const e of shown) frag.append(buildRow(e));
  $('#episodes tbody').replaceChildren(frag);
  $('#count').textContent = `${rows.length} of ${app.index.episodes.length} episodes`;
  const note = $('#cap-note');
  note.hidden = shown.length === rows.length;
  note.textContent = `The table shows the first ${MAX_TABLE_ROWS}: narrow the filters to see the rest.`;
  for (const th of document.querySelectorAll('#episodes th.sortable')) {
    const active = th.dataset.sort === app.sort.key;
    th.setAttribute('aria-sort', active ? (app.sort.dir > 0 ? 'ascending' : 'descending') : 'none');
  }
}

function toggleSort(key) {
  app.sort = { key, dir: app.sort.key === key ? -app.sort.dir : 1 };
  renderTable();
}

function highlightRow() {
  for (const tr of document.querySelectorAll('#episodes tr.selected')) tr.classList.remove('selected');
  if (!app.row) return;
  const tr = document.querySelector(`#episodes tr[data-id="${CSS.escape(app.row.id)}"]`);
  if (tr) {
    tr.classList.add('selected');
    tr.scrollIntoView({ block: 'nearest' });
  }
}

// ---------- opening episodes ----------

function compareCandidates(row) {
  if (!row) return [];
  return app.index.episodes.filter((e) =>
    e.scenario === row.scenario && e.seed === row.seed && e.set === row.set && e.policy !== row.policy);
}

// Each option names the policy and how its episode ended, to pick an interesting contrast at a glance.
function fillCompareSelect() {
  const select = $('#compare');
  const candidates = compareCandidates(app.row);
  const options = [new Option('none', '')];
  for (const e of candidates) options.push(new Option(`${e.policy} (${e.outcome})`, e.policy));
  select.replaceChildren(...options);
  select.value = app.compare;
  select.disabled = candidates.length === 0;
}

async function openEpisode(id, { compare = app.compare, step = 0 } = {}) {
  const token = ++app.openToken;
  pause();
  setMessage(`loading ${id}…`);
  let ep;
  try {
    ep = await app.source.episode(id);
  } catch (err) {
    if (token === app.openToken) setMessage(`could not load episode ${id}: ${err.message}`, true);
    return;
  }
  if (token !== app.openToken) return;  // a later click won
  app.row = app.byId.get(id) || { id, policy: ep.policy, scenario: ep.scenario, seed: ep.seed, set: ep.set };
  setControlsEnabled(true);
  $('#app').classList.remove('idle');
  app.views[0].setEpisode(ep, app.row, app.index.camera);
  $('#placeholder').hidden = true;
  $('#title').textContent = `${ep.scenario} · seed ${ep.seed} · ${ep.set}`;
  $('#title').title = id;
  highlightRow();
  const candidate = compareCandidates(app.row).find((e) => e.policy === compare);
  app.compare = candidate ? candidate.policy : '';
  fillCompareSelect();
  setMessage('');
  await showCompare(app.compare);
  if (token !== app.openToken) return;
  resetStepRange();
  setStep(step, { force: true });
  writeHash();
}

async function showCompare(policy) {
  const token = ++app.compareToken;
  const view = app.views[1];
  const candidate = compareCandidates(app.row).find((e) => e.policy === policy);
  app.compare = candidate ? policy : '';
  $('#compare').value = app.compare;
  if (!candidate) {
    view.clear();
    renderStatus();
    return;
  }
  let ep;
  try {
    ep = await app.source.episode(candidate.id);
  } catch (err) {
    if (token !== app.compareToken) return;
    setMessage(`could not load episode ${candidate.id}: ${err.message}`, true);
    return showCompare('');
  }
  if (token !== app.compareToken) return;
  view.setEpisode(ep, candidate, app.index.camera);
}

async function changeCompare(policy, step = app.step) {
  await showCompare(policy);
  resetStepRange();
  setStep(step, { force: true });
  writeHash();
}

function activeViews() {
  return app.views.filter((v) => v.episode);
}

function resetStepRange() {
  app.maxStep = Math.max(0, ...activeViews().map((v) => v.lastStep()));
  $('#slider').max = String(app.maxStep);
}

// ---------- stepping and playback ----------

function setStep(k, { force = false, fromSlider = false } = {}) {
  if (!app.views[0].episode) return;
  k = clamp(Math.round(k), 0, app.maxStep);
  if (k === app.step && !force) return;
  if (k !== app.step) app.direction = k > app.step ? 1 : -1;
  app.step = k;
  if (!fromSlider) $('#slider').value = String(k);
  $('#step-label').textContent = `${k} / ${app.maxStep}`;
  for (const v of activeViews()) v.show(k);
  renderStatus();
  requestFrames();
  scheduleHash();
}

// Asks for the shown frames first, then the ones ahead in the direction of play, then a few behind.
function requestFrames() {
  const offsets = [];
  for (let d = 1; d <= PREFETCH_AHEAD; d++) offsets.push(app.direction * d);
  for (let d = 1; d <= PREFETCH_BEHIND; d++) offsets.push(-app.direction * d);
  const perView = activeViews().map((v) => {
    const steps = [v.step];
    for (const off of offsets) {
      const k = app.step + off;
      if (k >= 0 && k <= v.lastStep() && k !== v.step) steps.push(k);
    }
    return { v, steps };
  });
  const items = [];
  const longest = Math.max(0, ...perView.map((p) => p.steps.length));
  for (let r = 0; r < longest; r++) {
    for (const { v, steps } of perView) {
      if (r >= steps.length) continue;
      for (const kind of ['depth', 'rgb']) items.push({ id: v.episode.id, step: steps[r], kind, camera: v.camera() });
    }
  }
  app.loader.want(items);
}

function onFrame(item, entry) {
  for (const v of app.views) v.frameArrived(item, entry);
}

function play() {
  if (app.playing || !app.views[0].episode) return;
  if (app.step >= app.maxStep) setStep(0);
  app.playing = true;
  app.direction = 1;
  app.elapsed = 0;
  app.lastTick = performance.now();
  $('#play').textContent = '❚❚ pause';
  requestAnimationFrame(tick);
}

function pause() {
  if (!app.playing) return;
  app.playing = false;
  $('#play').textContent = '▶ play';
  writeHash();
}

function togglePlay() {
  if (app.playing) pause(); else play();
}

// Real time at 1x: one step per dt_s of the primary episode.
function tick(now) {
  if (!app.playing) return;
  app.elapsed += Math.min(now - app.lastTick, MAX_TICK_MS);
  app.lastTick = now;
  const dt = app.views[0].episode.dt_s || 0.1;
  const stepMs = (1000 * dt) / Number($('#speed').value);
  if (app.elapsed >= stepMs) {
    const n = Math.floor(app.elapsed / stepMs);
    app.elapsed -= n * stepMs;
    setStep(app.step + n);
    if (app.step >= app.maxStep) { pause(); return; }
  }
  requestAnimationFrame(tick);
}

// Manual stepping stops playback: the user wants to look at a particular step.
function stepBy(n) {
  pause();
  setStep(app.step + n);
}

function changeSpeed(delta) {
  const select = $('#speed');
  select.selectedIndex = clamp(select.selectedIndex + delta, 0, select.options.length - 1);
}

function onKeyDown(e) {
  if (e.ctrlKey || e.metaKey || e.altKey) return;
  // Selects and text fields keep their own keys; the slider's arrows are handled here instead.
  if (e.target.closest && e.target.closest('select, textarea, input:not([type=range])')) return;
  if (!app.views[0].episode) return;
  const big = e.shiftKey ? 10 : 1;
  switch (e.key) {
    case ' ': togglePlay(); break;
    case 'ArrowLeft': stepBy(-big); break;
    case 'ArrowRight': stepBy(big); break;
    case 'Home': pause(); setStep(0); break;
    case 'End': pause(); setStep(app.maxStep); break;
    case '[': changeSpeed(-1); break;
    case ']': changeSpeed(1); break;
    default: return;
  }
  e.preventDefault();
}

// A focused button would otherwise "click" on Space's keyup, toggling twice.
function onKeyUp(e) {
  if (e.key === ' ' && e.target.tagName === 'BUTTON') e.preventDefault();
}

// ---------- deep links ----------

// The report links a results row or a Fig. 8 panel here as #scenario=...&policy=...&set=...
const FILTER_KEYS = ['scenario', 'policy', 'outcome', 'set'];

function readHash() {
  const p = new URLSearchParams(location.hash.slice(1));
  const step = parseInt(p.get('step'), 10);
  const filters = {};
  for (const key of FILTER_KEYS) if (p.has(key)) filters[key] = p.get(key);
  return { episode: p.get('episode'), compare: p.get('compare') || '', step: Number.isFinite(step) ? step : 0, filters };
}

// Sets the table's filters the address names (a value the table does not offer is left alone).
function applyFilters(filters) {
  let changed = false;
  for (const [key, value] of Object.entries(filters)) {
    const select = $(`#f-${key}`);
    if ([...select.options].some((o) => o.value === value) && select.value !== value) {
      select.value = value;
      changed = true;
    }
  }
  return changed;
}

function writeHash() {
  clearTimeout(app.hashTimer);
  app.hashTimer = null;
  if (!app.row) return;
  const enc = (s) => encodeURIComponent(s).replace(/%2F/g, '/');  // keep ids readable
  let hash = `#episode=${enc(app.row.id)}`;
  if (app.compare) hash += `&compare=${enc(app.compare)}`;
  hash += `&step=${app.step}`;
  if (hash !== location.hash) history.replaceState(null, '', hash);
}

function scheduleHash() {
  if (app.hashTimer === null) app.hashTimer = setTimeout(writeHash, HASH_THROTTLE_MS);
}

// The user edited the address: go where it points.
function onHashChange() {
  const want = readHash();
  if (applyFilters(want.filters)) renderTable();
  if (!want.episode) return;
  if (!app.row || want.episode !== app.row.id) {
    openEpisode(want.episode, { compare: want.compare, step: want.step }).catch(reportError);
  } else if (want.compare !== app.compare) {
    changeCompare(want.compare, want.step).catch(reportError);
  } else {
    setStep(want.step);
  }
}

// ---------- start-up ----------

// The depth legend of one view: its camera's colours from near to far, and no return.
function paintDepthLegend(legend, camera) {
  const stops = [];
  for (let i = 0; i <= 255; i += 51) stops.push(`rgb(${camera.depth_colours[i].join(',')}) ${(i / 255) * 100}%`);
  legend.querySelector('.ramp').style.background = `linear-gradient(to right, ${stops.join(', ')})`;
  legend.querySelector('.swatch').style.background = `rgb(${camera.no_return_colour.join(',')})`;
  legend.querySelector('.range').textContent = `0 – ${camera.far_m} m`;
}

function setControlsEnabled(enabled) {
  for (const el of document.querySelectorAll('#controls button, #controls input, #controls select')) el.disabled = !enabled;
}

function bindControls() {
  for (const id of ['#f-scenario', '#f-policy', '#f-outcome', '#f-set']) $(id).addEventListener('change', renderTable);
  for (const th of document.querySelectorAll('#episodes th.sortable')) {
    th.addEventListener('click', () => toggleSort(th.dataset.sort));
    th.addEventListener('keydown', (e) => { if (e.key === 'Enter') toggleSort(th.dataset.sort); });
  }
  $('#episodes tbody').addEventListener('click', (e) => {
    const tr = e.target.closest('tr[data-id]');
    if (tr) openEpisode(tr.dataset.id, { step: 0 }).catch(reportError);
  });
  // Once chosen, these selects let go of the focus so the arrow keys step the player again.
  $('#compare').addEventListener('change', (e) => { e.target.blur(); changeCompare(e.target.value).catch(reportError); });
  $('#speed').addEventListener('change', (e) => e.target.blur());
  $('#slider').addEventListener('input', (e) => { pause(); setStep(Number(e.target.value), { fromSlider: true }); });
  $('#play').addEventListener('click', togglePlay);
  $('#back').addEventListener('click', () => stepBy(-1));
  $('#forward').addEventListener('click', () => stepBy(1));
  $('#first').addEventListener('click', () => { pause(); setStep(0); });
  $('#last').addEventListener('click', () => { pause(); setStep(app.maxStep); });
  document.addEventListener('keydown', onKeyDown);
  document.addEventListener('keyup', onKeyUp);
  window.addEventListener('hashchange', onHashChange);
}

async function start() {
  app.loader = new FrameLoader(app.source, onFrame);
  app.views = [$('#view1'), $('#view2')].map((root) => new EpisodeView(root, app.loader, renderStatus));
  bindControls();
  setControlsEnabled(false);
  try {
    app.index = await app.source.episodes();
  } catch (err) {
    $('#count').textContent = 'no episodes';
    setMessage(`could not load the episode list: ${err.message}`, true);
    return;
  }
  for (const e of app.index.episodes) app.byId.set(e.id, e);
  $('#run').textContent = [app.index.run, app.exported ? 'offline export' : ''].filter(Boolean).join(' · ');
  fillSelect($('#f-scenario'), app.index.scenarios || uniqueValues(app.index.episodes, 'scenario'));
  fillSelect($('#f-policy'), app.index.policies || uniqueValues(app.index.episodes, 'policy'));
  // "collision" matches every collision_* outcome and obstacle_collision; the specific kinds present are offered after the fixed list.
  const fixed = [...$('#f-outcome').options].map((o) => o.value);
  fillSelect($('#f-outcome'), uniqueValues(app.index.episodes, 'outcome').filter((o) => !fixed.includes(o)));
  const want = readHash();
  applyFilters(want.filters);
  renderTable();
  if (want.episode) {
    await openEpisode(want.episode, { compare: want.compare, step: want.step });
  } else if (app.exported && app.index.episodes.length > 0) {
    await openEpisode(app.index.episodes[0].id);  // an export is made to be looked at: open it straight away
  }
}

start().catch(reportError);
