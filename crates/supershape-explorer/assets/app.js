// The Shape Explorer page: controls built from the server's schema, a three.js view of solids,
// an SVG view of curves, nine variations at a click, history, a gallery, exports and fitting
// a dropped point cloud. The server does all the geometry; this file only draws and asks.
import * as THREE from 'three';

const $ = (id) => document.getElementById(id);
const BACKGROUND = 0xf4f1ec;
const THUMB_RESOLUTION = 40;

const state = {
  schema: [],        // [{kind, dimension, params}]
  spec: null,        // the current shape (flat JSON: the library's shape description, filled)
  code: null,        // its code, when it has one
  history: [],       // specs, oldest first
  at: -1,            // index of the current spec in history
  seed: 1,           // variation seed, advanced at every click
  cloud: null,       // THREE.Points of a fitted cloud
  parts: [],         // THREE.Mesh of each part of an abstracted cloud
  outline: null,     // a fitted outline's points, [x0, y0, x1, …] about its centre
  renders: 0,        // completed main-view updates (the browser test waits on it)
};

// ---------------------------------------------------------------- server calls

async function api(path, body, binary = false) {
  const response = await fetch(path, { method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify(body) });
  if (!response.ok) {
    let message = `${response.status} ${response.statusText}`;
    try { message = (await response.json()).error || message; } catch { /* not JSON */ }
    throw new Error(message);
  }
  return binary ? response : response.json();
}

/// A BufferGeometry from the server's binary mesh (see `mesh_bytes` in api.rs).
function geometryFrom(buffer) {
  const magic = String.fromCharCode(...new Uint8Array(buffer, 0, 4));
  if (magic !== 'SSM1') throw new Error('not a supershape mesh');
  const view = new DataView(buffer);
  const v = view.getUint32(4, true), t = view.getUint32(8, true);
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(buffer, 12, 3 * v), 3));
  geometry.setAttribute('normal', new THREE.BufferAttribute(new Float32Array(buffer, 12 + 12 * v, 3 * v), 3));
  geometry.setIndex(new THREE.BufferAttribute(new Uint32Array(buffer, 12 + 24 * v, 3 * t), 1));
  geometry.computeBoundingSphere();
  return geometry;
}

async function fetchMesh(spec, resolution) {
  const started = performance.now();
  const response = await api('/api/mesh', { shape: spec, resolution }, true);
  const geometry = geometryFrom(await response.arrayBuffer());
  return {
    geometry,
    code: response.headers.get('x-shape-code'),
    serverMs: Number(response.headers.get('x-server-ms')),
    triangles: Number(response.headers.get('x-triangles')),
    totalMs: performance.now() - started,
  };
}

const schemaOf = (kind) => state.schema.find((k) => k.kind === kind);
const defaultSpec = (kind) => ({ kind, ...Object.fromEntries(schemaOf(kind).params.map((p) => [p.name, structuredClone(p.default)])) });
const isCurve = (spec) => schemaOf(spec.kind).dimension === 2;

// ---------------------------------------------------------------- 3D view

const canvas = $('view');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
const scene = new THREE.Scene();
scene.background = new THREE.Color(BACKGROUND);
const camera = new THREE.PerspectiveCamera(35, 1, 0.01, 1000);
camera.up.set(0, 0, 1); // the library's z is up
camera.position.set(4, -6, 3.5);
const controls = new THREE.OrbitControls(camera, canvas);
controls.enableDamping = false;
controls.addEventListener('change', draw);
scene.add(new THREE.HemisphereLight(0xffffff, 0x8a7a6a, 2.0));
const keyLight = new THREE.DirectionalLight(0xffffff, 2.2);
camera.add(keyLight);
keyLight.position.set(1, 2, 1);
scene.add(camera);
const material = new THREE.MeshStandardMaterial({ color: 0xd4945a, roughness: 0.5, metalness: 0.05, side: THREE.DoubleSide });
const mesh = new THREE.Mesh(new THREE.BufferGeometry(), material);
scene.add(mesh);

function draw() { renderer.render(scene, camera); }

function resize() {
  const { clientWidth: w, clientHeight: h } = canvas.parentElement;
  renderer.setSize(w, h, false);
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
  draw();
}
new ResizeObserver(resize).observe(canvas.parentElement);

/// Points the camera at a bounding sphere, keeping its direction.
function frame(sphere, cam = camera, target = controls.target) {
  const distance = (sphere.radius / Math.sin((cam.fov * Math.PI) / 360)) * 1.15;
  const direction = cam.position.clone().sub(target).normalize();
  target.copy(sphere.center);
  cam.position.copy(sphere.center).add(direction.multiplyScalar(distance || 1));
  cam.near = distance / 100; cam.far = distance * 100;
  cam.updateProjectionMatrix();
  if (cam === camera) controls.update();
}

// ---------------------------------------------------------------- 2D view

/// Shows the flat view (curves) or the 3D one; `hidden` is an attribute on SVG elements.
function showView(flat) {
  canvas.toggleAttribute('hidden', flat);
  $('view2d').toggleAttribute('hidden', !flat);
  document.querySelectorAll('.solid-only').forEach((e) => e.toggleAttribute('hidden', flat));
}

/// The box, in the y-down frame of SVG and canvases, that shows a flat [x0, y0, x1, …] polyline
/// with a margin; `extent` is its larger side before the margin.
function curveFrame(points) {
  let [x0, y0, x1, y1] = [Infinity, Infinity, -Infinity, -Infinity];
  for (let i = 0; i < points.length; i += 2) {
    x0 = Math.min(x0, points[i]); x1 = Math.max(x1, points[i]);
    y0 = Math.min(y0, points[i + 1]); y1 = Math.max(y1, points[i + 1]);
  }
  const extent = Math.max(x1 - x0, y1 - y0, 1e-9), m = 0.08 * extent;
  return { x: x0 - m, y: -y1 - m, w: x1 - x0 + 2 * m, h: y1 - y0 + 2 * m, extent };
}

/// Draws a flat polyline into an SVG element, y up, fitted with a margin, over faint axes.
function drawCurve(svg, points, closed, handles = []) {
  const { x, y, w, h, extent } = curveFrame(points);
  svg.setAttribute('viewBox', `${x} ${y} ${w} ${h}`);
  svg.setAttribute('preserveAspectRatio', 'xMidYMid meet');
  let d = '';
  for (let i = 0; i < points.length; i += 2) d += `${i ? 'L' : 'M'}${points[i].toFixed(5)} ${(-points[i + 1]).toFixed(5)}`;
  if (closed) d += 'Z';
  const axes = `<path d="M${x} 0H${x + w}M0 ${y}V${y + h}" stroke="#ddd" stroke-width="${extent / 400}"/>`;
  // A fitted outline's own points over the curve.
  let dots = '';
  if (state.outline) {
    for (let i = 0; i < state.outline.length; i += 2) dots += `M${state.outline[i].toFixed(5)} ${(-state.outline[i + 1]).toFixed(5)}h0`;
  }
  const outline = dots ? `<path class="outline-points" d="${dots}" stroke="#1f4e8c" stroke-width="${extent / 120}" stroke-linecap="round"/>` : '';
  // A C-point curve's C-points: handles to drag along the curve.
  const knobs = handles.map(([hx, hy], k) => `<circle class="cpoint-handle" data-index="${k}" cx="${hx}" cy="${-hy}" r="${extent / 45}"><title>C-point ${k + 1}: drag to move it around the curve</title></circle>`).join('');
  svg.innerHTML = `${axes}<path d="${d}" fill="${closed ? '#f2c9a0' : 'none'}" fill-rule="evenodd" stroke="#8a4b14" stroke-width="${extent / 250}" stroke-linejoin="round"/>${outline}${knobs}`;
}

/// Dragging a C-point handle moves its angle to the pointer's polar angle, kept between its
/// neighbours (angles increase; a closed curve's C-points stay within one turn). The view is
/// redrawn while dragging and the history records the release.
function dragCPoints(svg) {
  let dragging = null;
  const angleAt = (event) => {
    const p = new DOMPoint(event.clientX, event.clientY).matrixTransform(svg.getScreenCTM().inverse());
    return Math.atan2(-p.y, p.x) * 180 / Math.PI;
  };
  svg.addEventListener('pointerdown', (event) => {
    const handle = event.target.closest('.cpoint-handle');
    if (!handle || state.spec.kind !== 'cpoints') return;
    dragging = Number(handle.dataset.index);
    svg.setPointerCapture(event.pointerId);
    event.preventDefault();
  });
  svg.addEventListener('pointermove', (event) => {
    if (dragging === null) return;
    const points = state.spec.cpoints, k = dragging, n = points.length;
    const closed = state.spec.closure !== 'open';
    const current = points[k].angle;
    // The pointer's angle nearest the C-point's (angles are not taken mod 360).
    let angle = angleAt(event);
    angle += 360 * Math.round((current - angle) / 360);
    const gap = 0.5;
    const below = k > 0 ? points[k - 1].angle : (closed && n > 1 ? points[n - 1].angle - 360 : -Infinity);
    const above = k + 1 < n ? points[k + 1].angle : (closed && n > 1 ? points[0].angle + 360 : Infinity);
    angle = tidy(Math.min(Math.max(angle, below + gap), above - gap));
    if (angle === current) return;
    points[k].angle = angle;
    showControls();
    changed(false);
  });
  const release = () => { if (dragging !== null) { dragging = null; changed(true); } };
  svg.addEventListener('pointerup', release);
  svg.addEventListener('pointercancel', release);
}

// ---------------------------------------------------------------- controls

/// Slider position (0…1000) ↔ value, linear or logarithmic over [min, max].
const toSlider = (p, x) => (p.log ? Math.log(Math.max(x, p.min) / p.min) / Math.log(p.max / p.min) : (x - p.min) / (p.max - p.min)) * 1000;
const fromSlider = (p, s) => { const t = s / 1000; return p.log ? p.min * Math.pow(p.max / p.min, t) : p.min + t * (p.max - p.min); };
const tidy = (x) => Number(x.toPrecision(4));

/// Reads and writes a value inside the spec by path, e.g. ['r1', 'n2'] or ['scale', 0].
const getPath = (spec, path) => path.reduce((v, k) => v[k], spec);
function setPath(spec, path, value) {
  const last = path[path.length - 1];
  path.slice(0, -1).reduce((v, k) => v[k], spec)[last] = value;
}

/// Listens on a control of `row` — for the kind it was built for only: a focused control that
/// is removed as the kind changes still fires `change`, and must not edit the new kind's spec.
function on(row, element, event, handler) {
  const kind = state.spec.kind;
  element.addEventListener(event, (e) => { if (row.isConnected && state.spec.kind === kind) handler(e); });
}

/// A control row: the name, then `inputs` (HTML, ids from `id`), then for an optional
/// parameter a check box that sets or clears it to `whenSet()`. `display(value)` shows a value;
/// the row's `show()` re-reads the spec.
function paramRow(param, path, label, inputs, whenSet, display) {
  const row = document.createElement('div');
  row.className = 'param';
  const id = 'param-' + path.join('-');
  row.innerHTML = `<span class="name" title="${param.help}">${label}</span>${inputs(id)}`;
  const toggle = param.optional ? Object.assign(document.createElement('input'), { type: 'checkbox', id: `${id}-on`, title: 'set' }) : null;
  if (toggle) {
    row.children[0].prepend(toggle);
    on(row, toggle, 'change', () => { setPath(state.spec, path, toggle.checked ? whenSet() : null); row.show(); changed(true); });
  }
  row.show = () => {
    const value = getPath(state.spec, path);
    row.classList.toggle('off', value === null);
    if (toggle) toggle.checked = value !== null;
    display(value);
  };
  return row;
}

function numberControl(param, path, label) {
  let range, number;
  const row = paramRow(param, path, label,
    (id) => `<input type="range" id="${id}-range" min="0" max="1000" step="1"><input type="number" id="${id}" step="any">`,
    () => (param.log ? Math.sqrt(param.min * param.max) : (param.min + param.max) / 2),
    (value) => {
      const shown = value ?? param.min;
      if (document.activeElement !== number) number.value = Math.abs(shown) < 1e-12 ? 0 : Number(shown.toPrecision(7));
      range.value = toSlider(param, shown);
    });
  [, range, number] = row.children;
  on(row, range, 'input', () => { setPath(state.spec, path, tidy(fromSlider(param, Number(range.value)))); row.show(); changed(false); });
  on(row, range, 'change', () => changed(true));
  on(row, number, 'change', () => {
    const x = Number(number.value);
    if (number.value.trim() !== '' && Number.isFinite(x)) { setPath(state.spec, path, x); row.show(); changed(true); }
  });
  return row;
}

function symmetryControl(param, path, label) {
  let range, text;
  const row = paramRow(param, path, label,
    (id) => `<input type="range" id="${id}-range" min="0" max="24" step="1"><input type="text" id="${id}" title="an integer, p/q or a decimal">`,
    () => getPath(state.spec, [...path.slice(0, -1), 'm']),
    (value) => {
      if (document.activeElement !== text) text.value = value ?? '';
      const [p, q] = String(value ?? '0').split('/').map(Number);
      range.value = Math.round(p / (q || 1));
    });
  [, range, text] = row.children;
  on(row, range, 'input', () => { setPath(state.spec, path, String(range.value)); row.show(); changed(false); });
  on(row, range, 'change', () => changed(true));
  on(row, text, 'change', () => { setPath(state.spec, path, text.value.trim() || null); row.show(); changed(true); });
  return row;
}

/// A list of reals (a polynomial's coefficients) typed as `c0, c1, …`.
function numbersControl(param, path, label) {
  let text;
  const row = paramRow(param, path, label,
    (id) => `<input type="text" id="${id}" title="numbers separated by commas, lowest degree first">`,
    () => param.default,
    (value) => { if (document.activeElement !== text) text.value = (value ?? []).join(', '); });
  [, text] = row.children;
  on(row, text, 'change', () => {
    const values = text.value.split(',').map((t) => t.trim()).filter((t) => t !== '').map(Number);
    const valid = values.length > 0 && values.every(Number.isFinite);
    text.classList.toggle('invalid', !valid);
    if (valid) { setPath(state.spec, path, values); row.show(); changed(true); }
  });
  return row;
}

function choiceControl(param, path) {
  const row = document.createElement('div');
  row.className = 'param';
  row.innerHTML = `<span class="name" title="${param.help}">${param.name}</span><select id="param-${path.join('-')}">${param.choices.map((c) => `<option>${c}</option>`).join('')}</select>`;
  const select = row.children[1];
  // A choice (a helix for a line, a spiral) changes the extent: frame the shape anew.
  on(row, select, 'change', () => { setPath(state.spec, path, select.value); showControls(); changed(true, { reframe: true }); });
  row.show = () => { select.value = getPath(state.spec, path); };
  return row;
}

const VECTOR_LABELS = { scale: ['a1', 'a2', 'a3'], translation: ['x', 'y', 'z'], euler_zyx_deg: ['z°', 'y°', 'x°'] };

/// The controls of every parameter of the current kind.
function buildControls() {
  const form = $('params');
  form.innerHTML = '';
  const rows = [];
  const add = (parent, row) => { parent.append(row); rows.push(row); };
  const control = (parent, p, path, label) => {
    const row = p.type === 'number' ? numberControl(p, path, label)
      : p.type === 'symmetry' ? symmetryControl(p, path, label)
      : p.type === 'numbers' ? numbersControl(p, path, label)
      : p.type === 'choice' ? choiceControl(p, path) : null;
    if (!row) return;
    if (p.when) {
      // Shown only while the choice it depends on (a modulation) has one of its words.
      const [on, words] = p.when;
      const show = row.show;
      row.show = () => { show(); row.hidden = !words.includes(getPath(state.spec, [...path.slice(0, -1), on])); };
    }
    add(parent, row);
  };
  for (const p of schemaOf(state.spec.kind).params) {
    if (p.type === 'cpoints') {
      cpointControls(form, [p.name], p.help, control);
    } else if (p.type === 'vec3' || p.type === 'factor') {
      const set = document.createElement('fieldset');
      set.innerHTML = `<legend title="${p.help}">${p.name}</legend>`;
      form.append(set);
      if (p.type === 'factor' && p.optional) {
        // An optional factor (a sweep's end): a check box sets it (from the start) or clears it.
        const toggle = Object.assign(document.createElement('input'), { type: 'checkbox', id: `param-${p.name}-on`, title: 'set', checked: state.spec[p.name] !== null });
        const first = schemaOf(state.spec.kind).params.find((q) => q.type === 'factor').name;
        toggle.addEventListener('change', () => { state.spec[p.name] = toggle.checked ? structuredClone(state.spec[first]) : null; buildControls(); changed(true); });
        set.querySelector('legend').prepend(toggle);
        if (state.spec[p.name] === null) continue;
      }
      if (p.type === 'vec3') {
        const labels = VECTOR_LABELS[p.name] || ['0', '1', '2'];
        [0, 1, 2].forEach((i) => control(set, { ...p, type: 'number' }, [p.name, i], labels[i]));
      } else {
        set.querySelector('legend').append(factorKindSelect(p.name));
        if (state.spec[p.name].kind === 'cpoints') {
          const cpointSchema = schemaOf('cpoints').params;
          for (const q of cpointSchema) {
            if (q.type === 'cpoints') cpointControls(set, [p.name, q.name], q.help, control);
            else if (q.name !== 'closure') control(set, q, [p.name, q.name], q.name);
          }
        } else {
          for (const part of state.factorParams) control(set, part, [p.name, part.name], part.name);
        }
      }
    } else {
      control(form, p, [p.name], p.name);
    }
  }
  state.rows = rows;
  showControls();
}

function showControls() { state.rows.forEach((row) => row.show()); }

/// Superformula parameters a C-point does not hold (a C-point curve has no modulation or turns);
/// its one function pair is edited once for all C-points ([`PAIR_KEYS`]).
const NOT_IN_CPOINTS = ['modulation', 'factor', 'k', 'phase', 'growth', 'turns'];
const PAIR_KEYS = ['functions', 'modulus', 'pair_n', 'poly1', 'poly2'];

/// The C-point list at `path`: first the function pair every C-point shares (edited on the
/// first, copied to the others by `syncPairs`), then one fieldset per C-point (its angle and
/// superformula parameters, a remove button), then a button that adds a C-point in the middle
/// of the widest gap.
function cpointControls(parent, path, help, control) {
  const points = getPath(state.spec, path);
  const id = path.join('-');
  const pair = document.createElement('fieldset');
  pair.className = 'cpoint-pair';
  pair.innerHTML = `<legend title="the functions in place of (cos, sin), the same at every C-point">function pair</legend>`;
  parent.append(pair);
  for (const part of state.factorParams) if (PAIR_KEYS.includes(part.name)) control(pair, part, [...path, 0, part.name], part.name);
  points.forEach((_, k) => {
    const set = document.createElement('fieldset');
    set.className = 'cpoint';
    set.innerHTML = `<legend title="${help}">C-point ${k + 1}</legend>`;
    if (points.length > 1) {
      const remove = Object.assign(document.createElement('button'), { type: 'button', textContent: '×', title: 'remove this C-point', id: `${id}-remove-${k}` });
      remove.addEventListener('click', () => { getPath(state.spec, path).splice(k, 1); buildControls(); changed(true); });
      set.querySelector('legend').append(remove);
    }
    parent.append(set);
    const angle = { name: 'angle', help: 'where the C-point sits, degrees (increasing from one C-point to the next)', type: 'number', min: 0, max: 360, log: false, optional: false };
    control(set, angle, [...path, k, 'angle'], 'angle°');
    for (const part of state.factorParams) {
      if (!NOT_IN_CPOINTS.includes(part.name) && !PAIR_KEYS.includes(part.name)) control(set, part, [...path, k, part.name], part.name);
    }
  });
  const add = Object.assign(document.createElement('button'), { type: 'button', id: `${id}-add`, textContent: 'add C-point' });
  add.addEventListener('click', () => { addCPoint(getPath(state.spec, path)); buildControls(); changed(true); });
  parent.append(add);
}

/// Copies the first C-point's function pair to every other C-point of each C-point list of
/// `spec` (its own, and its factors'), as the library requires.
function syncPairs(spec) {
  const lists = [spec.cpoints, ...Object.values(spec).map((v) => v && v.cpoints)].filter(Array.isArray);
  for (const points of lists) {
    for (const c of points.slice(1)) for (const key of PAIR_KEYS) c[key] = structuredClone(points[0][key]);
  }
}

/// A select that makes a factor a superformula or a C-point curve: a superformula becomes two
/// C-points holding its parameters (the same shape), a C-point curve its first C-point.
function factorKindSelect(name) {
  const select = document.createElement('select');
  select.id = `param-${name}-kind`;
  select.title = 'a superformula, or a C-point curve whose parameters change around the turn';
  select.innerHTML = '<option>superformula</option><option>cpoints</option>';
  select.value = state.spec[name].kind === 'cpoints' ? 'cpoints' : 'superformula';
  select.addEventListener('change', () => {
    const factor = state.spec[name];
    if (select.value === 'cpoints') {
      const point = { ...structuredClone(factor), modulation: 'none', turns: null };
      state.spec[name] = { kind: 'cpoints', cpoints: [{ angle: 0, ...point }, { angle: 180, ...structuredClone(point) }], transition: 'smoothstep', closure: 'closed' };
    } else {
      const { angle, ...first } = factor.cpoints[0];
      state.spec[name] = first;
    }
    buildControls();
    changed(true);
  });
  return select;
}

/// Inserts a copy of the C-point before the widest angular gap (the wrap included), in its middle.
function addCPoint(points) {
  let widest = 0, gap = -1;
  points.forEach((c, k) => {
    const next = k + 1 < points.length ? points[k + 1].angle : points[0].angle + 360;
    if (next - c.angle > gap) { gap = next - c.angle; widest = k; }
  });
  const copy = structuredClone(points[widest]);
  copy.angle = tidy((points[widest].angle + gap / 2) % 360);
  points.push(copy);
  points.sort((a, b) => a.angle - b.angle);
}

// ---------------------------------------------------------------- updating the view

let inFlight = false, pending = false, pendingReframe = false, measureTimer = 0;

/// The spec changed: redraw (latest wins while a request is in flight), and on `commit`
/// (a released slider, a typed value) record it in the history.
function changed(commit, { reframe = false } = {}) {
  syncPairs(state.spec);
  if (commit) record();
  update({ reframe });
}

async function update({ reframe = false } = {}) {
  if (inFlight) { pending = true; pendingReframe ||= reframe; return; }
  inFlight = true;
  document.body.dataset.busy = '1';
  const spec = structuredClone(state.spec);
  try {
    if (isCurve(spec)) await updateCurve(spec);
    else await updateSolid(spec, reframe);
    showError(null);
    clearTimeout(measureTimer);
    measureTimer = setTimeout(() => updateMeasures(spec), 200);
  } catch (error) {
    showError(error.message);
  } finally {
    inFlight = false;
    state.renders += 1;
    document.body.dataset.renders = state.renders;
    if (pending) {
      const again = pendingReframe;
      [pending, pendingReframe] = [false, false];
      update({ reframe: again });
    } else delete document.body.dataset.busy;
  }
}

async function updateSolid(spec, reframe) {
  const result = await fetchMesh(spec, Number($('resolution').value));
  mesh.geometry.dispose();
  mesh.geometry = result.geometry;
  showView(false);
  if (reframe) frame(state.cloud ? new THREE.Box3().setFromObject(state.cloud).getBoundingSphere(new THREE.Sphere()) : result.geometry.boundingSphere);
  draw();
  setCode(result.code, spec);
  $('status').textContent = `${result.triangles.toLocaleString('en')} triangles · ${result.serverMs} ms server · ${Math.round(result.totalMs)} ms total`;
}

async function updateCurve(spec) {
  const started = performance.now();
  const result = await api('/api/curve', { shape: spec, points: 2000 });
  showView(true);
  drawCurve($('view2d'), result.points, result.closed, result.cpoints || []);
  setCode(result.code, spec);
  $('status').textContent = `${result.points.length / 2} points${result.closed ? '' : ' · open'} · ${Math.round(performance.now() - started)} ms`;
}

async function updateMeasures(spec) {
  try {
    const report = await api('/api/measures', { shape: spec });
    if (JSON.stringify(spec) !== JSON.stringify(state.spec)) return; // stale
    $('measures').innerHTML = Object.entries(report)
      .filter(([k]) => k !== 'kind' && k !== 'tolerance')
      .map(([k, v]) => `<tr><td${k.startsWith('mesh_') ? ' title="of the mesh: an estimate"' : ''}>${k.replace(/^mesh_(.*)/, '$1 ≈')}</td><td>${formatValue(v)}</td></tr>`).join('');
  } catch (error) {
    $('measures').innerHTML = `<tr><td colspan="2">${error.message}</td></tr>`;
  }
}

function formatValue(v) {
  if (typeof v === 'number') return Math.abs(v) < 1e-12 ? '0' : Number(v.toPrecision(10)).toString();
  if (Array.isArray(v)) return v.map((row) => (Array.isArray(row) ? row.map(formatValue).join('  ') : formatValue(row))).join('<br>');
  if (v && typeof v === 'object') return Object.entries(v).map(([k, x]) => `${k} ${formatValue(x)}`).join('<br>');
  return String(v);
}

async function setCode(code, spec) {
  if (!code) {
    try { await api('/api/encode', { shape: spec }); } catch (error) { $('code-note').textContent = `no code: ${error.message}`; }
    $('code').value = '';
    return;
  }
  state.code = code;
  $('code').value = code;
  $('code-note').textContent = `${Math.ceil((code.length - 3) * 3 / 4)} bytes`;
  const url = new URL(location.href);
  url.searchParams.set('code', code);
  history.replaceState(history.state, '', url); // keeps the entry's place in the page's history
}

function showError(message) {
  $('error').hidden = !message;
  $('error').textContent = message || '';
}

// ---------------------------------------------------------------- history

/// Records the current spec as a new step of the page's history, and as a new entry of the
/// browser's (so its own Back and Forward walk the same steps; the first step replaces the entry
/// the page was opened with). The entry's URL gets the shape's code once it is drawn.
function record() {
  const entry = structuredClone(state.spec);
  if (state.at >= 0 && JSON.stringify(state.history[state.at]) === JSON.stringify(entry)) return;
  state.history.splice(state.at + 1);
  state.history.push(entry);
  state.at = state.history.length - 1;
  if (state.at === 0) history.replaceState({ at: 0, page: PAGE }, '');
  else history.pushState({ at: state.at, page: PAGE }, '');
  showHistory();
}

/// This page load: browser entries recorded before a reload name another one.
const PAGE = Math.random().toString(36).slice(2);

/// The browser's Back or Forward: show that step (an entry of an earlier page load has no step
/// here, and its URL code stands in for it).
async function onPopState(event) {
  // A focused field keeps what is typed in it; the step shown replaces that.
  if (document.activeElement instanceof HTMLElement) document.activeElement.blur();
  const at = event.state && event.state.page === PAGE ? event.state.at : null;
  if (Number.isInteger(at) && at < state.history.length) {
    state.at = at;
    setSpec(structuredClone(state.history[at]), { record: false });
    showHistory();
    return;
  }
  const code = new URL(location.href).searchParams.get('code');
  if (code) await openCode(code, { fresh: true });
}

function showHistory() {
  $('back').disabled = state.at <= 0;
  $('forward').disabled = state.at >= state.history.length - 1;
}

/// The page's ← and → walk the browser's history, which calls back [`onPopState`].
function go(step) {
  const target = Math.min(Math.max(state.at + step, 0), state.history.length - 1);
  if (target !== state.at) history.go(target - state.at);
}

/// Makes `spec` current: controls (rebuilt for a new kind), view, history.
function setSpec(spec, { record: keep = true, reframe = true } = {}) {
  const kindChanged = !state.spec || state.spec.kind !== spec.kind;
  state.spec = spec;
  $('kind').value = spec.kind;
  if (kindChanged) buildControls(); else showControls();
  showExports();
  if (keep) record();
  update({ reframe });
}

// ---------------------------------------------------------------- variations

async function showVariations() {
  const button = $('variations');
  button.disabled = true;
  try {
    const { variations } = await api('/api/variations', { shape: state.spec, seed: state.seed++, strength: Number($('strength').value) });
    const grid = $('variations-grid');
    grid.innerHTML = '';
    $('variations-section').hidden = false;
    const cells = variations.map((v, i) => {
      const cell = document.createElement('div');
      cell.className = 'cell';
      cell.dataset.index = i;
      cell.dataset.code = v.code || '';
      cell.title = `${v.code || ''}\nchanged: ${v.changed.join(', ')}`;
      cell.innerHTML = `<canvas width="160" height="160"></canvas><div class="changed">${v.changed.join(' ')}</div>`;
      cell.addEventListener('click', () => { setSpec(structuredClone(v.shape)); showVariations(); });
      grid.append(cell);
      return [cell, v];
    });
    await Promise.all(cells.map(([cell, v]) => drawThumbnail(cell.querySelector('canvas'), v.shape).then(() => { cell.dataset.ready = '1'; })));
    grid.dataset.seed = state.seed - 1;
  } catch (error) {
    showError(error.message);
  } finally {
    button.disabled = false;
  }
}

let thumbRenderer = null, thumbScene = null, thumbCamera = null, thumbMesh = null;

/// Renders `spec` into a 2D canvas: solids through one shared offscreen WebGL renderer,
/// curves as a polyline.
async function drawThumbnail(target, spec) {
  const ctx = target.getContext('2d');
  if (isCurve(spec)) {
    const { points, closed } = await api('/api/curve', { shape: spec, points: 600 });
    const { x, y, w, h } = curveFrame(points);
    const s = Math.min(target.width / w, target.height / h);
    ctx.fillStyle = '#fff'; ctx.fillRect(0, 0, target.width, target.height);
    ctx.setTransform(s, 0, 0, s, (target.width - s * w) / 2 - s * x, (target.height - s * h) / 2 - s * y);
    ctx.beginPath();
    for (let i = 0; i < points.length; i += 2) ctx[i ? 'lineTo' : 'moveTo'](points[i], -points[i + 1]);
    if (closed) { ctx.closePath(); ctx.fillStyle = '#f2c9a0'; ctx.fill('evenodd'); }
    ctx.lineWidth = 1.5 / s; ctx.strokeStyle = '#8a4b14'; ctx.stroke();
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    return;
  }
  const { geometry } = await fetchMesh(spec, THUMB_RESOLUTION);
  if (!thumbRenderer) {
    thumbRenderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    thumbRenderer.setSize(target.width, target.height, false);
    thumbScene = new THREE.Scene();
    thumbScene.background = new THREE.Color(0xffffff);
    thumbCamera = new THREE.PerspectiveCamera(35, 1, 0.01, 1000);
    thumbCamera.up.set(0, 0, 1);
    thumbScene.add(new THREE.HemisphereLight(0xffffff, 0x8a7a6a, 1.6));
    const light = new THREE.DirectionalLight(0xffffff, 1.8);
    light.position.set(1, 2, 1);
    thumbCamera.add(light);
    thumbScene.add(thumbCamera);
    thumbMesh = new THREE.Mesh(geometry, material);
    thumbScene.add(thumbMesh);
  }
  thumbMesh.geometry.dispose();
  thumbMesh.geometry = geometry;
  thumbCamera.position.copy(camera.position).sub(controls.target);
  frame(geometry.boundingSphere, thumbCamera, new THREE.Vector3());
  thumbCamera.lookAt(geometry.boundingSphere.center);
  thumbRenderer.render(thumbScene, thumbCamera);
  ctx.drawImage(thumbRenderer.domElement, 0, 0, target.width, target.height);
}

// ---------------------------------------------------------------- exports and gallery

function showExports() {
  const formats = isCurve(state.spec) ? ['svg'] : ['glb', 'stl', 'obj', 'ply'];
  $('exports').innerHTML = formats.map((f) => `<button type="button" data-format="${f}" id="export-${f}">${f.toUpperCase()}</button>`).join(' ');
  $('exports').querySelectorAll('button').forEach((b) => b.addEventListener('click', () => download(b.dataset.format)));
}

async function download(format) {
  try {
    const response = await api('/api/export', { shape: state.spec, format, resolution: Math.max(256, Number($('resolution').value)) }, true);
    saveBlob(await response.blob(), /filename="([^"]+)"/.exec(response.headers.get('content-disposition') || '')?.[1] || `shape.${format}`);
  } catch (error) {
    showError(error.message);
  }
}

function saveBlob(blob, name) {
  const link = document.createElement('a');
  link.href = URL.createObjectURL(blob);
  link.download = name;
  link.click();
  setTimeout(() => URL.revokeObjectURL(link.href), 10_000);
}

const GALLERY_KEY = 'supershape.gallery';
const loadGallery = () => { try { return JSON.parse(localStorage.getItem(GALLERY_KEY)) || []; } catch { return []; } };

async function saveToGallery() {
  if (!state.code) { showError('this shape has no code to save'); return; }
  const thumb = document.createElement('canvas');
  thumb.width = thumb.height = 128;
  await drawThumbnail(thumb, state.spec);
  const gallery = loadGallery().filter((g) => g.code !== state.code);
  gallery.unshift({ code: state.code, kind: state.spec.kind, thumb: thumb.toDataURL('image/png'), saved: new Date().toISOString() });
  localStorage.setItem(GALLERY_KEY, JSON.stringify(gallery.slice(0, 200)));
  showGallery();
}

function showGallery() {
  const root = $('gallery');
  root.innerHTML = '';
  for (const item of loadGallery()) {
    const cell = document.createElement('div');
    cell.className = 'cell';
    cell.dataset.code = item.code;
    cell.title = `${item.code}\n${item.saved}`;
    cell.innerHTML = `<img alt="${item.kind}" src="${item.thumb}"><div class="label">${item.code}</div><button class="remove" title="remove">×</button>`;
    cell.addEventListener('click', (e) => {
      if (e.target.classList.contains('remove')) {
        localStorage.setItem(GALLERY_KEY, JSON.stringify(loadGallery().filter((g) => g.code !== item.code)));
        showGallery();
      } else {
        openCode(item.code);
      }
    });
    root.append(cell);
  }
}

/// Opens a code as the current shape; `fresh`: as the first step of a new page history, in the
/// browser entry shown.
async function openCode(code, { fresh = false } = {}) {
  try {
    const { shape, parts, subtracted } = await api('/api/decode', { code });
    if (fresh) [state.history, state.at] = [[], -1];
    if (parts) {
      // A set of parts (a scene code): each drawn, the first current.
      clearCloud();
      await listParts(parts, [['parts', parts.length], ...(subtracted.length ? [['subtracted', subtracted.length]] : []), ['set', code]], subtracted);
      return;
    }
    setSpec(shape);
  } catch (error) {
    showError(`code ${code}: ${error.message}`);
  }
}

// ---------------------------------------------------------------- fitting a cloud

async function fitCloud(file) {
  const parts = $('fit-parts').value;
  const many = parts.startsWith('many');
  $('status').textContent = `${many ? 'abstracting' : 'fitting'} ${file.name}…`;
  try {
    const response = await fetch(`/api/fit?name=${encodeURIComponent(file.name)}&parts=${parts}`, { method: 'POST', body: file });
    const result = await response.json();
    if (!response.ok) throw new Error(result.error || response.statusText);
    clearCloud();
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(result.points), 3));
    state.cloud = new THREE.Points(geometry, new THREE.PointsMaterial({ color: 0x1f4e8c, size: 2, sizeAttenuation: false }));
    scene.add(state.cloud);
    material.transparent = true; material.opacity = 0.55;
    const f = result.fit;
    const deformed = f.superquadrics.filter((s) => s.deformation).length;
    const subtracted = result.subtracted || [];
    const rows = many
      ? [['method', f.method], ['points', f.points], ['primitives', f.superquadrics.length], ...(deformed ? [['tapered or bent', deformed]] : []),
        ...(subtracted.length ? [['subtracted', subtracted.length]] : []),
        ['coverage', f.coverage], ['tolerance', f.tolerance], ['seconds', f.seconds]]
      : [['method', f.method], ['points', f.points], ...['eps1', 'eps2', 'scale', 'translation', 'rotation', 'deformation', 'inlier_ratio', 'residual']
        .filter((k) => f.superquadrics[0][k] !== undefined).map((k) => [k, f.superquadrics[0][k]]), ['seconds', f.seconds]];
    await listParts(result.parts, rows, subtracted);
  } catch (error) {
    showError(`${file.name}: ${error.message}`);
  }
}

/// Shows a fit's `rows` and, for several parts or any `subtracted` ones (hollows and bores: the
/// object is the parts less these), one row per part (a click makes it current) and the set's
/// exports: a GLB (a node per part, or the carved solid), and the code of the set as a scene (a
/// link to it reopens the whole set). The first part becomes the current shape.
async function listParts(parts, rows, subtracted = []) {
  const every = parts.concat(subtracted);
  const row = (p, i, name) => `<tr class="part" data-index="${i}" title="make it the current shape"><td>${name}</td><td>${p.share === undefined ? '' : `${(100 * p.share).toFixed(1)} % · `}${p.code || ''}</td></tr>`;
  const partRows = every.length > 1
    ? parts.map((p, i) => row(p, i, `part ${i + 1}`)).concat(subtracted.map((p, j) => row(p, parts.length + j, `subtracted ${j + 1}`)))
    : [];
  const exports = every.length > 1
    ? `<tr><td>all parts</td><td><button type="button" id="parts-glb">GLB</button> <button type="button" id="parts-scene">scene code</button> <a id="parts-link" hidden></a></td></tr>`
    : '';
  $('fit').innerHTML = rows.map(([k, v]) => `<tr><td>${k}</td><td>${formatValue(v)}</td></tr>`).join('') + partRows.join('') + exports;
  $('fit').querySelectorAll('tr.part').forEach((tr) => tr.addEventListener('click', () => setSpec(structuredClone(every[tr.dataset.index].shape), { reframe: false })));
  $('fit-section').hidden = false;
  if (every.length > 1) {
    const set = { parts: parts.map((p) => p.shape), subtracted: subtracted.map((p) => p.shape) };
    $('parts-glb').addEventListener('click', () => downloadParts(set));
    $('parts-scene').addEventListener('click', () => linkParts(set).catch((error) => showError(error.message)));
    await showParts(parts, subtracted);
  }
  setSpec(parts[0].shape);
}

async function downloadParts(set) {
  try {
    const response = await api('/api/export-parts', { ...set, format: 'glb', resolution: Math.max(128, Number($('resolution').value)) }, true);
    saveBlob(await response.blob(), /filename="([^"]+)"/.exec(response.headers.get('content-disposition') || '')?.[1] || 'parts.glb');
  } catch (error) {
    showError(error.message);
  }
}

/// The set's scene code, as a link that reopens every part.
async function linkParts(set) {
  const { code } = await api('/api/export-parts', { ...set, format: 'scene' });
  const link = $('parts-link');
  const url = new URL(location.href);
  url.searchParams.set('code', code);
  Object.assign(link, { href: url.href, textContent: code, title: 'this link reopens every part', hidden: false });
}

// ---------------------------------------------------------------- fitting an outline

const OUTLINE_EXTENSIONS = ['csv', 'txt', 'xy', 'svg', 'png', 'jpg', 'jpeg'];

/// A dropped outline (points, SVG, or a silhouette photo): the superformula fitted to it
/// becomes the current shape, drawn over the outline's points.
async function fitOutline(file) {
  $('status').textContent = `fitting the superformula to ${file.name}…`;
  try {
    // The model: `superformula`, `cpoints=K`, `spiral=KIND` or `rose=true` (the select's value is the query).
    const model = $('fit-outline-model').value;
    const query = model === 'superformula' ? '' : `&${model}`;
    const response = await fetch(`/api/fit-outline?name=${encodeURIComponent(file.name)}${query}`, { method: 'POST', body: file });
    const result = await response.json();
    if (!response.ok) throw new Error(result.error || response.statusText);
    clearCloud();
    state.outline = result.points;
    const f = result.fit;
    const keys = ['m', 'fold', 'n1', 'n2', 'n3', 'b', 'scale', 'rotation_deg', 'centre', 'cpoints', 'growth', 'turns', 'rose_k', 'relative_residual', 'r_squared', 'outliers', 'points', 'seconds'];
    const rows = keys.filter((k) => f[k] !== null && f[k] !== undefined).map((k) => [k, f[k]]);
    $('fit').innerHTML = rows.map(([k, v]) => `<tr><td>${k}</td><td>${formatValue(v)}</td></tr>`).join('')
      + result.notes.map((n) => `<tr><td>note</td><td>${n}</td></tr>`).join('');
    $('fit-section').hidden = false;
    setSpec(result.shape);
  } catch (error) {
    showError(`${file.name}: ${error.message}`);
  }
}

/// A dropped or chosen file: outlines by their extension (a .csv or .txt with two columns is an
/// outline when the current shape is a curve), point clouds otherwise.
function fitFile(file) {
  const extension = file.name.split('.').pop().toLowerCase();
  const curveShown = state.spec && state.schema.find((k) => k.kind === state.spec.kind)?.dimension === 2;
  const outline = ['svg', 'png', 'jpg', 'jpeg', 'xy'].includes(extension) || (OUTLINE_EXTENSIONS.includes(extension) && curveShown);
  return outline ? fitOutline(file) : fitCloud(file);
}

/// Every part of an abstraction, each in its own translucent colour, around the current shape;
/// subtracted parts as dark red wireframes.
async function showParts(parts, subtracted) {
  const meshes = await Promise.all(parts.concat(subtracted).map((p) => fetchMesh(p.shape, 64)));
  meshes.forEach(({ geometry }, i) => {
    const material = i < parts.length
      ? new THREE.MeshStandardMaterial({ color: new THREE.Color().setHSL((i * 0.618) % 1, 0.55, 0.55), transparent: true, opacity: 0.4, depthWrite: false, side: THREE.DoubleSide })
      : new THREE.MeshStandardMaterial({ color: 0x8c1f1f, wireframe: true, transparent: true, opacity: 0.5 });
    const part = new THREE.Mesh(geometry, material);
    state.parts.push(part);
    scene.add(part);
  });
}

function clearCloud() {
  state.outline = null;
  if (state.cloud) { scene.remove(state.cloud); state.cloud.geometry.dispose(); state.cloud = null; }
  for (const part of state.parts) { scene.remove(part); part.geometry.dispose(); part.material.dispose(); }
  state.parts = [];
  material.transparent = false; material.opacity = 1;
  $('fit-section').hidden = true;
  draw();
}

// ---------------------------------------------------------------- start

async function start() {
  const { kinds: schema, factor } = await (await fetch('/api/schema')).json();
  state.schema = schema;
  state.factorParams = factor;
  $('kind').innerHTML = schema.map((k) => `<option>${k.kind}</option>`).join('');
  $('kind').addEventListener('change', () => setSpec(defaultSpec($('kind').value)));
  $('params').addEventListener('submit', (e) => e.preventDefault());
  // Keys for fast exploring: v variations, 1–9 pick one, ← → history, s save (not while typing).
  document.addEventListener('keydown', (e) => {
    if (e.ctrlKey || e.metaKey || e.altKey || /^(INPUT|SELECT|TEXTAREA)$/.test(e.target.tagName)) return;
    const cell = /^[1-9]$/.test(e.key) && document.querySelector(`#variations-grid .cell[data-index="${Number(e.key) - 1}"]`);
    if (e.key === 'v') showVariations();
    else if (cell) cell.click();
    else if (e.key === 'ArrowLeft' && !$('back').disabled) go(-1);
    else if (e.key === 'ArrowRight' && !$('forward').disabled) go(1);
    else if (e.key === 's') saveToGallery();
    else return;
    e.preventDefault();
  });
  $('variations').addEventListener('click', showVariations);
  window.addEventListener('popstate', (e) => { onPopState(e).catch((error) => showError(error.message)); });
  $('back').addEventListener('click', () => go(-1));
  $('forward').addEventListener('click', () => go(1));
  $('save').addEventListener('click', saveToGallery);
  $('wireframe').addEventListener('change', () => { material.wireframe = $('wireframe').checked; draw(); });
  $('resolution').addEventListener('change', () => update());
  $('code').addEventListener('keydown', (e) => { if (e.key === 'Enter') openCode($('code').value.trim()); });
  $('cloud-file').addEventListener('change', () => { const f = $('cloud-file').files[0]; if (f) fitFile(f); });
  $('clear-cloud').addEventListener('click', clearCloud);
  dragCPoints($('view2d'));
  const stage = $('stage');
  stage.addEventListener('dragover', (e) => { e.preventDefault(); $('drop-hint').hidden = false; });
  stage.addEventListener('dragleave', () => { $('drop-hint').hidden = true; });
  stage.addEventListener('drop', (e) => {
    e.preventDefault();
    $('drop-hint').hidden = true;
    const file = e.dataTransfer.files[0];
    if (file) fitFile(file);
  });
  showGallery();
  const code = new URL(location.href).searchParams.get('code');
  if (code) await openCode(code);
  if (!state.spec) setSpec(defaultSpec('supershape3d'));
}

start().catch((error) => showError(error.message));
