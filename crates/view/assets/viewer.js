// armgym view: draws the scene and animates the episodes of the page's data block.
// Link poses come from this file's own forward kinematics of the DH table (doubles);
// three.js only draws them.
'use strict';

const data = JSON.parse(document.getElementById('armgym-data').textContent);
const report = { ready: false, three: data.three_version };
const reportNode = document.getElementById('armgym-report');
function writeReport() {
  reportNode.textContent = JSON.stringify(report);
}

// --- three.js from the embedded sources: blob: module URLs, imports rewritten to them. ---
function moduleUrl(text) {
  return URL.createObjectURL(new Blob([text], { type: 'text/javascript' }));
}
function source(id) {
  return document.getElementById(id).textContent;
}
const coreUrl = moduleUrl(source('three-core'));
const threeUrl = moduleUrl(source('three-module').split('"./three.core.min.js"').join(JSON.stringify(coreUrl)));
const orbitUrl = moduleUrl(source('three-orbit').replace(/from\s*'three'/g, 'from ' + JSON.stringify(threeUrl)));
const THREE = await import(threeUrl);
const { OrbitControls } = await import(orbitUrl);

// --- Forward kinematics (row-major 4x4 arrays of doubles), as armgym_kinematics factors a
// link: A = lead * V(q) * mid * tail, the link frame being the one after mid. ---
const I4 = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
function mul(a, b) {
  const o = new Array(16);
  for (let r = 0; r < 4; r++) {
    for (let c = 0; c < 4; c++) {
      o[4 * r + c] = a[4 * r] * b[c] + a[4 * r + 1] * b[4 + c] + a[4 * r + 2] * b[8 + c] + a[4 * r + 3] * b[12 + c];
    }
  }
  return o;
}
function rotX(t) {
  const s = Math.sin(t), c = Math.cos(t);
  return [1, 0, 0, 0, 0, c, -s, 0, 0, s, c, 0, 0, 0, 0, 1];
}
function rotZ(t) {
  const s = Math.sin(t), c = Math.cos(t);
  return [c, -s, 0, 0, s, c, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
}
function trans(x, y, z) {
  return [1, 0, 0, x, 0, 1, 0, y, 0, 0, 1, z, 0, 0, 0, 1];
}
const robot = data.scene.robot;
const standard = robot.convention === 'standard';
const links = robot.joints.map((j) => {
  const rev = j.kind === 'revolute';
  const alongX = !rev && j.axis === 'x';
  let f;
  if (standard) {
    const tail = mul(trans(j.a, 0, 0), rotX(j.alpha));
    if (rev) f = { lead: I4, v: 'rz', offset: j.theta, mid: trans(0, 0, j.d), tail };
    else if (!alongX) f = { lead: rotZ(j.theta), v: 'tz', offset: 0, mid: trans(0, 0, j.d), tail };
    else f = { lead: mul(rotZ(j.theta), trans(0, 0, j.d)), v: 'tx', offset: 0, mid: I4, tail };
  } else {
    const lead = mul(rotX(j.alpha), trans(j.a, 0, 0));
    if (rev) f = { lead, v: 'rz', offset: j.theta, mid: trans(0, 0, j.d), tail: I4 };
    else if (!alongX) f = { lead: mul(lead, rotZ(j.theta)), v: 'tz', offset: 0, mid: trans(0, 0, j.d), tail: I4 };
    else f = { lead, v: 'tx', offset: 0, mid: mul(rotZ(j.theta), trans(0, 0, j.d)), tail: I4 };
  }
  f.direction = j.direction;
  return f;
});
// Link frames, joint axes (origin, unit direction) and the end-effector pose of q.
function chain(q) {
  let t = robot.base;
  const frames = [], axes = [];
  for (let i = 0; i < links.length; i++) {
    const l = links[i];
    const v = l.direction * q[i];
    const vm = l.v === 'rz' ? rotZ(l.offset + v) : l.v === 'tz' ? trans(0, 0, v) : trans(v, 0, 0);
    const p = mul(mul(t, l.lead), vm);
    const k = l.v === 'tx' ? 0 : 2;
    const f = mul(p, l.mid);
    frames.push(f);
    axes.push({ origin: [f[3], f[7], f[11]], dir: [p[k], p[4 + k], p[8 + k]] });
    t = mul(f, l.tail);
  }
  return { frames, axes, ee: mul(t, robot.tool) };
}
const episodes = data.episodes;
function fk(ep, frame) {
  const e = chain(episodes[ep].joints[frame]).ee;
  return [e[3], e[7], e[11]];
}

// --- Scene. ---
const canvas = document.getElementById('view');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
const scene = new THREE.Scene();
const background = new THREE.Color(0xf4f5f7);
scene.background = background;
scene.add(new THREE.HemisphereLight(0xffffff, 0x8899aa, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.set(1, -1.5, 2.5);
scene.add(sun);

function matrix4(m) {
  const x = new THREE.Matrix4();
  x.set(...m);
  return x;
}
function place(obj, m) {
  obj.matrixAutoUpdate = false;
  obj.matrix.copy(matrix4(m));
  obj.matrixWorldNeedsUpdate = true;
}
function boxEdges(size, color) {
  const g = new THREE.EdgesGeometry(new THREE.BoxGeometry(size[0], size[1], size[2]));
  return new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color }));
}
function aabbObject(b, color, fill) {
  const size = [0, 1, 2].map((k) => b.max[k] - b.min[k]);
  const g = new THREE.Group();
  g.add(boxEdges(size, color));
  if (fill) {
    const mat = new THREE.MeshBasicMaterial({ color, transparent: true, opacity: 0.12, depthWrite: false });
    g.add(new THREE.Mesh(new THREE.BoxGeometry(size[0], size[1], size[2]), mat));
  }
  g.position.set(...[0, 1, 2].map((k) => (b.max[k] + b.min[k]) / 2));
  return g;
}

const grid = new THREE.GridHelper(2, 40, 0xb8bec8, 0xd8dce2);
grid.rotation.x = Math.PI / 2;
scene.add(grid);

const task = data.scene.task;
if (task) {
  scene.add(aabbObject(task.search, 0x718096, false));
  scene.add(aabbObject(task.target, 0x38a169, true));
  const o = task.obstacle;
  if (o) {
    const mat = new THREE.MeshStandardMaterial({ color: 0x9b2c2c, roughness: 0.6 });
    if (o.kind === 'sphere') {
      const s = new THREE.Mesh(new THREE.SphereGeometry(o.radius, 32, 16), mat);
      s.position.set(...o.center);
      scene.add(s);
    } else {
      const b = new THREE.Mesh(new THREE.BoxGeometry(...[0, 1, 2].map((k) => o.max[k] - o.min[k])), mat);
      b.position.set(...[0, 1, 2].map((k) => (o.max[k] + o.min[k]) / 2));
      scene.add(b);
    }
  }
}

// The robot: collision boxes, link segments, joint axes, base and tool frames.
const arm = new THREE.Group();
scene.add(arm);
const palette = [0x4a78b5, 0x5a9bd5, 0x7fb3e0, 0x3f6f9f, 0x6b8fc7, 0x88a9d8, 0x5577aa, 0x4c85c2];
const boxes = data.scene.colliders.map((c, i) => {
  const g = new THREE.Group();
  const mat = new THREE.MeshStandardMaterial({
    color: c.frame === 'world' || c.frame === 'base' ? 0x8a8f99 : palette[i % palette.length],
    transparent: true, opacity: 0.55, roughness: 0.7, depthWrite: false,
  });
  g.add(new THREE.Mesh(new THREE.BoxGeometry(c.size[0], c.size[1], c.size[2]), mat));
  g.add(boxEdges(c.size, 0x2a3f5f));
  arm.add(g);
  return { spec: c, object: g };
});
const linkMat = new THREE.MeshStandardMaterial({ color: 0x1a202c, roughness: 0.5 });
const jointMat = new THREE.MeshStandardMaterial({ color: 0x2d3748, roughness: 0.4 });
const unitCylinder = new THREE.CylinderGeometry(1, 1, 1, 12);
const segments = [];
for (let i = 0; i <= links.length; i++) {
  const m = new THREE.Mesh(unitCylinder, linkMat);
  arm.add(m);
  segments.push(m);
}
const jointBalls = links.map(() => {
  const s = new THREE.Mesh(new THREE.SphereGeometry(0.012, 16, 8), jointMat);
  arm.add(s);
  return s;
});
const axisMat = new THREE.MeshBasicMaterial({ color: 0xd69e2e });
const axisRods = links.map(() => {
  const m = new THREE.Mesh(unitCylinder, axisMat);
  arm.add(m);
  return m;
});
const baseFrame = new THREE.AxesHelper(0.1);
place(baseFrame, robot.base);
arm.add(baseFrame);
const toolFrame = new THREE.AxesHelper(0.06);
arm.add(toolFrame);

const yAxis = new THREE.Vector3(0, 1, 0);
function rod(mesh, a, b, radius) {
  const pa = new THREE.Vector3(...a), pb = new THREE.Vector3(...b);
  const d = pb.clone().sub(pa);
  const len = d.length();
  mesh.visible = len > 1e-9;
  if (!mesh.visible) return;
  mesh.position.copy(pa).add(pb).multiplyScalar(0.5);
  mesh.quaternion.setFromUnitVectors(yAxis, d.divideScalar(len));
  mesh.scale.set(radius, len, radius);
}

// Per episode: trail (drawn up to the shown frame), smoothed path, target.
const trailMat = new THREE.LineBasicMaterial({ color: 0x2b6cb0 });
const smoothMat = new THREE.LineBasicMaterial({ color: 0xdd6b20 });
const targetMat = new THREE.MeshBasicMaterial({ color: 0xe53e3e });
function line(points, mat) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(points.flat(), 3));
  return new THREE.Line(g, mat);
}
const trail = line([[0, 0, 0]], trailMat);
const smooth = line([[0, 0, 0]], smoothMat);
const target = new THREE.Mesh(new THREE.SphereGeometry(0.009, 16, 8), targetMat);
// The trail's points as dots (a line is one pixel wide), as many as frames shown.
const maxFrames = Math.max(...episodes.map((e) => e.joints.length));
const dots = new THREE.InstancedMesh(new THREE.SphereGeometry(0.004, 8, 4), new THREE.MeshBasicMaterial({ color: 0x2b6cb0 }), maxFrames);
scene.add(trail, smooth, target, dots);

// --- Camera: looks at the task's Search box (or the arm) from the front right, z up. ---
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 50);
camera.up.set(0, 0, 1);
const bounds = new THREE.Box3();
if (task) {
  bounds.expandByPoint(new THREE.Vector3(...task.search.min));
  bounds.expandByPoint(new THREE.Vector3(...task.search.max));
}
bounds.expandByPoint(new THREE.Vector3(robot.base[3], robot.base[7], robot.base[11]));
for (const e of episodes) {
  for (const k of [0, e.joints.length - 1]) {
    const c = chain(e.joints[k]);
    for (const f of c.frames) bounds.expandByPoint(new THREE.Vector3(f[3], f[7], f[11]));
    bounds.expandByPoint(new THREE.Vector3(c.ee[3], c.ee[7], c.ee[11]));
  }
}
const center = bounds.getCenter(new THREE.Vector3());
const radius = Math.max(bounds.getSize(new THREE.Vector3()).length() / 2, 0.1);
const distance = radius / Math.sin(THREE.MathUtils.degToRad(camera.fov / 2)) * 1.05;
camera.position.copy(center).add(new THREE.Vector3(1.3, -1.6, 0.9).normalize().multiplyScalar(distance));
const controls = new OrbitControls(camera, canvas);
controls.target.copy(center);
controls.update();

// --- State (mirrored in the URL hash) and controls. ---
const ui = {
  episode: document.getElementById('episode'), play: document.getElementById('play'),
  speed: document.getElementById('speed'), time: document.getElementById('time'),
  frame: document.getElementById('frame'), axes: document.getElementById('axes'),
  boxes: document.getElementById('boxes'), trail: document.getElementById('trail'),
  smooth: document.getElementById('smooth'), info: document.getElementById('info'),
};
episodes.forEach((e, i) => {
  const o = document.createElement('option');
  o.value = String(i);
  o.textContent = e.label + (e.success === true ? ' ✓' : e.success === false ? ' ✗' : '');
  ui.episode.appendChild(o);
});
const hash = new URLSearchParams(location.hash.slice(1));
const state = {
  ep: 0, t: 0, playing: false, speed: 1, axes: false, boxes: true, trail: true, smooth: true, arm: true,
};
function flag(name, dflt) {
  return hash.has(name) ? hash.get(name) !== '0' : dflt;
}
state.ep = Math.min(Math.max(parseInt(hash.get('ep') || '0', 10) || 0, 0), episodes.length - 1);
{
  const n = episodes[state.ep].joints.length;
  const t = hash.get('t');
  state.t = t === 'last' ? n - 1 : Math.min(Math.max(parseInt(t || '0', 10) || 0, 0), n - 1);
}
state.playing = flag('play', false);
state.speed = parseFloat(hash.get('speed') || '1') || 1;
state.axes = flag('axes', false);
state.boxes = flag('boxes', true);
state.trail = flag('trail', true);
state.smooth = flag('smooth', true);
state.arm = flag('arm', true);
let clock = state.t * data.frame_seconds;

function writeHash() {
  const h = `ep=${state.ep}&t=${state.t}&play=${state.playing ? 1 : 0}&speed=${state.speed}` +
    `&axes=${state.axes ? 1 : 0}&boxes=${state.boxes ? 1 : 0}&trail=${state.trail ? 1 : 0}&smooth=${state.smooth ? 1 : 0}` +
    (state.arm ? '' : '&arm=0') + (hash.has('selftest') ? '&selftest=1' : '') +
    (hash.has('fps') ? `&fps=${hash.get('fps')}` : '');
  history.replaceState(null, '', '#' + h);
}

function fmt(v, d) {
  return v === null || v === undefined ? '–' : Number(v).toFixed(d);
}
let shownEe = null;
function show() {
  const e = episodes[state.ep];
  const q = e.joints[state.t];
  const c = chain(q);
  arm.visible = state.arm;
  for (const b of boxes) {
    const f = b.spec.frame;
    const frame = f === 'world' ? I4 : f === 'base' ? robot.base : f === 'tool' ? c.ee : c.frames[f.joint - 1];
    place(b.object, mul(frame, b.spec.offset));
    b.object.visible = state.boxes;
  }
  const pts = [[robot.base[3], robot.base[7], robot.base[11]]]
    .concat(c.frames.map((f) => [f[3], f[7], f[11]]), [[c.ee[3], c.ee[7], c.ee[11]]]);
  segments.forEach((m, i) => rod(m, pts[i], pts[i + 1], 0.006));
  jointBalls.forEach((s, i) => s.position.set(...pts[i + 1]));
  axisRods.forEach((m, i) => {
    const a = c.axes[i];
    const h = 0.07;
    rod(m, a.origin.map((v, k) => v - h * a.dir[k]), a.origin.map((v, k) => v + h * a.dir[k]), 0.003);
    m.visible = m.visible && state.axes;
  });
  place(toolFrame, c.ee);
  trail.visible = state.trail;
  dots.visible = state.trail;
  smooth.visible = state.smooth && e.smoothed.length > 1;
  target.visible = !!e.target;
  if (e.target) target.position.set(...e.target);
  shownEe = [c.ee[3], c.ee[7], c.ee[11]];
  ui.episode.value = String(state.ep);
  ui.time.max = String(e.joints.length - 1);
  ui.time.value = String(state.t);
  ui.frame.textContent = `frame ${state.t} / ${e.joints.length - 1}`;
  ui.play.textContent = state.playing ? 'Pause' : 'Play';
  ui.speed.value = String(state.speed);
  ui.axes.checked = state.axes;
  ui.boxes.checked = state.boxes;
  ui.trail.checked = state.trail;
  ui.smooth.checked = state.smooth;
  const dist = e.target ? Math.hypot(...[0, 1, 2].map((k) => shownEe[k] - e.target[k])) : null;
  ui.info.textContent =
    `end effector (${shownEe.map((v) => v.toFixed(4)).join(', ')}) m\n` +
    (e.target ? `target (${e.target.map((v) => v.toFixed(4)).join(', ')}) m, distance ${fmt(dist, 4)} m\n` : '') +
    `q = [${q.map((v) => v.toFixed(3)).join(', ')}]\n` +
    `${e.joints.length - 1} steps` +
    (e.end_reason ? `, end reason: ${e.end_reason}` : '') +
    (e.success !== null && e.success !== undefined ? (e.success ? ' (success)' : ' (no success)') : '') +
    (e.final_distance !== null && e.final_distance !== undefined ? `, final distance ${fmt(e.final_distance, 4)} m` : '') +
    (e.reward !== null && e.reward !== undefined ? `, return ${fmt(e.reward, 2)}` : '');
  report.state = { ep: state.ep, t: state.t, ee: shownEe, hash: location.hash };
  writeHash();
  needsRender = true;
}
let shownEpisode = -1;
function setEpisode(i) {
  state.ep = i;
  state.t = Math.min(state.t, episodes[i].joints.length - 1);
  if (shownEpisode !== i) {
    const e = episodes[i];
    trail.geometry.setAttribute('position', new THREE.Float32BufferAttribute(e.path.flat(), 3));
    trail.geometry.computeBoundingSphere();
    smooth.geometry.setAttribute('position', new THREE.Float32BufferAttribute((e.smoothed.length ? e.smoothed : [[0, 0, 0]]).flat(), 3));
    smooth.geometry.computeBoundingSphere();
    shownEpisode = i;
  }
  trail.geometry.setDrawRange(0, state.t + 1);
}
const dotMatrix = new THREE.Matrix4();
function setFrame(t) {
  state.t = t;
  trail.geometry.setDrawRange(0, t + 1);
  const path = episodes[state.ep].path;
  for (let k = 0; k <= t; k++) {
    dotMatrix.makeTranslation(path[k][0], path[k][1], path[k][2]);
    dots.setMatrixAt(k, dotMatrix);
  }
  dots.count = t + 1;
  dots.instanceMatrix.needsUpdate = true;
}

ui.episode.addEventListener('change', () => {
  setEpisode(parseInt(ui.episode.value, 10));
  setFrame(0);
  clock = 0;
  show();
});
ui.time.addEventListener('input', () => {
  setFrame(parseInt(ui.time.value, 10));
  clock = state.t * data.frame_seconds;
  show();
});
ui.play.addEventListener('click', () => {
  state.playing = !state.playing;
  if (state.playing && state.t >= episodes[state.ep].joints.length - 1) {
    setFrame(0);
    clock = 0;
  }
  show();
});
ui.speed.addEventListener('change', () => {
  state.speed = parseFloat(ui.speed.value);
  show();
});
for (const k of ['axes', 'boxes', 'trail', 'smooth']) {
  ui[k].addEventListener('change', () => {
    state[k] = ui[k].checked;
    show();
  });
}

// --- Rendering loop: renders every display frame while playing, else when something changed. ---
let needsRender = true;
function resize() {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== Math.floor(w * renderer.getPixelRatio()) || canvas.height !== Math.floor(h * renderer.getPixelRatio())) {
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    needsRender = true;
  }
}
controls.addEventListener('change', () => { needsRender = true; });
// Time spent in show() (FK and scene updates) and render() (three.js and WebGL), for the
// frame-rate report.
const cost = { show_ms: 0, shows: 0, render_ms: 0, renders: 0 };
function render() {
  const t0 = performance.now();
  resize();
  renderer.render(scene, camera);
  needsRender = false;
  cost.render_ms += performance.now() - t0;
  cost.renders++;
}
let last = null;
let rafCount = 0;
function tick(now) {
  rafCount++;
  if (last !== null && state.playing) {
    clock += (now - last) / 1000 * state.speed;
    const n = episodes[state.ep].joints.length;
    let t = Math.floor(clock / data.frame_seconds);
    if (t >= n) {
      // Loop the episode.
      clock = 0;
      t = 0;
    }
    if (t !== state.t) {
      const t0 = performance.now();
      setFrame(t);
      show();
      cost.show_ms += performance.now() - t0;
      cost.shows++;
    }
  }
  last = now;
  if (needsRender || state.playing) render();
  requestAnimationFrame(tick);
}

setEpisode(state.ep);
setFrame(state.t);
show();
render();

// --- What tests read. ---
// Counts the pixels that differ from the background and a checksum of the canvas.
function pixels() {
  render();
  const gl = renderer.getContext();
  const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
  const buf = new Uint8Array(w * h * 4);
  gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, buf);
  const bg = [0xf4, 0xf5, 0xf7];
  let differ = 0, sum = 0;
  for (let i = 0; i < buf.length; i += 4) {
    if (Math.abs(buf[i] - bg[0]) + Math.abs(buf[i + 1] - bg[1]) + Math.abs(buf[i + 2] - bg[2]) > 24) differ++;
    sum = (sum * 31 + buf[i] + 3 * buf[i + 1] + 7 * buf[i + 2]) >>> 0;
  }
  return { width: w, height: h, non_background: differ, checksum: sum };
}
function snapshot() {
  return { ep: state.ep, t: state.t, ee: shownEe.slice(), hash: location.hash, pixels: pixels() };
}
window.armgymView = { fk, chain, state, episodes, show, snapshot };
report.episodes = episodes.length;
report.frames = episodes.map((e) => e.joints.length);
report.last_ee = episodes.map((e, i) => fk(i, e.joints.length - 1));
// Every link frame (row-major 4x4) of episode 0's last frame: the frames the boxes ride on.
report.last_frames = chain(episodes[0].joints[episodes[0].joints.length - 1]).frames;
resize();
report.camera = {
  position: camera.position.toArray(), target: controls.target.toArray(), up: camera.up.toArray(),
  fov_deg: camera.fov, aspect: camera.aspect, width: canvas.clientWidth, height: canvas.clientHeight,
};
report.initial = snapshot();
if (hash.has('selftest')) {
  // Drive the real controls: the time slider to frame 0, then the episode picker to the next
  // episode, and record what is shown after each.
  ui.time.value = '0';
  ui.time.dispatchEvent(new Event('input'));
  report.after_slider = snapshot();
  ui.episode.value = String((state.ep + 1) % episodes.length);
  ui.episode.dispatchEvent(new Event('change'));
  report.after_picker = snapshot();
}
report.ready = true;
writeReport();

if (hash.has('fps')) {
  // Frame rate while playing: requestAnimationFrame callbacks over the given seconds.
  const seconds = parseFloat(hash.get('fps')) || 3;
  state.playing = true;
  show();
  const start = performance.now();
  const startCount = rafCount;
  for (const k of Object.keys(cost)) cost[k] = 0;
  const check = (now) => {
    if (now - start >= seconds * 1000) {
      report.fps = {
        frames: rafCount - startCount, seconds: (now - start) / 1000,
        fps: (rafCount - startCount) / ((now - start) / 1000),
        show_ms_mean: cost.shows ? cost.show_ms / cost.shows : null,
        render_ms_mean: cost.renders ? cost.render_ms / cost.renders : null,
        canvas: [canvas.width, canvas.height],
      };
      writeReport();
      const done = document.createElement('div');
      done.id = 'armgym-fps-done';
      document.body.appendChild(done);
    } else {
      requestAnimationFrame(check);
    }
  };
  requestAnimationFrame(check);
}
requestAnimationFrame(tick);
window.addEventListener('resize', () => { needsRender = true; });
