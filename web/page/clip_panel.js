// clip_panel.js: the glb's animation clips, each with play/pause and a scrub bar.
//
// One clip is active at a time; while it is (playing or paused) it drives the morph weights
// through three.js's AnimationMixer. Stopping it (or moving a morph slider, see viewer.js) hands
// the weights back to the sliders.

import * as THREE from 'three';

export class ClipPanel {
  /**
   * @param {HTMLElement} container  where the clips go
   * @param {THREE.Object3D} scene  the loaded glb (the mixer's root)
   * @param {THREE.AnimationClip[]} clips  gltf.animations
   */
  constructor(container, scene, clips) {
    this.mixer = new THREE.AnimationMixer(scene);
    this.clips = clips.map((clip) => this.addClip(container, clip));
    this.active = null;  // the entry of the active clip
  }

  // A clip's row: its name and duration, a play/pause button and a scrub bar.
  addClip(container, clip) {
    const entry = { clip, action: this.mixer.clipAction(clip) };
    const box = document.createElement('div');
    box.className = 'clip';
    const title = document.createElement('div');
    title.textContent = `${clip.name || 'clip'} (${clip.duration.toFixed(2)} s)`;
    entry.button = document.createElement('button');
    entry.button.type = 'button';
    entry.button.textContent = 'play';
    entry.button.addEventListener('click', () => {
      if (this.active === entry && !entry.action.paused) this.pause();
      else this.play(entry);
    });
    const row = document.createElement('div');
    row.className = 'row';
    entry.scrub = Object.assign(document.createElement('input'), {
      type: 'range', min: 0, max: clip.duration, step: 'any', value: 0,
    });
    entry.scrub.setAttribute('aria-label', `${clip.name} time`);
    entry.time = document.createElement('output');
    entry.scrub.addEventListener('input', () => this.seek(entry, Number(entry.scrub.value)));
    row.append(entry.scrub, entry.time);
    box.append(title, entry.button, row);
    container.append(box);
    this.showTime(entry);
    return entry;
  }

  /** The clip entry at `key`: its index, or its name; undefined when there is none. */
  find(key) {
    const index = Number(key);
    if (Number.isInteger(index) && String(index) === String(key)) return this.clips[index];
    return this.clips.find((entry) => entry.clip.name === key);
  }

  /** Plays `entry` from where its scrub bar is (others stop). */
  play(entry) {
    this.activate(entry);
    entry.action.paused = false;
    entry.button.textContent = 'pause';
  }

  /** Pauses the active clip where it is. */
  pause() {
    if (!this.active) return;
    this.active.action.paused = true;
    this.active.button.textContent = 'play';
  }

  /** Shows `entry` paused at `time` seconds. */
  seek(entry, time) {
    this.activate(entry);
    this.pause();
    entry.action.time = Math.min(Math.max(time, 0), entry.clip.duration);
    this.mixer.update(0);
    this.showTime(entry);
  }

  /** Stops the active clip: the weights go back to the sliders. */
  stop() {
    if (!this.active) return;
    this.active.button.textContent = 'play';
    this.mixer.stopAllAction();
    this.active = null;
  }

  /** Advances a playing clip by `seconds`; true while a clip drives the weights. */
  update(seconds) {
    if (!this.active) return false;
    this.mixer.update(seconds);
    this.showTime(this.active);
    return true;
  }

  // Makes `entry` the one clip the mixer plays, keeping its time.
  activate(entry) {
    if (this.active === entry) return;
    const time = Number(entry.scrub.value);
    this.stop();
    this.active = entry;
    entry.action.reset();
    entry.action.time = time;
    entry.action.play();
  }

  showTime(entry) {
    entry.scrub.value = entry.action.time;
    entry.time.value = entry.action.time.toFixed(2);
  }
}
