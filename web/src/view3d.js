// The report's interactive 3-D view (docs/formats.md, "3-D view"): the page's GLB (bore.glb,
// embedded as base64 because browsers refuse fetches from file://) with the robot posed from the
// study's poses. Bundled with three.js by esbuild into one classic script (web/build.sh); no
// module imports and no network at run time.
//
// Each element <div class="view3d"> holds a <script type="application/json"> with the view data
// that scene3d::WriteViewJson writes. Exposes window.pipeclimbView for the browser tests.
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

function decodeBase64(b64) {
  const bin = atob(b64);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out.buffer;
}

function el(tag, attrs, text) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
  if (text !== undefined) e.textContent = text;
  return e;
}

const kVerdictColors = { pass: 0x1a7f37, warn: 0x9a6700, fail: 0xcf222e, unreached: 0x6e7781 };

function fmt(v, d) {
  return typeof v === 'number' && isFinite(v) ? v.toFixed(d) : '-';
}

class View {
  constructor(root, data) {
    this.root = root;
    this.data = data;
    this.orientation = 0;
    this.pose = 0;
    this.playing = false;
    this.ready = false;
    this.selected = -1;
    this.buildControls();
    const w = Math.max(200, this.canvasBox.clientWidth);
    const h = Math.round(Math.min(520, Math.max(240, w * 0.6)));
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(2, window.devicePixelRatio || 1));
    this.renderer.setSize(w, h);
    this.renderer.setClearColor(0xffffff, 1);
    this.canvasBox.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.4);
    sun.position.set(1, 2, 1.5);
    this.scene.add(sun);
    this.camera = new THREE.PerspectiveCamera(40, w / h, 0.001, 1e5);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener('change', () => this.render());
    new ResizeObserver(() => this.resize()).observe(this.canvasBox);
    new GLTFLoader().parse(decodeBase64(data.glb_base64), '', (gltf) => this.loaded(gltf),
      (err) => { this.info.textContent = 'The 3-D scene could not be read: ' + err; });
  }

  buildControls() {
    const r = this.root;
    this.canvasBox = el('div', { class: 'view3d-canvas' });
    const bar = el('div', { class: 'view3d-bar' });
    this.select = el('select', { 'aria-label': 'insertion roll' });
    this.data.orientations.forEach((o, i) => this.select.appendChild(el('option', { value: i }, o.label)));
    this.select.addEventListener('change', () => this.setOrientation(+this.select.value));
    this.play = el('button', { type: 'button' }, 'Play');
    this.play.addEventListener('click', () => this.togglePlay());
    this.slider = el('input', { type: 'range', min: 0, max: 0, value: 0, step: 1,
                                'aria-label': 'robot position along the route' });
    this.slider.addEventListener('input', () => this.setPose(+this.slider.value));
    this.where = el('span', { class: 'view3d-where' });
    bar.append(this.select, this.play, this.slider, this.where);
    this.info = el('div', { class: 'view3d-info' },
      'Drag to orbit, scroll to zoom, right-drag to pan; click a fitting for its verdict and margins.');
    r.append(this.canvasBox, bar, this.info);
  }

  loaded(gltf) {
    performance.mark('view3d-glb-parsed');
    this.model = gltf.scene;
    this.scene.add(this.model);
    this.network = this.model.getObjectByName('network') || this.model;
    this.fittings = [];
    // Fitting nodes carry their route index in their extras (three.js renames nodes: it drops
    // the brackets of "route[i] type").
    this.network.children.forEach((node) => {
      const k = node.userData && node.userData.index;
      if (typeof k !== 'number' || node.userData.type === undefined) {
        // The GLB's own path and marker are those of the roll it was written for; the view draws
        // each roll's own.
        node.visible = false;
        return;
      }
      node.traverse((o) => {
        if (o.isMesh) {
          // Lambert shading: the bore needs no PBR, and its shaders build several times faster
          // (a software renderer's first frame is mostly shader compilation).
          const src = o.material;
          o.material = new THREE.MeshLambertMaterial({
            color: src.color, transparent: true, opacity: src.opacity, side: THREE.DoubleSide,
            depthWrite: false,
          });
          o.userData.fitting = k;
          o.renderOrder = 1;
        }
      });
      this.fittings[k] = node;
    });
    this.robot = this.buildRobot();
    this.network.add(this.robot);
    this.marker = new THREE.Mesh(new THREE.SphereGeometry(1, 20, 12),
      new THREE.MeshLambertMaterial({ color: 0xcf222e, emissive: 0x550000 }));
    this.network.add(this.marker);
    this.path = new THREE.Line(new THREE.BufferGeometry(),
      new THREE.LineBasicMaterial({ color: 0x0b1a33 }));
    this.network.add(this.path);
    // Frame the whole route.
    const box = new THREE.Box3().setFromObject(this.model);
    const c = box.getCenter(new THREE.Vector3());
    const size = box.getSize(new THREE.Vector3()).length();
    this.camera.position.copy(c).add(new THREE.Vector3(0.6, 0.5, 0.9).multiplyScalar(size * 0.9));
    this.camera.near = size / 1000;
    this.camera.far = size * 20;
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(c);
    this.controls.update();
    this.renderer.domElement.addEventListener('click', (e) => this.click(e));
    this.setOrientation(0);
    performance.mark('view3d-drawn');
    this.ready = true;
    // Milliseconds from the navigation's start to the first drawn, interactive view.
    this.root.dataset.readyMs = String(Math.round(performance.now()));
    this.root.dataset.ready = '1';
  }

  buildRobot() {
    const rb = this.data.robot;
    const g = new THREE.Group();
    const chassis = new THREE.Mesh(
      new THREE.CylinderGeometry(rb.chassis_circumradius_mm, rb.chassis_circumradius_mm,
        rb.chassis_length_mm, rb.chassis_sides || 9),
      new THREE.MeshLambertMaterial({ color: 0x8c959f }));
    chassis.rotation.z = -Math.PI / 2;  // its axis along the group's x (the body axis)
    g.add(chassis);
    this.modules = [0, 1, 2].map((i) => {
      const m = new THREE.Mesh(new THREE.BoxGeometry(1, 1, 1),
        new THREE.MeshLambertMaterial({ color: this.data.track_colors[i] }));
      this.network.add(m);
      return m;
    });
    return g;
  }

  setOrientation(i) {
    this.orientation = i;
    this.select.value = String(i);
    const o = this.data.orientations[i];
    this.fittings.forEach((node, k) => {
      const v = o.fittings[k] ? o.fittings[k].verdict : 'pass';
      node.traverse((m) => {
        if (m.isMesh) {
          m.material.color.setHex(kVerdictColors[v] || 0x888888);
          m.material.emissive = new THREE.Color(k === this.selected ? 0x333300 : 0x000000);
        }
      });
    });
    const n = o.poses.s.length;
    this.slider.max = String(Math.max(0, n - 1));
    const pts = o.poses.c.map((p) => new THREE.Vector3(p[0], p[1], p[2]));
    this.path.geometry.dispose();
    this.path.geometry = new THREE.BufferGeometry().setFromPoints(pts);
    if (o.failure) {
      const p = o.failure.point_mm;
      this.marker.position.set(p[0], p[1], p[2]);
      this.marker.scale.setScalar(0.35 * o.failure.bore_radius_mm);
      this.marker.visible = true;
    } else {
      this.marker.visible = false;
    }
    this.setPose(Math.min(this.pose, Math.max(0, n - 1)));
  }

  setPose(k) {
    const o = this.data.orientations[this.orientation];
    const P = o.poses;
    if (!P.s.length) return;
    k = Math.max(0, Math.min(P.s.length - 1, k));
    this.pose = k;
    this.slider.value = String(k);
    const c = new THREE.Vector3(...P.c[k]);
    const t = new THREE.Vector3(...P.t[k]).normalize();
    const rb = this.data.robot;
    // The chassis: its axis (group x) along the body axis t.
    const u0 = new THREE.Vector3(...P.u[k][0]);
    const side0 = new THREE.Vector3().crossVectors(t, u0).normalize();
    const basis = new THREE.Matrix4().makeBasis(t, u0, side0);
    this.robot.position.copy(c);
    this.robot.quaternion.setFromRotationMatrix(basis);
    // Each module: a bar from its rear to its front track radius, bent as the bar is.
    const half = 0.5 * rb.module_length_mm, depth = 22, width = 24;
    for (let i = 0; i < 3; i++) {
      const u = new THREE.Vector3(...P.u[k][i]).normalize();
      const [rr, rf] = P.rho[k][i];
      const rear = c.clone().addScaledVector(t, -half).addScaledVector(u, rr - depth / 2);
      const front = c.clone().addScaledVector(t, half).addScaledVector(u, rf - depth / 2);
      const along = front.clone().sub(rear);
      const len = along.length();
      along.normalize();
      const side = new THREE.Vector3().crossVectors(along, u).normalize();
      const uu = new THREE.Vector3().crossVectors(side, along).normalize();
      const m = this.modules[i];
      m.position.copy(rear).add(front).multiplyScalar(0.5);
      m.quaternion.setFromRotationMatrix(new THREE.Matrix4().makeBasis(along, uu, side));
      m.scale.set(len, depth, width);
    }
    const stop = o.failure && k === P.s.length - 1 ? ' (stops here: ' + o.failure.check + ')' : '';
    this.where.textContent = 's = ' + fmt(P.s[k], 0) + ' mm of ' + fmt(o.end_s_mm, 0) + stop;
    this.render();
  }

  togglePlay() {
    this.playing = !this.playing;
    this.play.textContent = this.playing ? 'Pause' : 'Play';
    if (!this.playing) return;
    const n = this.data.orientations[this.orientation].poses.s.length;
    if (this.pose >= n - 1) this.setPose(0);
    const step = () => {
      if (!this.playing) return;
      if (this.pose >= n - 1) { this.togglePlay(); return; }
      this.setPose(this.pose + Math.max(1, Math.round(n / 240)));
      requestAnimationFrame(step);
    };
    requestAnimationFrame(step);
  }

  click(e) {
    const rect = this.renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((e.clientX - rect.left) / rect.width) * 2 - 1,
      -((e.clientY - rect.top) / rect.height) * 2 + 1);
    const ray = new THREE.Raycaster();
    ray.setFromCamera(ndc, this.camera);
    const meshes = [];
    this.fittings.forEach((n) => n.traverse((m) => { if (m.isMesh) meshes.push(m); }));
    const hit = ray.intersectObjects(meshes, false)[0];
    if (hit) this.showFitting(hit.object.userData.fitting);
  }

  showFitting(k) {
    this.selected = k;
    const node = this.fittings[k];
    const x = node.userData || {};
    const o = this.data.orientations[this.orientation];
    const f = o.fittings[k] || {};
    const lines = [
      'route[' + k + '] ' + (x.description || x.type || ''),
      's ' + fmt(x.s_from_mm, 1) + '..' + fmt(x.s_to_mm, 1) + ' mm, bore ' + fmt(x.bore_mm, 2) + ' mm',
      'at ' + o.label + ': ' + (f.verdict || '-') +
        (f.worst_check ? '; smallest margin ' + f.worst_check + ' ' + fmt(f.worst_margin, 3) + ' ' +
          f.worst_unit + ' (' + fmt(100 * f.worst_normalised, 1) + ' % of its scale)' : ''),
    ];
    if (f.failure) lines.push('first failure: ' + f.failure);
    this.info.textContent = '';
    lines.forEach((l) => this.info.appendChild(el('div', {}, l)));
    this.info.dataset.fitting = String(k);
    this.setOrientation(this.orientation);
  }

  resize() {
    const w = Math.max(200, this.canvasBox.clientWidth);
    const h = Math.round(Math.min(520, Math.max(240, w * 0.6)));
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.render();
  }

  render() {
    if (this.renderer && this.scene && this.camera) this.renderer.render(this.scene, this.camera);
  }

  // For the browser tests: a point on fitting k's surface nearest the camera, in page pixels.
  screenPointOf(k) {
    const rect = this.renderer.domElement.getBoundingClientRect();
    let best = null;
    this.fittings[k].traverse((m) => {
      if (!m.isMesh) return;
      const pos = m.geometry.attributes.position;
      const v = new THREE.Vector3();
      for (let i = 0; i < pos.count; i += Math.max(1, Math.floor(pos.count / 400))) {
        v.fromBufferAttribute(pos, i).applyMatrix4(m.matrixWorld);
        const d = v.distanceTo(this.camera.position);
        const p = v.clone().project(this.camera);
        if (Math.abs(p.x) > 0.95 || Math.abs(p.y) > 0.95) continue;
        if (!best || d < best.d) best = { d, p };
      }
    });
    if (!best) return null;
    return { x: rect.left + (best.p.x + 1) / 2 * rect.width, y: rect.top + (1 - best.p.y) / 2 * rect.height };
  }
}

function startAll() {
  performance.mark('view3d-start');
  const views = [];
  document.querySelectorAll('.view3d').forEach((root) => {
    const script = root.querySelector('script[type="application/json"]');
    if (!script) return;
    try {
      views.push(new View(root, JSON.parse(script.textContent)));
    } catch (err) {
      root.appendChild(el('p', { class: 'muted' }, 'The 3-D view could not start: ' + err.message));
    }
  });
  window.pipeclimbView = { views };
}

if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', startAll);
else startAll();
