// The web viewer: the signer (character.glb) posed from the engine's pose stream, drawn at
// the browser's frame rate with interpolation between poses; commands typed in the box go
// to the engine through the WebSocket; a dropped .glb (or .npz, turned into one by the
// server) is played instead of the live stream. The protocol is in modules/web.py.
import * as THREE from "three";
import { GLTFLoader } from "three/addons/loaders/GLTFLoader.js";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";

const token = new URLSearchParams(location.search).get("token");
const withToken = (path) => (token ? `${path}?token=${encodeURIComponent(token)}` : path);
const $ = (id) => document.getElementById(id);

// What the tests and the benchmark read: frames drawn, poses received, the latency from a
// pose leaving the engine to the first frame drawn with it (ms), the caption, the replies.
const stats = { ready: false, drawn: 0, received: 0, latencies: [], caption: "", replies: [],
                playing: "" };
window.reactiveGest = stats;
// the picture as a PNG data URL, drawn now (the canvas keeps no drawing buffer)
stats.snapshot = () => {
  renderer.render(scene, camera);
  return canvas.toDataURL("image/png");
};

const canvas = $("view");
// no antialiasing and no kept drawing buffer: a software GL (no GPU) draws half again as
// many frames a second without them
const renderer = new THREE.WebGLRenderer({ canvas, antialias: false });
renderer.setPixelRatio(window.devicePixelRatio);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xeceff2);
scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.set(0.6, 2.5, 2.0);
scene.add(sun);
const camera = new THREE.PerspectiveCamera(30, 1, 0.05, 20);
const controls = new OrbitControls(camera, canvas);
const loader = new GLTFLoader();

let live = null; // { root, nodes } of the live character
let channels = []; // [{ object, path, offset }]
let width = 0;
let poses = []; // recent poses: { seq, t, sent, values, used }
let offset = null; // local clock (s) minus engine time (s), the smallest seen lately
let delay = 0.015; // how far behind the newest pose the drawing runs (s)
let file = null; // { root, mixer, clip, markers, start } of a dropped file being played

function frame(height) {
  // the signer's upper body and sign space, seen from the front (the glTF's +z)
  const s = height / 1.75;
  const centre = new THREE.Vector3(0, 1.26 * s, 0.12 * s);
  const span = 1.3 * s;
  const distance = span / 2 / Math.tan(THREE.MathUtils.degToRad(camera.fov / 2));
  camera.position.set(centre.x, centre.y, centre.z + distance);
  controls.target.copy(centre);
  controls.update();
}

function resize() {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== Math.floor(w * renderer.getPixelRatio()) ||
      canvas.height !== Math.floor(h * renderer.getPixelRatio())) {
    renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(h, 1);
    camera.updateProjectionMatrix();
  }
}

function matte(root) {
  // the file's matte PBR materials as Lambert ones: the same colours, a fraction of the
  // shading cost per pixel (what lets a machine without a GPU keep up)
  const made = new Map();
  root.traverse((o) => {
    if (!o.isMesh) return;
    const m = o.material;
    if (!m.isMeshStandardMaterial || m.map) return; // a textured file keeps its own
    if (!made.has(m)) {
      made.set(m, new THREE.MeshLambertMaterial({ color: m.color.clone(), side: m.side }));
    }
    o.material = made.get(m);
  });
}

async function loadCharacter() {
  const gltf = await loader.loadAsync(withToken("/character.glb"));
  const nodes = await gltf.parser.getDependencies("node");
  matte(gltf.scene);
  live = { root: gltf.scene, nodes };
  scene.add(gltf.scene);
  const extras = gltf.parser.json.scenes[0].extras || {};
  frame(extras.height || 1.75);
}

function bindChannels(stream) {
  let at = 0;
  channels = stream.map(({ node, path }) => {
    const c = { object: live.nodes[node], path, offset: at };
    at += path === "rotation" ? 4 : 3;
    return c;
  });
  width = at;
}

const qa = new THREE.Quaternion(), qb = new THREE.Quaternion();

function pose(a, b, f) {
  // values of poses a and b blended by f in [0, 1]: rotations slerped, the rest lerped
  for (const c of channels) {
    const o = c.offset, x = a.values, y = b.values;
    if (c.path === "rotation") {
      qa.set(x[o], x[o + 1], x[o + 2], x[o + 3]);
      qb.set(y[o], y[o + 1], y[o + 2], y[o + 3]);
      c.object.quaternion.slerpQuaternions(qa, qb, f);
    } else {
      const target = c.path === "translation" ? c.object.position : c.object.scale;
      target.set(x[o] + (y[o] - x[o]) * f, x[o + 1] + (y[o + 1] - x[o + 1]) * f,
                 x[o + 2] + (y[o + 2] - x[o + 2]) * f);
    }
  }
}

function drawLive(now) {
  if (!poses.length || offset === null) return;
  const t = now - offset - delay;
  let b = poses.findIndex((p) => p.t >= t);
  if (b < 0) b = poses.length - 1;
  const a = Math.max(b - 1, 0);
  const pa = poses[a], pb = poses[b];
  const f = pb.t > pa.t ? Math.min(Math.max((t - pa.t) / (pb.t - pa.t), 0), 1) : 1;
  pose(pa, pb, f);
  const shown = f > 0 ? pb : pa; // the newest pose this frame shows something of
  if (!shown.used) {
    shown.used = true;
    stats.latencies.push(performance.timeOrigin + performance.now() - shown.sent);
    if (stats.latencies.length > 5000) stats.latencies.splice(0, 1000);
  }
  poses = poses.slice(Math.max(a - 1, 0)); // keep what later frames can still use
}

function drawFile() {
  const t = (performance.now() - file.start) / 1000;
  file.mixer.setTime(Math.min(t, file.clip.duration));
  let text = "";
  for (const m of file.markers) if (m.time <= t) text = m.caption;
  setCaption(text);
  if (t > file.clip.duration + 0.5) backToLive();
}

function animate() {
  requestAnimationFrame(animate);
  resize();
  const now = performance.now() / 1000;
  if (file) drawFile();
  else drawLive(now);
  renderer.render(scene, camera);
  stats.drawn += 1;
}

function setCaption(text) {
  if (text === stats.caption) return;
  stats.caption = text;
  const box = $("caption");
  box.textContent = "";
  if (text) {
    const span = document.createElement("span");
    span.textContent = text;
    box.appendChild(span);
  }
}

// ---- the WebSocket --------------------------------------------------------------------

let socket = null;

function connect() {
  const scheme = location.protocol === "https:" ? "wss" : "ws";
  socket = new WebSocket(`${scheme}://${location.host}${withToken("/ws")}`);
  socket.binaryType = "arraybuffer";
  socket.onopen = () => { $("status").textContent = "live"; };
  socket.onclose = () => {
    $("status").textContent = "disconnected: retrying";
    setTimeout(connect, 1000);
  };
  socket.onmessage = (msg) => (typeof msg.data === "string" ? onText(JSON.parse(msg.data))
                                                            : onPose(msg.data));
}

function onPose(buffer) {
  const head = new Float64Array(buffer, 0, 3);
  const values = new Float32Array(buffer, 24);
  if (values.length !== width) return;
  const p = { seq: head[0], t: head[1], sent: head[2], values, used: false };
  const last = poses[poses.length - 1];
  if (last && p.t < last.t) poses = []; // the engine restarted: its clock began again
  poses.push(p);
  if (poses.length > 64) poses.shift();
  stats.received += 1;
  const local = performance.now() / 1000;
  // the smallest local-minus-engine time seen, let slowly grow back (clock drift, pauses)
  offset = offset === null ? local - p.t : Math.min(local - p.t, offset + 0.0005);
}

function onText(message) {
  if (message.type === "hello") {
    bindChannels(message.stream);
    delay = 1.5 / (message.rate || 100);
    poses = [];
    offset = null;
    setCaption(message.caption || "");
    stats.ready = true;
  } else if (message.type === "caption") {
    if (!file) setCaption(message.text);
  } else if (message.type === "reply") {
    stats.replies.push(message.reply);
    showReply(message.reply);
  }
}

function send(command) {
  if (!socket || socket.readyState !== WebSocket.OPEN) {
    $("errors").textContent = "not connected to the engine";
    return;
  }
  socket.send(JSON.stringify(command));
}

function showReply(reply) {
  const errors = $("errors");
  if (reply.type !== "error") {
    errors.textContent = "";
    return;
  }
  const lines = (reply.diagnostics || []).map((d) => {
    const where = d.line ? `${d.line}:${d.column}: ` : "";
    return `${where}${d.severity || "error"}: ${d.message}` + (d.text ? `\n    ${d.text}` : "");
  });
  errors.textContent = lines.join("\n") || `refused (${reply.reason})`;
  const first = (reply.diagnostics || []).find((d) => d.line);
  if (first) select(first.line, first.column);
}

function select(line, column) {
  // put the cursor where the first error is
  const box = $("source");
  const rows = box.value.split("\n");
  let at = 0;
  for (let i = 0; i < Math.min(line - 1, rows.length); i++) at += rows[i].length + 1;
  at += Math.max(column - 1, 0);
  box.focus();
  box.setSelectionRange(at, Math.min(at + 1, box.value.length));
}

$("command").addEventListener("submit", (e) => {
  e.preventDefault();
  const text = $("source").value;
  const mode = $("mode").value;
  backToLive();
  send($("kind").value === "id" ? { type: "perform", id: text.trim(), mode }
                                : { type: "perform", qsl: text, mode });
});
$("interrupt").addEventListener("click", () => send({ type: "interrupt" }));
$("live").addEventListener("click", () => backToLive());

// ---- dropped files --------------------------------------------------------------------

function backToLive() {
  if (!file) return;
  scene.remove(file.root);
  file = null;
  live.root.visible = true;
  $("live").hidden = true;
  stats.playing = "";
  $("status").textContent = "live";
}

async function play(buffer, name) {
  const gltf = await loader.parseAsync(buffer, "");
  if (!gltf.animations.length) throw new Error(`${name} holds no animation`);
  matte(gltf.scene);
  backToLive();
  const mixer = new THREE.AnimationMixer(gltf.scene);
  const clip = gltf.animations[0];
  mixer.clipAction(clip).play();
  const extras = (gltf.parser.json.animations || [])[0]?.extras || {};
  file = { root: gltf.scene, mixer, clip, markers: extras.markers || [], start: performance.now() };
  live.root.visible = false;
  scene.add(gltf.scene);
  $("live").hidden = false;
  $("status").textContent = `playing ${name}`;
  stats.playing = name;
}

async function dropped(f) {
  const bytes = await f.arrayBuffer();
  if (f.name.toLowerCase().endsWith(".npz")) {
    const answer = await fetch(withToken("/motion"), { method: "POST", body: bytes });
    if (!answer.ok) throw new Error(`${f.name}: ${await answer.text()}`);
    return play(await answer.arrayBuffer(), f.name);
  }
  return play(bytes, f.name);
}

document.addEventListener("dragover", (e) => { e.preventDefault(); document.body.classList.add("dragging"); });
document.addEventListener("dragleave", () => document.body.classList.remove("dragging"));
document.addEventListener("drop", (e) => {
  e.preventDefault();
  document.body.classList.remove("dragging");
  const f = e.dataTransfer.files[0];
  if (f) dropped(f).catch((err) => { $("errors").textContent = String(err.message || err); });
});

await loadCharacter();
connect();
animate();
