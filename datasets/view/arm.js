// crisp view: the robot and its scene in 3D from the scene message's geometry (MuJoCo's
// bodies and geoms as the plant compiled them), posed every frame from the joint positions,
// the gripper's opening and the object's pose; the target frame and the end effector's trail.
"use strict";

const kTrailPoints = 600;  // 20 s at 30 Hz
const kContactArrows = 16;  // the plant's snapshot holds at most 16 contacts

// An arrow's length for a force: logarithmic, so a cube's weight (about 0.25 N a corner) and a
// grasp (tens of N) both show: 6 cm at 0.25 N, 8 cm at 1 N, 12 cm at 10 N.
function arrowLength(newtons) { return 0.04 + 0.04 * Math.log10(1 + newtons / 0.1); }

function geomMesh(g) {
  const [r, gr, b, a] = g.rgba;
  const material = new THREE.MeshLambertMaterial({
    color: new THREE.Color(r, gr, b), transparent: a < 1, opacity: a,
    side: g.type === "plane" ? THREE.DoubleSide : THREE.FrontSide });
  const s = g.size;
  const group = new THREE.Group();
  const add = (geometry, rotateToZ) => {
    const mesh = new THREE.Mesh(geometry, material);
    if (rotateToZ) mesh.rotation.x = Math.PI / 2;  // three.js cylinders stand on y, MuJoCo's on z
    group.add(mesh);
    return mesh;
  };
  switch (g.type) {
    case "box": add(new THREE.BoxBufferGeometry(2 * s[0], 2 * s[1], 2 * s[2])); break;
    case "sphere": add(new THREE.SphereBufferGeometry(s[0], 24, 16)); break;
    case "ellipsoid": add(new THREE.SphereBufferGeometry(1, 24, 16)).scale.set(s[0], s[1], s[2]); break;
    case "cylinder": add(new THREE.CylinderBufferGeometry(s[0], s[0], 2 * s[1], 24), true); break;
    case "capsule": {
      add(new THREE.CylinderBufferGeometry(s[0], s[0], 2 * s[1], 24, 1, true), true);
      for (const z of [-s[1], s[1]]) add(new THREE.SphereBufferGeometry(s[0], 24, 16)).position.z = z;
      break;
    }
    case "plane": add(new THREE.PlaneBufferGeometry(s[0] > 0 ? 2 * s[0] : 4, s[1] > 0 ? 2 * s[1] : 4)); break;
    case "mesh": {
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute("position", new THREE.Float32BufferAttribute(g.vertices, 3));
      geometry.setIndex(g.faces);
      geometry.computeVertexNormals();
      add(geometry);
      break;
    }
  }
  group.position.fromArray(g.pos);
  group.quaternion.fromArray(g.quat);
  group.name = g.name;
  return group;
}

class ArmView {
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xdde3ea);
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.01, 20);
    this.camera.up.set(0, 0, 1);
    this.camera.position.set(1.5, 1.1, 1.0);
    this.controls = new THREE.OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.set(0.25, 0, 0.35);
    this.controls.update();
    this.scene.add(new THREE.AmbientLight(0xffffff, 0.55));
    const sun = new THREE.DirectionalLight(0xffffff, 0.65);
    sun.position.set(1, 2, 3);
    this.scene.add(sun);
    this.world = new THREE.Group();
    this.scene.add(this.world);
    this.bodies = [];
    this.ee = new THREE.Vector3();
    this.hasArm = false;
    window.addEventListener("resize", () => this.resize());
    this.resize();
  }

  resize() {
    const w = this.container.clientWidth, h = this.container.clientHeight;
    this.renderer.setSize(w, h);
    this.camera.aspect = w / Math.max(h, 1);
    this.camera.updateProjectionMatrix();
  }

  // The scene message's geometry: a group per body (placed in its parent), a moving group
  // inside it for its joints, the geoms and child bodies inside that.
  build(scene) {
    const g = scene.geometry;
    this.base = new THREE.Group();
    this.world.add(this.base);
    if (g) {
      this.base.position.fromArray(g.base_in_world.pos);
      this.base.quaternion.fromArray(g.base_in_world.quat);
      g.bodies.forEach((b, i) => {
        const placed = new THREE.Group();
        placed.position.fromArray(b.pos);
        placed.quaternion.fromArray(b.quat);
        const moving = new THREE.Group();
        moving.matrixAutoUpdate = false;
        placed.add(moving);
        placed.name = b.name;
        this.bodies.push({ spec: b, placed, moving });
        if (b.object) this.base.add(placed);  // posed by the object's pose, base frame
        else if (i === 0) this.world.add(placed);
        else this.bodies[b.parent].moving.add(placed);
      });
      for (const geom of g.geoms) this.bodies[geom.body].moving.add(geomMesh(geom));
      this.hasArm = g.bodies.some((b) => b.joints.some((j) => j.arm_joint >= 0));
    }
    this.target = new THREE.AxesHelper(0.1);
    this.base.add(this.target);
    const trail = new THREE.BufferGeometry();
    this.trailPositions = new Float32Array(3 * kTrailPoints);
    trail.setAttribute("position", new THREE.BufferAttribute(this.trailPositions, 3));
    trail.setDrawRange(0, 0);
    this.trailCount = 0;
    this.trail = new THREE.Line(trail, new THREE.LineBasicMaterial({ color: 0xd04000 }));
    this.trail.frustumCulled = false;
    this.base.add(this.trail);
    // Contact forces: drawn over everything (a force on a cube's face lies inside the cube).
    this.arrows = [];
    for (let i = 0; i < kContactArrows; ++i) {
      const arrow = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.05,
                                          0x00a0ff, 0.02, 0.014);
      for (const part of [arrow.line, arrow.cone]) {
        part.material.depthTest = false;
        part.renderOrder = 10;
      }
      arrow.visible = false;
      this.base.add(arrow);
      this.arrows.push(arrow);
    }
  }

  // A state's contacts ([x, y, z, fx, fy, fz, body, other], base frame): an arrow at each
  // point along the force on `body`. Returns the number drawn and the largest force.
  showContacts(contacts) {
    let drawn = 0, largest = 0;
    const direction = new THREE.Vector3();
    for (let i = 0; i < this.arrows.length; ++i) {
      const c = contacts && i < contacts.length ? contacts[i] : null;
      const arrow = this.arrows[i];
      direction.set(c ? c[3] : 0, c ? c[4] : 0, c ? c[5] : 0);
      const newtons = direction.length();
      arrow.visible = c !== null && newtons > 0.01;
      if (!arrow.visible) continue;
      ++drawn;
      largest = Math.max(largest, newtons);
      arrow.position.set(c[0], c[1], c[2]);
      arrow.setDirection(direction.normalize());
      arrow.setLength(arrowLength(newtons), 0.02, 0.014);
    }
    return { drawn, largest };
  }

  // A state message: joints (q, half the gripper's opening per finger), object, target.
  pose(state) {
    const matrix = new THREE.Matrix4(), step = new THREE.Matrix4();
    const axis = new THREE.Vector3();
    for (const body of this.bodies) {
      matrix.identity();
      for (const j of body.spec.joints) {
        const value = j.arm_joint >= 0 ? state.q[j.arm_joint]
                    : j.finger && state.gripper ? state.gripper[0] / 2 : 0;
        axis.fromArray(j.axis);
        if (j.type === "slide") {
          step.makeTranslation(axis.x * value, axis.y * value, axis.z * value);
        } else {
          // About the axis through the joint's position.
          const p = j.pos;
          step.makeTranslation(p[0], p[1], p[2])
            .multiply(new THREE.Matrix4().makeRotationAxis(axis, value))
            .multiply(new THREE.Matrix4().makeTranslation(-p[0], -p[1], -p[2]));
        }
        matrix.multiply(step);
      }
      body.moving.matrix.copy(matrix);
      body.moving.matrixWorldNeedsUpdate = true;
      if (body.spec.object && state.object) {
        body.placed.position.fromArray(state.object, 0);
        body.placed.quaternion.fromArray(state.object, 3);
      }
    }
    this.target.position.fromArray(state.target, 0);
    this.target.quaternion.fromArray(state.target, 3);
    this.ee.fromArray(state.ee, 0);
  }

  // The end effector's trail: the newest kTrailPoints positions.
  addTrailPoint(ee) {
    if (this.trailCount === kTrailPoints) {
      this.trailPositions.copyWithin(0, 3);
      --this.trailCount;
    }
    this.trailPositions.set(ee.slice(0, 3), 3 * this.trailCount++);
    this.trail.geometry.setDrawRange(0, this.trailCount);
    this.trail.geometry.attributes.position.needsUpdate = true;
  }

  clearTrail() {
    this.trailCount = 0;
    this.trail.geometry.setDrawRange(0, 0);
  }

  // Renders; returns where the end effector is on the page (CSS pixels), for tests.
  render() {
    this.controls.update();
    this.renderer.render(this.scene, this.camera);
    if (!this.base) return null;
    this.scene.updateMatrixWorld();
    const p = this.ee.clone().applyMatrix4(this.base.matrixWorld).project(this.camera);
    const rect = this.renderer.domElement.getBoundingClientRect();
    const u = (p.x + 1) / 2, v = (1 - p.y) / 2;
    return { u, v, x: rect.left + u * rect.width, y: rect.top + v * rect.height };
  }
}
