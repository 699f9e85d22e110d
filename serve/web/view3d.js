// The 3-D view: floor, robot (MuJoCo geoms, or a pendulum and feet for the ideal robot), and the
// markers of the controller: footsteps taken, planned landing, next steps, support polygon, CoM,
// CP, ZMP, push arrows. World frame z up, metres.
import * as THREE from '/three/build/three.module.js';
import { OrbitControls } from '/three/examples/jsm/controls/OrbitControls.js';

const COLORS = { com: 0xffd24a, cp: 0xff4a4a, zmp: 0x4aff7a, zmpRef: 0x2f9e55, landing: 0xff9a2f,
  plan: 0x7a8cff, step: 0x8a8f99, support: 0x4af0ff, push: 0xff3af0, pull: 0x3af0ff };

function soleOutline(sole, color, opacity = 1) {
  const g = new THREE.BufferGeometry();
  const pts = [];
  for (const [x, y] of sole) pts.push(x, y, 0);
  g.setAttribute('position', new THREE.Float32BufferAttribute(pts, 3));
  return new THREE.LineLoop(g, new THREE.LineBasicMaterial({ color, transparent: opacity < 1, opacity }));
}

function clearGroup(g) { while (g.children.length) g.remove(g.children[0]); }

function setPose(obj, p, z = 0.002) { obj.position.set(p[0], p[1], z); obj.rotation.set(0, 0, p[2]); }

function hull(points) {  // convex hull (monotone chain) of [x, y] points
  const p = points.slice().sort((a, b) => a[0] - b[0] || a[1] - b[1]);
  const cross = (o, a, b) => (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  const lower = [], upper = [];
  for (const q of p) { while (lower.length >= 2 && cross(lower[lower.length - 2], lower[lower.length - 1], q) <= 0) lower.pop(); lower.push(q); }
  for (const q of p.reverse()) { while (upper.length >= 2 && cross(upper[upper.length - 2], upper[upper.length - 1], q) <= 0) upper.pop(); upper.push(q); }
  return lower.slice(0, -1).concat(upper.slice(0, -1));
}

function placed(sole, pose) {
  const c = Math.cos(pose[2]), s = Math.sin(pose[2]);
  return sole.map(([x, y]) => [pose[0] + c * x - s * y, pose[1] + s * x + c * y]);
}

function geomMesh(g) {
  const mat = new THREE.MeshStandardMaterial({ color: new THREE.Color(g.rgba[0], g.rgba[1], g.rgba[2]),
    transparent: g.rgba[3] < 1, opacity: g.rgba[3], roughness: 0.6, metalness: 0.1 });
  const [a, b, c] = g.size;
  if (g.type === 'box') return new THREE.Mesh(new THREE.BoxBufferGeometry(2 * a, 2 * b, 2 * c), mat);
  if (g.type === 'sphere') return new THREE.Mesh(new THREE.SphereBufferGeometry(a, 20, 14), mat);
  if (g.type === 'ellipsoid') { const m = new THREE.Mesh(new THREE.SphereBufferGeometry(1, 20, 14), mat); m.scale.set(a, b, c); return m; }
  const grp = new THREE.Group();  // capsule and cylinder: along the local z axis
  const cyl = new THREE.Mesh(new THREE.CylinderBufferGeometry(a, a, 2 * b, 16), mat);
  cyl.rotation.x = Math.PI / 2;
  grp.add(cyl);
  if (g.type === 'capsule') for (const z of [-b, b]) {
    const s = new THREE.Mesh(new THREE.SphereBufferGeometry(a, 16, 10), mat); s.position.z = z; grp.add(s);
  }
  return grp;
}

export class View3D {
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0x2a2e36);
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.02, 100);
    this.camera.up.set(0, 0, 1);
    this.camera.position.set(-1.2, -1.6, 1.1);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.set(0, 0, 0.35);
    this.controls.update();
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x404050, 0.9));
    const sun = new THREE.DirectionalLight(0xffffff, 0.7); sun.position.set(2, -3, 5); this.scene.add(sun);
    const grid = new THREE.GridHelper(20, 80, 0x556070, 0x3a414c); grid.rotation.x = Math.PI / 2; this.scene.add(grid);
    const floor = new THREE.Mesh(new THREE.PlaneBufferGeometry(20, 20), new THREE.MeshStandardMaterial({ color: 0x30353f, roughness: 1 }));
    floor.position.z = -0.001; this.scene.add(floor);
    this.floorPlane = new THREE.Plane(new THREE.Vector3(0, 0, 1), 0);
    this.robot = new THREE.Group(); this.scene.add(this.robot);
    this.markers = new THREE.Group(); this.scene.add(this.markers);
    this.steps = []; this.lastFeet = null; this.follow = true; this.arrows = [];
    this.resize(); window.addEventListener('resize', () => this.resize());
  }

  resize() {
    const w = this.container.clientWidth || 800, h = this.container.clientHeight || 600;
    this.renderer.setSize(w, h); this.camera.aspect = w / h; this.camera.updateProjectionMatrix();
  }

  // Builds the robot and the markers for a scene ({sim, geoms, sole, com_height}).
  setScene(scene) {
    this.sole = scene.sole.length ? scene.sole : [[0.08, 0.036], [-0.08, 0.036], [-0.08, -0.036], [0.08, -0.036]];
    clearGroup(this.robot); clearGroup(this.markers); this.steps = [];
    this.geoms = scene.geoms.map(g => { const m = geomMesh(g); this.robot.add(m); return m; });
    const sphere = (r, color) => new THREE.Mesh(new THREE.SphereBufferGeometry(r, 16, 12), new THREE.MeshBasicMaterial({ color }));
    const disc = (r, color) => new THREE.Mesh(new THREE.CircleBufferGeometry(r, 24), new THREE.MeshBasicMaterial({ color, side: THREE.DoubleSide }));
    this.pendulum = new THREE.Group();
    if (!this.geoms.length) {  // the ideal robot: a point mass on a massless leg, and two soles
      this.mass = sphere(0.05, 0xd8dce6); this.pendulum.add(this.mass);
      this.leg = new THREE.Mesh(new THREE.CylinderBufferGeometry(0.008, 0.008, 1, 8), new THREE.MeshStandardMaterial({ color: 0xaab0bb }));
      this.pendulum.add(this.leg);
      this.torso = new THREE.Mesh(new THREE.BoxBufferGeometry(0.1, 0.16, 0.02), new THREE.MeshStandardMaterial({ color: 0x6a7490 }));
      this.pendulum.add(this.torso);
      const footGeom = new THREE.BoxBufferGeometry(0.16, 0.072, 0.012);
      this.lfoot = new THREE.Mesh(footGeom, new THREE.MeshStandardMaterial({ color: 0x9aa4c0 }));
      this.rfoot = new THREE.Mesh(footGeom, new THREE.MeshStandardMaterial({ color: 0xc0a49a }));
      this.pendulum.add(this.lfoot, this.rfoot);
      this.robot.add(this.pendulum);
    }
    this.comDot = disc(0.018, COLORS.com); this.cpDot = disc(0.02, COLORS.cp);
    this.zmpDot = disc(0.016, COLORS.zmp); this.zmpRefDot = disc(0.01, COLORS.zmpRef);
    this.comBall = sphere(0.02, COLORS.com);
    this.markers.add(this.comDot, this.cpDot, this.zmpDot, this.zmpRefDot, this.comBall);
    this.landing = soleOutline(this.sole, COLORS.landing); this.markers.add(this.landing);
    this.plan = [];
    for (let i = 0; i < 10; i++) { const o = soleOutline(this.sole, COLORS.plan, 0.6); o.visible = false; this.plan.push(o); this.markers.add(o); }
    this.support = new THREE.LineLoop(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: COLORS.support }));
    this.markers.add(this.support);
    this.stepGroup = new THREE.Group(); this.markers.add(this.stepGroup);
    this.lastFeet = null;
  }

  // Draws a state ({com, cp, zmp, zmp_ref, yaw, lfoot, rfoot, landing, plan, support, swing, geoms}).
  update(s) {
    if (!this.sole) return;
    const zc = s.com[2];
    if (this.geoms.length && s.geoms && s.geoms.length === 7 * this.geoms.length) {
      this.geoms.forEach((m, i) => {
        const g = s.geoms.slice(7 * i, 7 * i + 7);
        m.position.set(g[0], g[1], g[2]); m.quaternion.set(g[4], g[5], g[6], g[3]);
      });
    } else if (this.mass) {
      this.mass.position.set(s.com[0], s.com[1], zc);
      this.torso.position.set(s.com[0], s.com[1], zc + 0.06); this.torso.rotation.set(0, 0, s.yaw);
      const base = new THREE.Vector3(s.zmp[0], s.zmp[1], 0), top = new THREE.Vector3(s.com[0], s.com[1], zc);
      const d = top.clone().sub(base);
      this.leg.position.copy(base.clone().add(top).multiplyScalar(0.5));
      this.leg.scale.set(1, d.length(), 1);
      this.leg.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), d.normalize());
      const swingLeft = s.support === 1, swingRight = s.support === 0;
      setPose(this.lfoot, swingLeft ? [s.swing[0], s.swing[1], s.lfoot[2]] : s.lfoot, (swingLeft ? s.swing[2] : 0) + 0.006);
      setPose(this.rfoot, swingRight ? [s.swing[0], s.swing[1], s.rfoot[2]] : s.rfoot, (swingRight ? s.swing[2] : 0) + 0.006);
    }
    this.comDot.position.set(s.com[0], s.com[1], 0.003); this.comBall.position.set(s.com[0], s.com[1], zc);
    this.cpDot.position.set(s.cp[0], s.cp[1], 0.004);
    this.zmpDot.position.set(s.zmp[0], s.zmp[1], 0.005); this.zmpRefDot.position.set(s.zmp_ref[0], s.zmp_ref[1], 0.006);
    setPose(this.landing, s.landing, 0.003);
    this.plan.forEach((o, i) => { o.visible = i < s.plan.length; if (o.visible) setPose(o, s.plan[i], 0.002); });
    const l = placed(this.sole, s.lfoot), r = placed(this.sole, s.rfoot);
    const poly = s.support === 0 ? l : s.support === 1 ? r : hull(l.concat(r));
    const pts = []; for (const [x, y] of poly) pts.push(x, y, 0.004);
    this.support.geometry.setAttribute('position', new THREE.Float32BufferAttribute(pts, 3));
    this.recordSteps(s);
    if (this.follow) {
      const t = this.controls.target, dx = s.com[0] - t.x, dy = s.com[1] - t.y;
      t.x += dx; t.y += dy; this.camera.position.x += dx; this.camera.position.y += dy;
    }
  }

  recordSteps(s) {  // an outline where a foot was placed: each change of a foot's pose
    const key = f => f.map(v => v.toFixed(3)).join(',');
    const feet = [key(s.lfoot), key(s.rfoot)];
    if (this.lastFeet) [s.lfoot, s.rfoot].forEach((f, i) => {
      if (feet[i] !== this.lastFeet[i]) {
        const o = soleOutline(this.sole, COLORS.step, 0.8); setPose(o, f, 0.001); this.stepGroup.add(o);
        if (this.stepGroup.children.length > 80) this.stepGroup.remove(this.stepGroup.children[0]);
      }
    });
    this.lastFeet = feet;
  }

  clearSteps() { clearGroup(this.stepGroup); this.lastFeet = null; }

  // An arrow from `from` (3-vector) along `vec` (2-vector in the floor plane), for `seconds`.
  arrow(from, vec, color, seconds = 1.5) {
    const len = Math.hypot(vec[0], vec[1]); if (len < 1e-6) return;
    const a = new THREE.ArrowHelper(new THREE.Vector3(vec[0] / len, vec[1] / len, 0), new THREE.Vector3(...from), len, color, 0.06, 0.04);
    this.scene.add(a); this.arrows.push({ a, until: performance.now() + 1000 * seconds });
  }

  // The floor point under a pointer event, or null.
  floorPoint(ev) {
    const rect = this.renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((ev.clientX - rect.left) / rect.width) * 2 - 1, -((ev.clientY - rect.top) / rect.height) * 2 + 1);
    const ray = new THREE.Raycaster(); ray.setFromCamera(ndc, this.camera);
    const p = new THREE.Vector3(); return ray.ray.intersectPlane(this.floorPlane, p) ? p : null;
  }

  // True when the pointer is on the robot (its meshes, or within 0.15 m of the CoM).
  onRobot(ev, com) {
    const rect = this.renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((ev.clientX - rect.left) / rect.width) * 2 - 1, -((ev.clientY - rect.top) / rect.height) * 2 + 1);
    const ray = new THREE.Raycaster(); ray.setFromCamera(ndc, this.camera);
    if (ray.intersectObject(this.robot, true).length) return true;
    return com && ray.ray.distanceToPoint(new THREE.Vector3(...com)) < 0.15;
  }

  render() {
    const now = performance.now();
    this.arrows = this.arrows.filter(({ a, until }) => { if (now < until) return true; this.scene.remove(a); return false; });
    this.controls.update(); this.renderer.render(this.scene, this.camera);
  }
}
