// SPDX-License-Identifier: Apache-2.0
// The built-in page of `duet view`: a Foxglove WebSocket client in the browser (the same protocol as Foxglove's own)
// that draws the robot from its URDF (/robot_description), places every link with the live frames of /tf (computed
// by the bridge from the published joint angles), marks the person's hand and the task's x_a / x_r, and shows the
// phase with its errors (/task). No network beyond the bridge: three.js is served from ./vendor.
import * as THREE from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";

const view = document.getElementById("view");
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
renderer.setSize(window.innerWidth, window.innerHeight);
view.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x1d2126);
THREE.Object3D.DEFAULT_UP.set(0, 0, 1);  // robotics: z up
const camera = new THREE.PerspectiveCamera(45, window.innerWidth / window.innerHeight, 0.01, 100);
camera.up.set(0, 0, 1);
camera.position.set(2.2, -2.2, 1.6);
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.set(0, 0, 0.5);
controls.update();
scene.add(new THREE.HemisphereLight(0xffffff, 0x444444, 2.0));
const sun = new THREE.DirectionalLight(0xffffff, 1.5);
sun.position.set(3, -2, 5);
scene.add(sun);
const grid = new THREE.GridHelper(6, 24, 0x556070, 0x343b44);
grid.rotation.x = Math.PI / 2;
scene.add(grid);
window.addEventListener("resize", () => {
  camera.aspect = window.innerWidth / window.innerHeight;
  camera.updateProjectionMatrix();
  renderer.setSize(window.innerWidth, window.innerHeight);
});

// ---- URDF → three.js: one object per link (placed by /tf), its visuals as children ----
const links = new Map();
function nums(s, n) { const v = (s || "").trim().split(/\s+/).map(Number); while (v.length < n) v.push(0); return v; }
function originMatrix(el) {
  const o = el && el.querySelector(":scope > origin");
  const [x, y, z] = nums(o && o.getAttribute("xyz"), 3), [r, p, yw] = nums(o && o.getAttribute("rpy"), 3);
  const m = new THREE.Matrix4().makeRotationFromEuler(new THREE.Euler(r, p, yw, "ZYX"));
  m.setPosition(x, y, z);
  return m;
}
function buildRobot(urdfText) {
  const doc = new DOMParser().parseFromString(urdfText, "application/xml");
  const colors = new Map();
  for (const m of doc.querySelectorAll("robot > material")) {
    const c = m.querySelector("color");
    if (c) { const [r, g, b] = nums(c.getAttribute("rgba"), 4); colors.set(m.getAttribute("name"), new THREE.Color(r, g, b)); }
  }
  for (const l of doc.querySelectorAll("robot > link")) {
    const obj = new THREE.Group();
    obj.name = l.getAttribute("name");
    obj.matrixAutoUpdate = false;
    for (const v of l.querySelectorAll(":scope > visual")) {
      const g = v.querySelector("geometry");
      let geo = null;
      if (g.querySelector("cylinder")) {
        const c = g.querySelector("cylinder");
        geo = new THREE.CylinderGeometry(+c.getAttribute("radius"), +c.getAttribute("radius"), +c.getAttribute("length"), 20);
        geo.rotateX(Math.PI / 2);  // three's cylinders run along y, URDF's along z
      } else if (g.querySelector("sphere")) {
        geo = new THREE.SphereGeometry(+g.querySelector("sphere").getAttribute("radius"), 20, 14);
      } else if (g.querySelector("box")) {
        const [x, y, z] = nums(g.querySelector("box").getAttribute("size"), 3);
        geo = new THREE.BoxGeometry(x, y, z);
      }
      if (!geo) continue;
      const mat = v.querySelector("material");
      const color = (mat && colors.get(mat.getAttribute("name"))) || new THREE.Color(0.7, 0.7, 0.7);
      const mesh = new THREE.Mesh(geo, new THREE.MeshStandardMaterial({ color, roughness: 0.55, metalness: 0.1 }));
      mesh.matrixAutoUpdate = false;
      mesh.matrix.copy(originMatrix(v));
      obj.add(mesh);
    }
    links.set(obj.name, obj);
    scene.add(obj);
  }
}

// ---- markers for frames that are not links: the person, x_a, x_r ----
const markers = new Map();
function marker(name) {
  if (markers.has(name)) return markers.get(name);
  const g = new THREE.Group();
  g.matrixAutoUpdate = false;
  g.add(new THREE.AxesHelper(0.15));
  if (name.endsWith("/hand")) g.add(new THREE.Mesh(new THREE.SphereGeometry(0.04, 16, 12), new THREE.MeshStandardMaterial({ color: 0x4fa3ff })));
  markers.set(name, g);
  scene.add(g);
  return g;
}

// ---- frames: /tf gives each child in its parent; compose to the world ----
const tf = new Map();
function worldOf(name, depth = 0) {
  if (name === "world" || depth > 64) return new THREE.Matrix4();
  const t = tf.get(name);
  if (!t) return null;
  const parent = worldOf(t.parent, depth + 1);
  return parent ? parent.clone().multiply(t.m) : null;
}
let framesApplied = 0;
function applyTf(msg) {
  for (const t of msg.transforms) {
    const m = new THREE.Matrix4().compose(new THREE.Vector3(t.translation.x, t.translation.y, t.translation.z),
                                          new THREE.Quaternion(t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w), new THREE.Vector3(1, 1, 1));
    tf.set(t.child_frame_id, { parent: t.parent_frame_id, m });
  }
  for (const [name, obj] of links) { const w = worldOf(name); if (w) { obj.matrix.copy(w); obj.visible = true; } else if (name !== "world") obj.visible = false; }
  for (const name of tf.keys()) {
    if (links.has(name) || !(name.startsWith("task/") || /\/(hand|wrist|elbow)$/.test(name))) continue;
    const w = worldOf(name);
    if (w) marker(name).matrix.copy(w);
  }
  framesApplied++;
  window.duetFrames = framesApplied;
  if (links.size && framesApplied > 2) {
    if (!window.duetReady) fitView();
    else follow();
    window.duetReady = true;
  }
}

// ---- the camera: framed on what the deployment contains, following it as it moves ----
// Fitted once the robot and its first frames are there (the robot and the person, whatever their place on the
// floor), then shifted with the centre of what it frames (a mobile base driving away stays in view); the user may
// orbit freely in between, and "reset view" (or the R key) fits again.
function framedPoints() {
  const pts = [];
  for (const obj of links.values()) if (obj.visible && obj.name !== "world") pts.push(new THREE.Vector3().setFromMatrixPosition(obj.matrix));
  for (const [name, g] of markers) if (/\/(hand|wrist|elbow)$/.test(name)) pts.push(new THREE.Vector3().setFromMatrixPosition(g.matrix));
  return pts;
}
function centreOf(pts) {
  const c = new THREE.Vector3();
  for (const p of pts) c.add(p);
  return pts.length ? c.divideScalar(pts.length) : c;
}
let followed = null;  // the centre the camera last followed
function fitView() {
  const pts = framedPoints();
  if (!pts.length) return false;
  const box = new THREE.Box3().setFromPoints(pts);
  const centre = box.getCenter(new THREE.Vector3());
  const radius = Math.max(0.4, 0.5 * box.getSize(new THREE.Vector3()).length() + 0.25);  // + the links' own size
  const fov = THREE.MathUtils.degToRad(camera.fov), fit = Math.min(fov, 2 * Math.atan(Math.tan(fov / 2) * camera.aspect));
  const distance = 1.15 * radius / Math.sin(fit / 2);
  camera.position.copy(centre).add(new THREE.Vector3(1, -1, 0.7).normalize().multiplyScalar(distance));
  camera.near = Math.max(0.01, distance / 200), camera.far = distance * 20;
  camera.updateProjectionMatrix();
  controls.target.copy(centre);
  controls.update();
  followed = centreOf(pts);
  return true;
}
function follow() {
  const pts = framedPoints();
  if (!pts.length || !followed) return;
  const now = centreOf(pts), delta = now.clone().sub(followed);
  camera.position.add(delta);
  controls.target.add(delta);
  controls.update();
  followed = now;
}
// For tests and the curious: the share of the framed points (link origins, the person) inside the viewport now.
window.duetInView = () => {
  const pts = framedPoints();
  camera.updateMatrixWorld();
  let inside = 0;
  for (const p of pts) {
    const n = p.clone().project(camera);
    if (n.z > -1 && n.z < 1 && Math.abs(n.x) <= 1 && Math.abs(n.y) <= 1) inside++;
  }
  return { inside, total: pts.length };
};
document.getElementById("reset").addEventListener("click", fitView);
window.addEventListener("keydown", (e) => { if (e.key === "r" || e.key === "R") fitView(); });

function showTask(t) {
  document.getElementById("phase").textContent = `${t.phase_index + 1}. ${t.phase}`;
  document.getElementById("state").textContent = t.state + (t.reason ? ` — ${t.reason}` : "");
  document.getElementById("errors").innerHTML = t.errors.map((e) => `<tr><td>${e.name}</td><td>${e.error_norm.toExponential(2)}</td></tr>`).join("");
}

// ---- the Foxglove WebSocket protocol (text: JSON with op; binary: opcode 0x01 | u32 sub | u64 time | payload) ----
// The page's own query (?token=...) goes on to the view: a guarded view admits only upgrades that carry it.
const ws = new WebSocket(`ws://${location.host}/${location.search}`, ["foxglove.websocket.v1"]);
ws.binaryType = "arraybuffer";
const subs = new Map();
let nextSub = 1;
const decoder = new TextDecoder();
ws.onopen = () => { document.getElementById("conn").textContent = `connected to ${location.host}`; window.duetConnected = true; };
ws.onclose = () => { document.getElementById("conn").textContent = "disconnected"; };
ws.onmessage = (ev) => {
  if (typeof ev.data === "string") {
    const m = JSON.parse(ev.data);
    if (m.op === "serverInfo") ws.send(JSON.stringify({ op: "getParameters", parameterNames: ["/robot_description"], id: "urdf" }));
    if (m.op === "advertise")
      for (const ch of m.channels)
        if (ch.topic === "/tf" || ch.topic === "/task") {
          const id = nextSub++;
          subs.set(id, ch.topic);
          ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id, channelId: ch.id }] }));
        }
    if (m.op === "parameterValues")
      for (const p of m.parameters)
        if (p.name === "/robot_description" && !links.size) {
          buildRobot(p.value);
          const r = new DOMParser().parseFromString(p.value, "application/xml").querySelector("robot");
          document.getElementById("robot").textContent = r ? r.getAttribute("name") : "";
        }
    return;
  }
  const dv = new DataView(ev.data);
  if (dv.getUint8(0) !== 0x01) return;
  const topic = subs.get(dv.getUint32(1, true));
  const json = JSON.parse(decoder.decode(new Uint8Array(ev.data, 13)));
  if (topic === "/tf") applyTf(json);
  else if (topic === "/task") showTask(json);
};

renderer.setAnimationLoop(() => renderer.render(scene, camera));
