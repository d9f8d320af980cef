// morph_panel.js: a slider per morph target of the head.
//
// The names come from the glb: glTF keeps them in mesh.extras.targetNames, which three.js's
// GLTFLoader turns into each mesh's morphTargetDictionary (name -> index). A head is one glTF mesh
// with a primitive per part (skin, hair, eyes, ...), so one name drives the same target of every
// part. glTF stores no range for a weight: the sliders span -1..1, which covers headclone's MPAs
// (two-sided ones such as look_left go below 0) and 0..1 targets alike.

export class MorphPanel {
  /**
   * @param {HTMLElement} container  where the sliders go
   * @param {THREE.Object3D} scene  the loaded glb
   * @param {function} onInput  called when the user moves a slider or resets them
   */
  constructor(container, scene, onInput) {
    this.entries = new Map();  // name -> {slots: [{mesh, index}], input, output}
    scene.traverse((object) => {
      if (!object.isMesh || !object.morphTargetDictionary) return;
      for (const [name, index] of Object.entries(object.morphTargetDictionary)) {
        if (!this.entries.has(name)) this.entries.set(name, { slots: [] });
        this.entries.get(name).slots.push({ mesh: object, index });
      }
    });
    for (const [name, entry] of this.entries) {
      const row = document.createElement('div');
      row.className = 'row';
      const label = document.createElement('label');
      label.textContent = name;
      label.title = name;
      entry.input = Object.assign(document.createElement('input'), {
        type: 'range', min: -1, max: 1, step: 0.01, value: 0,
      });
      entry.input.id = label.htmlFor = 'target-' + name;
      entry.output = document.createElement('output');
      entry.input.addEventListener('input', () => {
        this.show(name, Number(entry.input.value));
        onInput();
      });
      row.append(label, entry.input, entry.output);
      container.append(row);
      this.show(name, 0);
    }
  }

  /** The target names in the order of the glb. */
  get names() {
    return [...this.entries.keys()];
  }

  /** Sets target `name`'s slider to `weight`; false when the head has no such target. */
  set(name, weight) {
    if (!this.entries.has(name)) return false;
    this.show(name, weight);
    return true;
  }

  /** Every slider back to 0. */
  reset() {
    for (const name of this.entries.keys()) this.show(name, 0);
  }

  /** Writes the sliders' weights into the meshes (when no clip drives them). */
  apply() {
    for (const entry of this.entries.values()) {
      const weight = Number(entry.input.value);
      for (const { mesh, index } of entry.slots) mesh.morphTargetInfluences[index] = weight;
    }
  }

  /** Moves the sliders to the weights a clip has put into the meshes. */
  follow() {
    for (const [name, entry] of this.entries) {
      const { mesh, index } = entry.slots[0];
      this.show(name, mesh.morphTargetInfluences[index]);
    }
  }

  // A slider and its number.
  show(name, weight) {
    const entry = this.entries.get(name);
    entry.input.value = weight;
    entry.output.value = Number(weight).toFixed(2);
  }
}
