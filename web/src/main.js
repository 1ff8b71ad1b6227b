// The tangle viewer: the scene, the robot and the object; plan playback; the roadmap editor
// (start and goal handles, Grow, Save, Plan). Online it talks to `tangle serve`'s JSON API
// (docs/viewer.md); offline (`tangle plan --html`) it plays the data inlined as TANGLE_DATA.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { TransformControls } from 'three/examples/jsm/controls/TransformControls.js';

const offline = window.TANGLE_DATA || null;
const $ = (id) => document.getElementById(id);
// Who holds the object: amber the left arm, purple the right, grey nobody; none of them the
// handles' green (start) and blue (goal) or the red of a collision.
const HOLDER_COLORS = { left_arm: 0xe69a00, right_arm: 0x9b4dca };
const ARM_TINTS = { left_arm: 0xe9cf98, right_arm: 0xcdb4e0 };  // the arms' links, lighter
const FREE_COLOR = 0x7d8791;
// Another robot's arms get the colours in the order the scene lists them.
const holderColor = (arm) => {
  const index = Math.max(0, (sceneData?.robot.arms || []).findIndex((a) => a.name === arm));
  return HOLDER_COLORS[arm] ?? [0xe69a00, 0x9b4dca, 0x1098ad, 0x5c940d][index % 4];
};
const COMPONENT_COLORS = [0x7b3fe4, 0xf29d0b, 0x0aa5a5, 0xd6336c, 0x5c940d, 0x1864ab, 0x862e9c, 0xe8590c];

// ---------------------------------------------------------------- status and API
function status(text, isError = false) {
  const el = $('status');
  el.textContent = text;
  el.classList.toggle('error', isError);
  if (isError) console.warn(text);  // not console.error: a refused request is not a page fault
}

// The server refuses POSTs without this page's token (so no other site's page can drive it).
let sessionToken = null;
async function token() {
  if (sessionToken === null) {
    const res = await fetch('api/session');
    if (!res.ok) throw new Error(`cannot start a session with the server: ${res.status} ${res.statusText}`);
    sessionToken = (await res.json()).token;
  }
  return sessionToken;
}

async function api(path, body) {
  const init = body === undefined ? {}
    : { method: 'POST', headers: { 'Content-Type': 'application/json', 'X-Tangle-Token': await token() }, body: JSON.stringify(body) };
  let res;
  try {
    res = await fetch(path, init);
  } catch {
    throw new Error('the server does not answer: is tangle serve still running?');
  }
  const json = await res.json().catch(() => ({}));
  if (!res.ok) throw new Error(json.error || `${res.status} ${res.statusText}`);
  return json;
}

// ---------------------------------------------------------------- three.js set-up (z up)
THREE.Object3D.DEFAULT_UP.set(0, 0, 1);
const view = $('view');
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
view.appendChild(renderer.domElement);
const scene3 = new THREE.Scene();
scene3.background = new THREE.Color(0xeef1f4);
const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 50);
camera.up.set(0, 0, 1);
camera.position.set(1.3, -0.85, 1.45);
const orbit = new OrbitControls(camera, renderer.domElement);
orbit.target.set(0.42, 0.02, 1.0);
orbit.update();
scene3.add(new THREE.HemisphereLight(0xffffff, 0x667788, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.set(2, -1, 4);
scene3.add(sun);
const grid = new THREE.GridHelper(4, 40, 0xaab4c0, 0xcfd6de);
grid.rotation.x = Math.PI / 2;
scene3.add(grid);

// The page draws when something changed (a plan playing, the pointer, a control, new data),
// not every frame while idle.
let dirty = true;
function redraw() { dirty = true; }
for (const type of ['pointermove', 'pointerdown', 'pointerup', 'wheel', 'keydown', 'change', 'input', 'click'])
  window.addEventListener(type, redraw, { capture: true, passive: true });
orbit.addEventListener('change', redraw);

function resize() {
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setSize(w, h, false);
  renderer.domElement.style.width = w + 'px';
  renderer.domElement.style.height = h + 'px';
  camera.aspect = w / Math.max(1, h);
  camera.updateProjectionMatrix();
  redraw();
}
window.addEventListener('resize', resize);
resize();

function setPose(object, p, offset = 0) {
  object.position.set(p[offset], p[offset + 1], p[offset + 2]);
  object.quaternion.set(p[offset + 4], p[offset + 5], p[offset + 6], p[offset + 3]);
}
function poseOf(object) {
  const q = object.quaternion;
  return [object.position.x, object.position.y, object.position.z, q.w, q.x, q.y, q.z];
}

function geometryOf(shape) {
  switch (shape.type) {
    case 'box': return new THREE.BoxGeometry(...shape.size);
    case 'sphere': return new THREE.SphereGeometry(shape.radius, 24, 16);
    case 'cylinder': return new THREE.CylinderGeometry(shape.radius, shape.radius, shape.length, 24).rotateX(Math.PI / 2);
    case 'capsule': return new THREE.CapsuleGeometry(shape.radius, shape.length, 6, 16).rotateX(Math.PI / 2);
    case 'mesh': {
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.Float32BufferAttribute(shape.positions, 3));
      g.setIndex(shape.indices);
      g.computeVertexNormals();
      return g;
    }
    default: throw new Error('unknown shape type ' + shape.type);
  }
}

// A label that always faces the camera and keeps its size on screen.
function textSprite(text, color) {
  const canvas = document.createElement('canvas');
  canvas.width = 256;
  canvas.height = 64;
  const c = canvas.getContext('2d');
  c.font = 'bold 40px system-ui, sans-serif';
  c.textAlign = 'center';
  c.textBaseline = 'middle';
  c.lineWidth = 8;
  c.strokeStyle = 'rgba(255,255,255,0.9)';
  c.strokeText(text, 128, 32);
  c.fillStyle = '#' + color.toString(16).padStart(6, '0');
  c.fillText(text, 128, 32);
  const sprite = new THREE.Sprite(new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(canvas), depthTest: false, sizeAttenuation: false }));
  sprite.scale.set(0.12, 0.03, 1);
  sprite.renderOrder = 10;
  return sprite;
}

// ---------------------------------------------------------------- the scene
let sceneData = null;
const robotLinks = new Map();  // link name -> Object3D
let ring = null, ringMaterial = null;

// Fixtures (the roadmap's reference geometry) golden, supports (where the object may be put
// down: a table) brown, the other obstacles grey: by what the scene says of them, not by name.
function obstacleColor(o) {
  if (o.fixture) return 0xd9b26f;
  if (o.support) return 0x9a7b5a;
  return 0x8f99a3;
}
// The object by its own name ("the key", "the hanger").
function objectName() {
  return sceneData && sceneData.object ? 'the ' + sceneData.object.name : 'the object';
}

function buildScene(data) {
  sceneData = data;
  $('title').textContent = data.name;
  for (const o of data.obstacles) {
    const m = new THREE.Mesh(geometryOf(o.shape), new THREE.MeshStandardMaterial({ color: obstacleColor(o), flatShading: true, roughness: 0.8 }));
    m.name = 'obstacle:' + o.name;
    setPose(m, o.pose);
    scene3.add(m);
  }
  const robotMaterial = new THREE.MeshStandardMaterial({ color: 0xb8c0c8, roughness: 0.6, metalness: 0.1 });
  // Each gripping arm's links in its own tint, and its name beside its hand.
  const armOf = new Map();
  (data.robot.arms || []).forEach((arm) => {
    const material = new THREE.MeshStandardMaterial({ color: ARM_TINTS[arm.name] ?? holderColor(arm.name), roughness: 0.6, metalness: 0.1 });
    for (const l of arm.links) armOf.set(l, { arm, material });
  });
  for (const link of data.robot.links) {
    const group = new THREE.Group();
    group.name = 'link:' + link.name;
    const own = armOf.get(link.name);
    for (const s of link.shapes) {
      const m = new THREE.Mesh(geometryOf(s.shape), own ? own.material : robotMaterial);
      setPose(m, s.origin);
      group.add(m);
    }
    setPose(group, link.pose);
    robotLinks.set(link.name, group);
    scene3.add(group);
  }
  (data.robot.arms || []).forEach((arm) => {
    const hand = robotLinks.get(arm.links[arm.links.length - 1]) || robotLinks.get(arm.links[0]);
    if (!hand) return;
    const label = textSprite(arm.name.replace('_arm', ''), holderColor(arm.name));
    label.name = 'label:' + arm.name;
    label.position.set(0, 0, 0.12);
    hand.add(label);
  });
  const ringGeometry = geometryOf(data.object.shape);
  ringMaterial = new THREE.MeshStandardMaterial({ color: FREE_COLOR, roughness: 0.4, metalness: 0.3 });
  ring = new THREE.Mesh(ringGeometry, ringMaterial);
  ring.name = 'object:' + data.object.name;
  ring.visible = false;
  scene3.add(ring);
  // A halo around the object when it is small on screen (a 7 cm ring from across the room is a
  // few pixels of tube): an annulus drawn over everything, in the holder's colour.
  ringGeometry.computeBoundingSphere();
  objectRadius = ringGeometry.boundingSphere.radius;
  halo = new THREE.Sprite(new THREE.SpriteMaterial({ map: haloTexture(), transparent: true, depthTest: false, sizeAttenuation: false, opacity: 0.85 }));
  halo.name = 'object-halo';
  halo.renderOrder = 10;
  halo.visible = false;
  scene3.add(halo);
  redraw();
  return ringGeometry;
}
let halo = null, objectRadius = 0.05;
function haloTexture() {
  const c = document.createElement('canvas');
  c.width = c.height = 64;
  const g = c.getContext('2d');
  g.strokeStyle = '#ffffff';
  g.lineWidth = 5;
  g.beginPath();
  g.arc(32, 32, 27, 0, 2 * Math.PI);
  g.stroke();
  return new THREE.CanvasTexture(c);
}
// Shown when the object's diameter on screen is below HALO_BELOW_PX (its tube is then a few
// pixels thick), a bit larger than the object and at least HALO_MIN_PX.
const HALO_BELOW_PX = 90, HALO_MIN_PX = 36;
function objectPixels() {
  const d = camera.position.distanceTo(ring.position);
  return 2 * objectRadius / (2 * d * Math.tan(THREE.MathUtils.degToRad(camera.fov) / 2)) * renderer.domElement.clientHeight;
}
function updateHalo() {
  if (!halo || !ring) return;
  const px = ring.visible ? objectPixels() : Infinity;
  halo.visible = px < HALO_BELOW_PX;
  if (!halo.visible) return;
  halo.position.copy(ring.position);
  halo.material.color.copy(ringMaterial.color);
  const s = Math.max(1.3 * px, HALO_MIN_PX) / renderer.domElement.clientHeight * 2 * Math.tan(THREE.MathUtils.degToRad(camera.fov) / 2);
  halo.scale.set(s, s, 1);
}

// ---------------------------------------------------------------- the roadmap
let roadmapGroup = null, roadmapData = null;
function drawRoadmap(data) {
  roadmapData = data;
  if (roadmapGroup) scene3.remove(roadmapGroup);
  roadmapGroup = new THREE.Group();
  roadmapGroup.name = 'roadmap';
  const colorOf = (c) => new THREE.Color(COMPONENT_COLORS[c % COMPONENT_COLORS.length]);
  const pts = [], ptColors = [];
  data.vertices.forEach((p, i) => {
    pts.push(p[0], p[1], p[2]);
    const c = colorOf(data.component[i]);
    ptColors.push(c.r, c.g, c.b);
  });
  const pg = new THREE.BufferGeometry();
  pg.setAttribute('position', new THREE.Float32BufferAttribute(pts, 3));
  pg.setAttribute('color', new THREE.Float32BufferAttribute(ptColors, 3));
  roadmapGroup.add(new THREE.Points(pg, new THREE.PointsMaterial({ size: 7, sizeAttenuation: false, vertexColors: true })));
  const seg = [], segColors = [];
  for (const [a, b] of data.edges) {
    const pa = data.vertices[a], pb = data.vertices[b];
    seg.push(pa[0], pa[1], pa[2], pb[0], pb[1], pb[2]);
    const c = colorOf(data.component[a]);
    segColors.push(c.r, c.g, c.b, c.r, c.g, c.b);
  }
  const eg = new THREE.BufferGeometry();
  eg.setAttribute('position', new THREE.Float32BufferAttribute(seg, 3));
  eg.setAttribute('color', new THREE.Float32BufferAttribute(segColors, 3));
  roadmapGroup.add(new THREE.LineSegments(eg, new THREE.LineBasicMaterial({ vertexColors: true, transparent: true, opacity: 0.55 })));
  // Each vertex's orientation: the object's z axis (its component's colour) and x axis (dark),
  // so that poses at one place (a ring hooked and the same ring flipped) tell apart.
  const axes = [], axesColors = [], dark = new THREE.Color(0x222222), qv = new THREE.Quaternion(), dir = new THREE.Vector3();
  data.vertices.forEach((p, i) => {
    qv.set(p[4], p[5], p[6], p[3]);
    for (const [axis, length, color] of [[new THREE.Vector3(0, 0, 1), 0.016, colorOf(data.component[i])], [new THREE.Vector3(1, 0, 0), 0.009, dark]]) {
      dir.copy(axis).applyQuaternion(qv).multiplyScalar(length);
      axes.push(p[0], p[1], p[2], p[0] + dir.x, p[1] + dir.y, p[2] + dir.z);
      axesColors.push(color.r, color.g, color.b, color.r, color.g, color.b);
    }
  });
  const ag = new THREE.BufferGeometry();
  ag.setAttribute('position', new THREE.Float32BufferAttribute(axes, 3));
  ag.setAttribute('color', new THREE.Float32BufferAttribute(axesColors, 3));
  const axesLines = new THREE.LineSegments(ag, new THREE.LineBasicMaterial({ vertexColors: true }));
  axesLines.name = 'roadmap-orientations';
  roadmapGroup.add(axesLines);
  if (selected !== null && selected < data.vertices.length) selectVertex(selected); else selectVertex(null);
  // The components' colours and sizes.
  $('component-legend').innerHTML = '';
  data.component_sizes.slice(0, 8).forEach((n, c) => {
    const sw = document.createElement('span');
    sw.style.background = '#' + COMPONENT_COLORS[c % COMPONENT_COLORS.length].toString(16).padStart(6, '0');
    const item = document.createElement('i');
    item.append(sw, document.createTextNode(String(n)));
    $('component-legend').append(item);
  });
  if (data.component_sizes.length > 8) $('component-legend').append(document.createTextNode(` +${data.component_sizes.length - 8} more`));
  roadmapGroup.visible = $('show-roadmap').checked;
  scene3.add(roadmapGroup);
  redraw();
}
$('show-roadmap').addEventListener('change', (e) => { if (roadmapGroup) roadmapGroup.visible = e.target.checked; });

// Hover: what a vertex is; click: select it (Delete removes it, Undo takes back the last Grow or
// Delete). Picking is in screen space: the vertex drawn nearest the pointer, within 8 px.
let selected = null, selectedMarker = null;
function vertexAt(clientX, clientY) {
  if (!roadmapData || !roadmapGroup || !roadmapGroup.visible) return null;
  const r = renderer.domElement.getBoundingClientRect(), v = new THREE.Vector3();
  let best = null, bestD = 8;
  roadmapData.vertices.forEach((p, i) => {
    v.set(p[0], p[1], p[2]).project(camera);
    if (v.z > 1) return;
    const d = Math.hypot(r.left + (v.x + 1) / 2 * r.width - clientX, r.top + (1 - v.y) / 2 * r.height - clientY);
    if (d < bestD) { bestD = d; best = i; }
  });
  return best;
}
function describeVertex(i) {
  const d = roadmapData, p = d.vertices[i], c = d.component[i];
  const degree = d.edges.reduce((n, [a, b]) => n + (a === i || b === i ? 1 : 0), 0);
  return `vertex ${i}${d.labels[i] ? ` '${d.labels[i]}'` : ''}: component ${c + 1} (${d.component_sizes[c]} vertices), ${degree} edges, ` +
         `at [${p.slice(0, 3).map((x) => x.toFixed(3)).join(', ')}] m`;
}
function selectVertex(i) {
  selected = i;
  if (selectedMarker) { selectedMarker.parent?.remove(selectedMarker); selectedMarker = null; }
  $('vertex-row').hidden = i === null;
  if (i === null) { redraw(); return; }
  const p = roadmapData.vertices[i];
  selectedMarker = new THREE.Mesh(new THREE.SphereGeometry(0.004, 12, 8), new THREE.MeshBasicMaterial({ color: 0x111111, wireframe: true }));
  selectedMarker.position.set(p[0], p[1], p[2]);
  selectedMarker.name = 'selected-vertex';
  roadmapGroup.add(selectedMarker);
  $('vertex-info').textContent = describeVertex(i);
  redraw();
}
let pressedAt = null;
renderer.domElement.addEventListener('pointerdown', (e) => { pressedAt = [e.clientX, e.clientY]; });
renderer.domElement.addEventListener('pointerup', (e) => {
  if (!pressedAt || Math.hypot(e.clientX - pressedAt[0], e.clientY - pressedAt[1]) > 4) return;  // a drag, not a click
  if (transforms.some((tc) => tc.dragging || tc.axis)) return;  // on a gizmo
  const i = vertexAt(e.clientX, e.clientY);
  if (i !== null || selected !== null) selectVertex(i);
});
renderer.domElement.addEventListener('pointermove', (e) => {
  const tip = $('vertex-tip'), i = e.buttons ? null : vertexAt(e.clientX, e.clientY);
  tip.hidden = i === null;
  if (i === null) return;
  tip.textContent = describeVertex(i);
  tip.style.left = (e.clientX + 12) + 'px';
  tip.style.top = (e.clientY + 12) + 'px';
});
async function roadmapEdit(what, path, body) {
  await busy($(what), what === 'delete-vertex' ? 'deleting the vertex' : 'undoing', async () => {
    const r = await api(path, body);
    drawRoadmap(r.roadmap);
    $('undo').disabled = r.undo === 0;
    status(`${what === 'delete-vertex' ? `deleted vertex ${r.deleted}${r.label ? ` '${r.label}'` : ''}` : 'undone'}: ` +
           `${r.roadmap.vertices.length} vertices, ${componentsText(r.components)} (Save writes it)`);
  });
}
$('delete-vertex').addEventListener('click', () => { const i = selected; selectVertex(null); roadmapEdit('delete-vertex', '/api/roadmap/delete', { vertex: i }); });
$('undo').addEventListener('click', () => roadmapEdit('undo', '/api/roadmap/undo', {}));
window.addEventListener('keydown', (e) => {
  if (e.target.tagName === 'INPUT' || e.target.tagName === 'SELECT' || offline) return;
  if ((e.key === 'Delete' || e.key === 'Backspace') && selected !== null) $('delete-vertex').click();
  if (e.key === 'z' && (e.ctrlKey || e.metaKey)) $('undo').click();
});

function componentsText(sizes) {
  return `${sizes.length} component${sizes.length === 1 ? '' : 's'} [${sizes.slice(0, 10).join(' ')}${sizes.length > 10 ? ' ...' : ''}]`;
}

// ---------------------------------------------------------------- playback
let playback = null, pathLine = null, playing = false, time = 0;
// The segment kinds' colours on the timeline (none is a holder's or a handle's colour).
const KIND_COLORS = { transit: '#a9b8c6', approach: '#f2c14e', grasp: '#2a9d8f', transfer: '#34495e', release: '#e76f51', retreat: '#c9a6b5' };
const linkOrder = [];

// No plan on screen (after a failed Plan the one before must not go on playing as if it were
// the answer).
function clearPlayback() {
  setPlaying(false);
  playback = null;
  if (pathLine) scene3.remove(pathLine);
  pathLine = null;
  if (ring) ring.visible = false;
  $('holders').innerHTML = '';
  $('marks').innerHTML = '';
  $('kinds').innerHTML = '';
  $('clock').textContent = '0.0 / 0.0 s';
  $('holder').textContent = 'no plan';
  $('scrub').value = '0';
  jointsData = null;
  $('joints-note').textContent = '';
  time = 0;
  redraw();
}

function loadPlayback(p) {
  playback = p;
  linkOrder.length = 0;
  for (const name of p.links) linkOrder.push(robotLinks.get(name) || null);
  if (pathLine) scene3.remove(pathLine);
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(p.path.flat(), 3));
  pathLine = new THREE.Line(g, new THREE.LineBasicMaterial({ color: 0x222222 }));
  pathLine.name = 'object-path';
  pathLine.visible = $('show-path').checked;
  scene3.add(pathLine);
  // The timeline: who holds the object (coloured bands) and the grasp / release events.
  const holders = $('holders'), marks = $('marks');
  holders.innerHTML = '';
  marks.innerHTML = '';
  const n = p.frames.time.length, d = Math.max(p.duration, 1e-9);
  let startFrame = 0;
  for (let f = 1; f <= n; ++f) {
    if (f < n && p.frames.holder[f] === p.frames.holder[startFrame]) continue;
    const h = p.frames.holder[startFrame];
    const band = document.createElement('div');
    band.style.left = (100 * p.frames.time[startFrame] / d) + '%';
    band.style.width = (100 * ((f < n ? p.frames.time[f] : d) - p.frames.time[startFrame]) / d) + '%';
    band.style.background = '#' + (h < 0 ? FREE_COLOR : holderColor(p.arms[h])).toString(16).padStart(6, '0');
    band.title = h < 0 ? `nobody holds ${objectName()}` : `${p.arms[h]} holds ${objectName()}`;
    holders.appendChild(band);
    startFrame = f;
  }
  // What each segment does (a thin strip under the holders).
  const kinds = $('kinds');
  kinds.innerHTML = '';
  for (const seg of p.segments || []) {
    const k = document.createElement('div');
    k.style.left = (100 * seg.start / d) + '%';
    k.style.width = Math.max(0.1, 100 * (seg.end - seg.start) / d) + '%';
    k.style.background = KIND_COLORS[seg.kind] || '#999';
    k.title = `${seg.kind} (${seg.arm}): ${seg.start.toFixed(2)} - ${seg.end.toFixed(2)} s`;
    k.dataset.kind = seg.kind;
    k.addEventListener('click', () => { setPlaying(false); setTime(seg.start); });
    kinds.appendChild(k);
  }
  for (const e of p.events) {
    const m = document.createElement('div');
    m.className = e.kind;
    m.style.left = (100 * e.time / d) + '%';
    m.title = `${e.time.toFixed(2)} s: ${e.arm} ${e.kind === 'grasp' ? 'grasps' : 'releases'} ${objectName()}`;
    m.addEventListener('click', () => { setPlaying(false); setTime(e.time); });
    marks.appendChild(m);
  }
  ring.visible = true;
  // Playing, the handles and the roadmap would hide the object: off unless asked back.
  for (const id of ['show-handles', 'show-roadmap']) {
    const box = $(id);
    if (box.checked) { box.checked = false; box.dispatchEvent(new Event('change')); }
  }
  if ($('follow').checked) lookFrom(HOME_CAMERA.clone().sub(HOME_TARGET), 0.5);  // close, from where the robot view looks
  setTime(0);
  status(`plan ${p.problem} (${p.strategy}, seed ${p.seed}): ${p.duration.toFixed(1)} s of motion, ` +
         `${p.stats.grasps} grasps, ${p.stats.grasp_switches} switches; planned in ${p.stats.total_time_s.toFixed(2)} s`);
}
$('show-path').addEventListener('change', (e) => { if (pathLine) pathLine.visible = e.target.checked; });
// To the next (or the last) grasp or release event from the time shown.
function stepEvent(forward) {
  if (!playback || !playback.events.length) return;
  const times = playback.events.map((e) => e.time);
  const t = forward ? times.find((x) => x > time + 1e-3) : [...times].reverse().find((x) => x < time - 1e-3);
  setPlaying(false);
  setTime(t === undefined ? (forward ? playback.duration : 0) : t);
}
$('next-event').addEventListener('click', () => stepEvent(true));
$('prev-event').addEventListener('click', () => stepEvent(false));
$('kind-legend').innerHTML = Object.entries(KIND_COLORS).map(([k, c]) => `<i><span style="background:${c}"></span>${k}</i>`).join('');
// Clicking the holders' band seeks to that time.
$('holders').addEventListener('click', (e) => {
  if (!playback) return;
  const r = $('holders').getBoundingClientRect();
  setPlaying(false);
  setTime(playback.duration * Math.min(Math.max((e.clientX - r.left) / Math.max(r.width, 1), 0), 1));
});

const qa = new THREE.Quaternion(), qb = new THREE.Quaternion();
function lerpPose(object, fa, fb, offset, u) {
  object.position.set(fa[offset] + (fb[offset] - fa[offset]) * u, fa[offset + 1] + (fb[offset + 1] - fa[offset + 1]) * u,
                      fa[offset + 2] + (fb[offset + 2] - fa[offset + 2]) * u);
  qa.set(fa[offset + 4], fa[offset + 5], fa[offset + 6], fa[offset + 3]);
  qb.set(fb[offset + 4], fb[offset + 5], fb[offset + 6], fb[offset + 3]);
  object.quaternion.slerpQuaternions(qa, qb, u);
}

function setTime(t) {
  if (!playback) return;
  const fr = playback.frames, n = fr.time.length;
  time = Math.min(Math.max(t, 0), playback.duration);
  const x = playback.duration > 0 ? time / playback.dt : 0;
  const a = Math.min(Math.floor(x), n - 1), b = Math.min(a + 1, n - 1);
  const u = b > a ? Math.min(Math.max((time - fr.time[a]) / (fr.time[b] - fr.time[a]), 0), 1) : 0;
  linkOrder.forEach((link, i) => { if (link) lerpPose(link, fr.links[a], fr.links[b], 7 * i, u); });
  lerpPose(ring, fr.object[a], fr.object[b], 0, u);
  const h = fr.holder[u > 0 ? b : a];
  const arm = h >= 0 ? playback.arms[h] : null;
  ringMaterial.color.setHex(arm ? holderColor(arm) : FREE_COLOR);
  if ($('follow').checked) follow();
  // Who holds it, and what the other hand does at a take-over (closing on it, letting go).
  const seg = (playback.segments || []).find((x) => time >= x.start - 1e-9 && time <= x.end + 1e-9);
  const doing = { approach: 'approaches', grasp: 'closes on it', release: 'lets go', retreat: 'backs off' };
  const other = seg && doing[seg.kind] && seg.arm !== arm ? `; ${seg.arm} ${doing[seg.kind]}` : '';
  $('holder').textContent = (arm ? `held by ${arm}` : 'resting (nobody holds it)') + other;
  $('clock').textContent = `${time.toFixed(1)} / ${playback.duration.toFixed(1)} s`;
  $('scrub').value = String(Math.round(1000 * time / Math.max(playback.duration, 1e-9)));
  updateJoints();
  redraw();
}

// The camera: it follows the object during playback (keeping its offset), and presets look at
// the object (or the whole robot) from the front, the side or the top.
const HOME_TARGET = new THREE.Vector3(0.42, 0.02, 1.0), HOME_CAMERA = new THREE.Vector3(1.3, -0.85, 1.45);
function follow() {
  if (!ring || !ring.visible) return;
  const shift = ring.position.clone().sub(orbit.target);
  orbit.target.add(shift);
  camera.position.add(shift);
}
function lookFrom(direction, distance) {
  const target = ring && ring.visible ? ring.position.clone() : HOME_TARGET.clone();
  orbit.target.copy(target);
  camera.position.copy(target).add(direction.clone().normalize().multiplyScalar(distance));
  orbit.update();
  redraw();
}
const VIEWS = {
  front: () => lookFrom(new THREE.Vector3(1, 0, 0.15), 0.45),
  side: () => lookFrom(new THREE.Vector3(0, -1, 0.15), 0.45),
  top: () => lookFrom(new THREE.Vector3(0.05, 0, 1), 0.5),
  robot: () => { orbit.target.copy(HOME_TARGET); camera.position.copy(HOME_CAMERA); orbit.update(); redraw(); },
};
for (const [name, fn] of Object.entries(VIEWS)) $('view-' + name).addEventListener('click', fn);

function setPlaying(on) {
  playing = on && !!playback;
  if (playing && time >= playback.duration) setTime(0);
  $('play').textContent = playing ? 'pause' : 'play';
}
$('play').addEventListener('click', () => setPlaying(!playing));
$('scrub').addEventListener('input', (e) => {
  setPlaying(false);
  if (playback) setTime(playback.duration * Number(e.target.value) / 1000);
});

// ---------------------------------------------------------------- handles (online)
let transforms = [], handles = [], checkTimer = null, collisionShown = false, editing = 0;
function makeHandles(ringGeometry) {
  for (const [name, color] of [['start', 0x2bb673], ['goal', 0x3b82f6]]) {
    const material = new THREE.MeshStandardMaterial({ color, transparent: true, opacity: 0.55 });
    const m = new THREE.Mesh(ringGeometry, material);
    m.name = 'handle:' + name;
    m.userData = { color, valid: true, label: name };
    scene3.add(m);
    const tc = new TransformControls(camera, renderer.domElement);
    tc.setSize(0.6);
    tc.attach(m);
    tc.addEventListener('dragging-changed', (e) => { orbit.enabled = !e.value; });
    tc.addEventListener('objectChange', () => scheduleCheck());
    tc.addEventListener('change', redraw);
    scene3.add(tc.getHelper ? tc.getHelper() : tc);
    transforms.push(tc);
    handles.push(m);
  }
  editHandle(0);
  redraw();
}
// One handle's arrows at a time: start and goal at the same pose would otherwise move together.
function editHandle(i) {
  editing = i;
  const shown = $('show-handles').checked;
  transforms.forEach((tc, k) => {
    tc.enabled = shown && k === i;
    (tc.getHelper ? tc.getHelper() : tc).visible = shown && k === i;
  });
  $('edit-start').classList.toggle('active', i === 0);
  $('edit-goal').classList.toggle('active', i === 1);
}
$('edit-start').addEventListener('click', () => editHandle(0));
$('edit-goal').addEventListener('click', () => editHandle(1));
function scheduleCheck() {
  clearTimeout(checkTimer);
  checkTimer = setTimeout(checkHandles, 80);
}
async function checkHandles() {
  for (const h of handles) {
    try {
      const r = await api('/api/check', { pose: poseOf(h) });
      h.userData.valid = r.valid;
      h.userData.contact = r.contact;
      h.material.color.setHex(r.valid ? h.userData.color : 0xff1a1a);
      redraw();
    } catch (e) { status('check: ' + e.message, true); }
  }
  const bad = handles.filter((h) => !h.userData.valid);
  if (bad.length) {
    status(bad.map((h) => `${h.userData.label} collides with ${h.userData.contact}`).join('\n'), true);
    collisionShown = true;
  } else if (collisionShown) {
    status('start and goal are free');
    collisionShown = false;
  }
}
function setHandles(start, goal) {
  setPose(handles[0], start);
  setPose(handles[1], goal);
  redraw();
  return checkHandles();
}
function setMode(mode) { for (const tc of transforms) tc.setMode(mode); }
$('mode-translate').addEventListener('click', () => setMode('translate'));
$('mode-rotate').addEventListener('click', () => setMode('rotate'));
window.addEventListener('keydown', (e) => {
  if (e.target.tagName === 'INPUT' || e.target.tagName === 'SELECT') return;
  if (e.key === 't') setMode('translate');
  if (e.key === 'r') setMode('rotate');
  if (e.key === '1') editHandle(0);
  if (e.key === '2') editHandle(1);
  if (e.key === ' ') { e.preventDefault(); setPlaying(!playing); }
  if (e.key === 'n') stepEvent(true);
  if (e.key === 'p') stepEvent(false);
});
$('show-handles').addEventListener('change', (e) => {
  for (const h of handles) h.visible = e.target.checked;
  editHandle(editing);
});

let problems = [], handlesMoved = false;
function chosenProblem() { return problems.find((p) => p.name === $('problem').value); }

async function busy(button, what, fn) {
  const buttons = ['grow', 'save', 'plan', 'delete-vertex'].map($);
  buttons.forEach((b) => { b.disabled = true; });
  status(what + '...');
  try { await fn(); } catch (e) { status(`${what}: ${e.message}`, true); } finally { buttons.forEach((b) => { b.disabled = false; }); }
}

$('grow').addEventListener('click', () => busy($('grow'), 'growing the roadmap', async () => {
  const r = await api('/api/grow', { start: poseOf(handles[0]), goal: poseOf(handles[1]) });
  $('show-roadmap').checked = true;
  drawRoadmap(r.roadmap);
  window.tangle.lastGrow = r;
  if (r.vertices_added > 0 || r.edges_added > 0) $('undo').disabled = false;
  status(`grow: ${r.added ? 'added' : 'discarded'} (+${r.vertices_added} vertices, +${r.edges_added} edges, ${r.time_s.toFixed(2)} s); ` +
         `${r.connected ? 'start and goal linked' : 'NOT linked'}; ${componentsText(r.components)}${r.note ? '\n' + r.note : ''}`);
}));
$('save').addEventListener('click', () => busy($('save'), 'saving the roadmap', async () => {
  const r = await api('/api/save', {});
  status(`saved ${r.vertices} vertices, ${r.edges} edges, ${componentsText(r.components)} to ${r.file}`);
}));
// The seed and strategy fields, checked before anything is sent.
function planSettings() {
  const seed = Number($('seed').value);
  if (!Number.isInteger(seed) || seed < 1 || seed > 4294967295) throw new Error(`seed: ${$('seed').value} is not a whole number from 1 to 4294967295`);
  return { seed, strategy: $('strategy').value };
}
// While a plan runs: what it does now and for how long (GET /api/plan/progress), and Cancel.
let progressTimer = null;
function watchPlanning(on) {
  $('cancel').hidden = !on;
  $('cancel').disabled = false;
  clearInterval(progressTimer);
  progressTimer = null;
  if (!on) return;
  const t0 = performance.now();
  progressTimer = setInterval(async () => {
    let p;
    try { p = await api('/api/plan/progress'); } catch { return; }
    if (!progressTimer) return;  // finished meanwhile
    const waited = ((performance.now() - t0) / 1000).toFixed(1);
    window.tangle.lastProgress = p;
    status(p.running ? `planning ${p.problem} (${p.elapsed_s.toFixed(1)} s, ${p.lines} steps): ${p.stage}`
      : `waiting for the server (${waited} s${p.queued ? `, ${p.queued} plans ahead` : ''})...`);
  }, 300);
}
$('cancel').addEventListener('click', async () => {
  $('cancel').disabled = true;
  try { await api('/api/plan/cancel', {}); } catch (e) { status(`cancel: ${e.message}`, true); }
});
$('plan').addEventListener('click', () => busy($('plan'), 'planning', async () => {
  const p = chosenProblem();
  const body = { ...(!handlesMoved && p ? { problem: p.name } : { start: poseOf(handles[0]), goal: poseOf(handles[1]) }), ...planSettings() };
  const t0 = performance.now();
  let r;
  watchPlanning(true);
  try {
    r = await api('/api/plan', body);
    $('why').textContent = r.explain || 'the server said nothing about its attempts';  // also when no plan came of them
    if (r.status !== 'success' && !r.playback) throw new Error(`${r.status}: ${r.reason}`);
  } catch (e) {
    clearPlayback();
    throw e;
  } finally {
    watchPlanning(false);
  }
  loadPlayback(r.playback);
  window.tangle.lastPlan = r.plan;
  showPlanJoints(jointsFromPlan(r.plan), r.plan.robot_pose);
  window.tangle.lastAnswer = { status: r.status, valid: r.valid, seed: r.seed, strategy: r.strategy, waited_s: (performance.now() - t0) / 1000 };
  // The independent validator's verdict, and the whole wait next to the planner's own time.
  const waited = ((performance.now() - t0) / 1000).toFixed(1);
  if (!r.valid) {
    status(`the validator REJECTS this plan (${r.violations.length} violations): ` +
           r.violations.slice(0, 5).map((v) => v.kind + ' at ' + v.time.toFixed(2) + ' s: ' + v.message).join('; '), true);
  } else {
    status(`${$('status').textContent}\nvalidated: valid (${r.states_checked} states checked in ${r.validation_time_s.toFixed(2)} s); ` +
           `the answer took ${waited} s`);
  }
  setPlaying(true);
}));
$('open').addEventListener('change', async (e) => {
  const file = e.target.files[0];
  if (!file) return;
  await busy($('plan'), 'opening ' + file.name, async () => {
    let plan;
    try { plan = JSON.parse(await file.text()); } catch { throw new Error('not a JSON file'); }
    loadPlayback(await api('/api/playback', plan));
    showPlanJoints(jointsFromPlan(plan), plan.robot_pose);
    // The plan's problem in the list, and its start and goal on the handles.
    const known = problems.find((p) => p.name === plan.problem);
    if (known) {
      $('problem').value = known.name;
      await setHandles(known.start, known.goal);
      handlesMoved = false;
      loadPlayback(playback);  // the status line says what plays, not the handle check
    }
    setPlaying(true);
  });
});

// ---------------------------------------------------------------- joints: readout and sliders
// The readout shows the robot's joint values at the time shown (from the plan's waypoints);
// moving a slider poses the robot there instead (the server's forward kinematics) until the
// time is changed again.
let jointsData = null, robotPose = null, sliders = [], fkPending = null;
function jointsFromPlan(plan) {
  if (!plan || !Array.isArray(plan.segments) || !Array.isArray(plan.variables)) return null;
  const t = [], q = [];
  for (const s of plan.segments) for (const w of s.waypoints || []) { t.push(w.time); q.push(w.q); }
  return { variables: plan.variables, time: t, q };
}
function showPlanJoints(joints, pose) {
  jointsData = joints;
  // the plan's {position, orientation [w, x, y, z]} as the API's [x, y, z, qw, qx, qy, qz]
  robotPose = pose && pose.position && pose.orientation ? [...pose.position, ...pose.orientation] : null;
  updateJoints();
}
function buildJointSliders(variables) {
  const box = $('joints');
  box.innerHTML = '';
  sliders = variables.map((v) => {
    const row = document.createElement('div');
    row.className = 'joint';
    const name = document.createElement('span'), value = document.createElement('span'), input = document.createElement('input');
    name.textContent = name.title = v.name;
    value.className = 'value';
    input.type = 'range';
    const lo = v.lower ?? -Math.PI, hi = v.upper ?? Math.PI;
    Object.assign(input, { min: lo, max: hi, step: (hi - lo) / 1000 });
    input.value = v.value;
    input.disabled = !!offline;  // no server to pose the robot
    input.title = offline ? 'the offline report shows the values only' : `${lo.toFixed(3)} .. ${hi.toFixed(3)}`;
    value.textContent = Number(v.value).toFixed(3);
    const slider = { name: v.name, input, value, shown: Number(v.value) };
    input.addEventListener('input', () => { slider.shown = Number(input.value); value.textContent = slider.shown.toFixed(3); poseFromSliders(); });
    row.append(name, input, value);
    box.appendChild(row);
    return slider;
  });
}
// The plan's joint values at `time`, interpolated between its waypoints, onto the sliders.
function updateJoints() {
  if (!jointsData || !sliders.length || !$('joints-panel').open) return;
  const t = jointsData.time;
  let lo = 0, hi = t.length - 1;
  while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (t[mid] <= time) lo = mid; else hi = mid; }
  const u = t[hi] > t[lo] ? Math.min(Math.max((time - t[lo]) / (t[hi] - t[lo]), 0), 1) : 0;
  const index = new Map(jointsData.variables.map((n, i) => [n, i]));
  for (const s of sliders) {
    const i = index.get(s.name);
    if (i === undefined) continue;
    const x = jointsData.q[lo][i] + (jointsData.q[hi][i] - jointsData.q[lo][i]) * u;
    s.input.value = x;
    s.shown = x;
    s.value.textContent = x.toFixed(3);
  }
  $('joints-note').textContent = `(the plan at ${time.toFixed(2)} s)`;
}
$('joints-panel').addEventListener('toggle', updateJoints);
function poseFromSliders() {
  setPlaying(false);
  $('joints-note').textContent = '(the sliders: seek or play to return to the plan)';
  clearTimeout(fkPending);
  fkPending = setTimeout(async () => {
    try {
      const r = await api('/api/fk', { q: sliders.map((s) => s.shown), ...(robotPose ? { robot_pose: robotPose } : {}) });
      for (const [name, pose] of Object.entries(r.links)) { const link = robotLinks.get(name); if (link) setPose(link, pose); }
      redraw();
    } catch (e) { status(`joint sliders: ${e.message}`, true); }
  }, 30);
}

// ---------------------------------------------------------------- the loop
let last = performance.now(), frameCount = 0, renderCount = 0;
function loop(now) {
  const dt = (now - last) / 1000;
  last = now;
  if (playing && playback) {
    setTime(time + dt * Number($('speed').value));
    if (time >= playback.duration) setPlaying(false);
  }
  if (orbit.update()) dirty = true;
  if (dirty) {
    dirty = false;
    updateHalo();
    renderer.render(scene3, camera);
    ++renderCount;
  }
  ++frameCount;
  requestAnimationFrame(loop);
}

// ---------------------------------------------------------------- hooks for tests and people
const projected = new THREE.Vector3();
window.tangle = {
  ready: false,
  lastGrow: null,
  lastPlan: null,
  get frameCount() { return frameCount; },
  get renderCount() { return renderCount; },
  // The object's diameter on screen [px] and whether its halo shows.
  halo() { updateHalo(); return { pixels: ring && ring.visible ? objectPixels() : null, shown: !!halo && halo.visible }; },
  // Roadmap editing: the vertex selected (or null), select one by index, where vertex i is drawn.
  get selectedVertex() { return selected; },
  selectVertex(i) { selectVertex(i); },
  vertexOnScreen(i) { const p = roadmapData.vertices[i]; return this.project(p[0], p[1], p[2]); },
  state() {
    return {
      time, playing, duration: playback ? playback.duration : 0,
      object: ring && ring.visible ? poseOf(ring) : null,
      holder: $('holder').textContent,
      roadmap: roadmapData ? { vertices: roadmapData.vertices.length, edges: roadmapData.edges.length, components: roadmapData.component_sizes } : null,
      handles: handles.map((h) => ({ pose: poseOf(h), valid: h.userData.valid })),
      status: $('status').textContent,
      camera: [camera.position.x, camera.position.y, camera.position.z],
      target: [orbit.target.x, orbit.target.y, orbit.target.z],
    };
  },
  // The arms' labels and the colours their links are drawn in.
  arms() {
    return (sceneData?.robot.arms || []).map((a) => {
      const label = scene3.getObjectByName('label:' + a.name);
      const link = robotLinks.get(a.links[0]);
      return { name: a.name, labelled: !!label, color: link && link.children[0] ? link.children[0].material.color.getHex() : null };
    });
  },
  setTime(t) { setPlaying(false); setTime(t); },
  // The camera `distance` from a world point, looking at it from the front (+x) and a bit above.
  lookAt(x, y, z, distance) {
    $('follow').checked = false;
    orbit.target.set(x, y, z);
    camera.position.set(x + distance, y - 0.25 * distance, z + 0.35 * distance);
    orbit.update();
    redraw();
  },
  // The joint readout: name -> value shown.
  joints() { return Object.fromEntries(sliders.map((s) => [s.name, s.shown])); },
  play() { setPlaying(true); },
  pause() { setPlaying(false); },
  setHandles(start, goal) { handlesMoved = true; return setHandles(start, goal); },
  // The axis of handle i's gizmo under the pointer ('X', 'Y', 'Z', ... or null).
  hoveredAxis(i) { return transforms[i] ? transforms[i].axis : null; },
  // Where a world point lands on the canvas, in CSS pixels.
  project(x, y, z) {
    projected.set(x, y, z).project(camera);
    const r = renderer.domElement.getBoundingClientRect();
    return { x: r.left + (projected.x + 1) / 2 * r.width, y: r.top + (1 - projected.y) / 2 * r.height };
  },
  // The rendered colour at a world point, [r, g, b] in 0..255.
  pixelAt(x, y, z) {
    renderer.render(scene3, camera);
    projected.set(x, y, z).project(camera);
    const gl = renderer.getContext(), w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
    const px = Math.round((projected.x + 1) / 2 * w), py = Math.round((projected.y + 1) / 2 * h);
    const out = new Uint8Array(4);
    gl.readPixels(px, py, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, out);
    return [out[0], out[1], out[2]];
  },
  // The rendered colour at a point of the canvas given as fractions of its width and height
  // from the top left.
  pixelAtScreen(u, v) {
    renderer.render(scene3, camera);
    const gl = renderer.getContext(), out = new Uint8Array(4);
    gl.readPixels(Math.round(u * (gl.drawingBufferWidth - 1)), Math.round((1 - v) * (gl.drawingBufferHeight - 1)), 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, out);
    return [out[0], out[1], out[2]];
  },
  // A point given in an obstacle's (or a robot link's) frame, in the world.
  worldPoint(name, x, y, z) {
    const o = scene3.getObjectByName('obstacle:' + name) || scene3.getObjectByName('link:' + name);
    if (!o) return null;
    o.updateMatrixWorld(true);
    const p = o.localToWorld(new THREE.Vector3(x, y, z));
    return [p.x, p.y, p.z];
  },
  background: [0xee, 0xf1, 0xf4],
};

async function start() {
  requestAnimationFrame(loop);
  if (offline) {
    for (const el of document.querySelectorAll('.online-only')) el.classList.add('hidden');
    buildScene(offline.scene);
    if (offline.roadmap) drawRoadmap(offline.roadmap);
    else $('show-roadmap').parentElement.style.display = 'none';
    buildJointSliders(offline.scene.robot.variables || []);
    if (offline.playback) loadPlayback(offline.playback);
    if (offline.joints) showPlanJoints(offline.joints, null);
    window.tangle.ready = true;
    return;
  }
  const [sceneJson, roadmap, list] = await Promise.all([api('/api/scene'), api('/api/roadmap'), api('/api/problems')]);
  const ringGeometry = buildScene(sceneJson);
  buildJointSliders(sceneJson.robot.variables || []);
  drawRoadmap(roadmap);
  makeHandles(ringGeometry);
  problems = list;
  for (const p of problems) {
    const o = document.createElement('option');
    o.value = o.textContent = p.name;
    $('problem').appendChild(o);
  }
  const choose = async () => {
    const p = chosenProblem();
    if (!p) return;
    await setHandles(p.start, p.goal);
    handlesMoved = false;
  };
  $('problem').addEventListener('change', choose);
  for (const tc of transforms) tc.addEventListener('mouseDown', () => { handlesMoved = true; });
  await choose();
  status(`scene ${sceneJson.name}: roadmap ${roadmap.vertices.length} vertices, ${roadmap.edges.length} edges, ` +
         `${componentsText(roadmap.component_sizes)}. Drag the start (green) and goal (blue) rings; Grow, Save, Plan.`);
  window.tangle.ready = true;
}

start().catch((e) => { status('could not load: ' + e.message, true); console.error(e); });
