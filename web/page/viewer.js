// viewer.js: the page `headclone web` writes. Loads head.glb with three.js, frames and lights
// it, and wires the morph sliders (morph_panel.js), the clips (clip_panel.js) and the state the
// address asks for (page_state.js).

import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { ClipPanel } from './clip_panel.js';
import { MorphPanel } from './morph_panel.js';
import { readRequest, reportError, reportReady } from './page_state.js';

const GLB = 'head.glb';
const canvas = document.getElementById('view');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true });
renderer.setPixelRatio(window.devicePixelRatio);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x262a30);
const camera = new THREE.PerspectiveCamera(30, 1, 0.01, 100);
const controls = new OrbitControls(camera, canvas);
controls.enableDamping = true;

// Soft light from above and a key light that moves with the camera, so that the face stays lit
// from wherever it is looked at.
scene.add(new THREE.HemisphereLight(0xffffff, 0x404040, 1.6));
const key = new THREE.DirectionalLight(0xffffff, 1.8);
key.position.set(0.5, 0.6, 1);  // camera space: above and to the right of the eye
camera.add(key);
key.target.position.set(0, 0, -1);  // the light's direction is camera space too
camera.add(key.target);
scene.add(camera);

function resize() {
  const width = canvas.clientWidth, height = canvas.clientHeight;
  renderer.setSize(width, height, false);
  camera.aspect = width / Math.max(height, 1);
  camera.updateProjectionMatrix();
}
new ResizeObserver(resize).observe(canvas);

// Puts the head in the middle of the view, seen from the front (+z, glTF's forward), its height
// (or width) filling most of it. The head can be in any unit: the camera's distance and clip
// planes follow its size.
function frame(object) {
  const box = new THREE.Box3().setFromObject(object);
  const size = box.getSize(new THREE.Vector3());
  const center = box.getCenter(new THREE.Vector3());
  const radius = Math.max(size.length() / 2, 1e-6);
  const half = Math.max(size.x, size.y, 1e-6) / 2;
  const distance = (1.15 * half) / Math.tan(THREE.MathUtils.degToRad(camera.fov / 2));
  camera.near = distance / 100;
  camera.far = distance * 100;
  camera.position.copy(center).add(new THREE.Vector3(0, 0, distance));
  camera.updateProjectionMatrix();
  controls.target.copy(center);
  controls.minDistance = radius * 0.5;
  controls.maxDistance = distance * 10;
  controls.update();
  return size;
}

function describe(gltf, morphs, size) {
  const unit = gltf.asset?.extras?.unit === 'm' ? ' m' : '';
  const dims = [size.x, size.y, size.z].map((v) => v.toPrecision(3)).join(' x ');
  const clips = gltf.animations.length;
  return `${morphs.names.length} morph targets, ${clips} clip${clips === 1 ? '' : 's'}; ` +
      `size ${dims}${unit}. Drag to orbit, scroll to zoom.`;
}

async function main() {
  const gltf = await new GLTFLoader().loadAsync(GLB);
  scene.add(gltf.scene);
  const size = frame(gltf.scene);
  resize();

  const clips = new ClipPanel(document.getElementById('clip-list'), gltf.scene, gltf.animations);
  // Moving a slider takes the weights back from a clip.
  const morphs = new MorphPanel(document.getElementById('target-list'), gltf.scene,
                                () => clips.stop());
  document.getElementById('reset-targets').addEventListener('click', () => {
    clips.stop();
    morphs.reset();
  });
  document.getElementById('targets').hidden = morphs.names.length === 0;
  document.getElementById('clips').hidden = gltf.animations.length === 0;
  document.getElementById('message').textContent = describe(gltf, morphs, size);

  // The state the address asks for.
  const request = readRequest(window.location.search);
  for (const { name, weight } of request.targets) {
    if (!morphs.set(name, weight)) throw new Error(`${GLB} has no morph target "${name}"`);
  }
  if (request.clip !== null) {
    const entry = clips.find(request.clip);
    if (!entry) throw new Error(`${GLB} has no clip "${request.clip}"`);
    clips.seek(entry, request.time);
  }

  // One frame: a playing clip advances (the sliders follow it), else the sliders set the weights.
  const timer = new THREE.Timer();
  const draw = (time) => {
    timer.update(time);
    if (clips.update(timer.getDelta())) morphs.follow();
    else morphs.apply();
    controls.update();
    renderer.render(scene, camera);
  };
  // The first frame is drawn at once (headless browsers may run no animation frames before a
  // --dump-dom): the state asked for is on the screen.
  draw();
  reportReady({
    targets: morphs.names,
    clips: gltf.animations.map((clip) => ({ name: clip.name, duration: clip.duration })),
  });
  renderer.setAnimationLoop(draw);
}

// Loading errors name the file (three.js's messages do), the address's errors the glb.
main().catch((error) => reportError(String(error.message ?? error)));
