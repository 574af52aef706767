// The 3D replay of report.html (nullspace-report, src/replay.rs writes the data). z is up and
// lengths are metres. Drag to orbit, shift-drag or right-drag to pan, wheel to zoom; Space plays
// and pauses. `#replay&t=12` in the URL shows the replay alone, filling the window, at t = 12 s.
// `data-replay` on #replay says "ready", or why the replay could not be drawn.
(function () {
  'use strict';
  const root = document.getElementById('replay');
  const status = document.getElementById('replay-status');
  const fail = (why) => {
    root.setAttribute('data-replay', 'failed: ' + why);
    status.textContent = 'The 3D replay could not be drawn: ' + why + '.';
  };
  if (typeof THREE === 'undefined') return fail('three.js did not load');
  let data;
  try {
    data = JSON.parse(document.getElementById('replay-data').textContent);
  } catch (e) {
    return fail('its data do not parse (' + e.message + ')');
  }
  const runs = data.runs.filter((r) => r.t.length > 0);
  if (runs.length === 0) return fail('no frames to show');

  const view = document.getElementById('replay-view');
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    return fail('WebGL is not available in this browser');
  }
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0xfbfbfb);
  view.appendChild(renderer.domElement);

  const scene = new THREE.Scene();
  scene.add(new THREE.HemisphereLight(0xffffff, 0x888888, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  scene.add(sun, sun.target);
  sun.position.set(3, -4, 8);

  // Geometry: three.js's cylinders and capsules lie along y; ours along z.
  const alongZ = (g) => g.rotateX(Math.PI / 2);
  const geometry = (s) => {
    switch (s.kind) {
      case 'box': return new THREE.BoxGeometry(s.size[0], s.size[1], s.size[2]);
      case 'sphere': return new THREE.SphereGeometry(s.radius, 24, 16);
      case 'cylinder': return alongZ(new THREE.CylinderGeometry(s.radius, s.radius, s.length, 32));
      case 'capsule': return alongZ(new THREE.CapsuleGeometry(s.radius, s.length, 6, 16));
      case 'hull': return hull(points(s.points));
      default: return null;
    }
  };
  // A mesh's convex hull; its vertices as dots when they span no volume.
  const hull = (vertices) => {
    try {
      const g = new ThreeConvexGeometry(vertices);
      if (g.attributes.position.count > 0) return g;
    } catch (e) { /* flat or too few points */ }
    const g = new THREE.BufferGeometry().setFromPoints(vertices);
    g.isPoints = true;
    return g;
  };
  const place = (object, p, offset) => {
    object.position.set(p[offset], p[offset + 1], p[offset + 2]);
    object.quaternion.set(p[offset + 3], p[offset + 4], p[offset + 5], p[offset + 6]);
  };
  const points = (flat) => {
    const out = [];
    for (let i = 0; i + 2 < flat.length; i += 3) out.push(new THREE.Vector3(flat[i], flat[i + 1], flat[i + 2]));
    return out;
  };
  const line = (flat, color, dashed) => {
    const g = new THREE.BufferGeometry().setFromPoints(points(flat));
    const m = dashed
      ? new THREE.LineDashedMaterial({ color: color, dashSize: 0.04, gapSize: 0.03 })
      : new THREE.LineBasicMaterial({ color: color });
    const l = new THREE.Line(g, m);
    if (dashed) l.computeLineDistances();
    return l;
  };

  // Extent of everything drawn: the floor grid, the labels and the camera follow it.
  const box = new THREE.Box3();
  const grow = (flat) => points(flat).forEach((p) => box.expandByPoint(p));
  grow(data.desired);
  runs.forEach((r) => { grow(r.tool); r.lines.forEach((f) => f.forEach(grow)); });
  data.obstacles.forEach((o) => box.expandByPoint(new THREE.Vector3(o.pose[0], o.pose[1], o.pose[2])));
  box.expandByPoint(new THREE.Vector3(0, 0, 0));
  const size = box.getSize(new THREE.Vector3());
  const span = Math.max(size.x, size.y, size.z, 0.5);

  // Obstacles, translucent grey with dark edges.
  data.obstacles.forEach((o) => {
    const g = geometry(o);
    if (!g) return;
    if (g.isPoints) {
      // A flat mesh obstacle's vertices as dots.
      const dots = new THREE.Points(g, new THREE.PointsMaterial({ color: 0x555555, size: 0.02 }));
      place(dots, o.pose, 0);
      scene.add(dots);
      return;
    }
    const mesh = new THREE.Mesh(g, new THREE.MeshLambertMaterial({ color: 0x8c8c8c, transparent: true, opacity: 0.45, depthWrite: false }));
    mesh.add(new THREE.LineSegments(new THREE.EdgesGeometry(g, 30), new THREE.LineBasicMaterial({ color: 0x555555 })));
    place(mesh, o.pose, 0);
    scene.add(mesh);
  });

  // The floor: a grid of round steps over the extent, numbered in metres, and labelled axes.
  const step = span > 8 ? 2 : span > 3 ? 1 : span > 1.2 ? 0.5 : 0.25;
  const x0 = Math.floor(box.min.x / step - 1) * step, x1 = Math.ceil(box.max.x / step + 1) * step;
  const y0 = Math.floor(box.min.y / step - 1) * step, y1 = Math.ceil(box.max.y / step + 1) * step;
  const z1 = Math.max(Math.ceil(box.max.z / step) * step, step);
  const grid = [];
  for (let x = x0; x <= x1 + 1e-9; x += step) grid.push(x, y0, 0, x, y1, 0);
  for (let y = y0; y <= y1 + 1e-9; y += step) grid.push(x0, y, 0, x1, y, 0);
  const gridGeometry = new THREE.BufferGeometry();
  gridGeometry.setAttribute('position', new THREE.Float32BufferAttribute(grid, 3));
  scene.add(new THREE.LineSegments(gridGeometry, new THREE.LineBasicMaterial({ color: 0xd0d0d0 })));
  const axis = (ends, color) => scene.add(line(ends.length === 6 ? ends : [x0, y0, 0].concat(ends), color, false));
  axis([x1, y0, 0], 0xc03030);
  axis([x0, y1, 0], 0x30a030);
  axis([x0, y1, 0, x0, y1, z1], 0x3333cc);
  // A label at a point, shifted on screen by `anchor` (in label sizes; [0.5, 0.5] centres it).
  const label = (text, x, y, z, color, anchor) => {
    const canvas = document.createElement('canvas');
    const ctx = canvas.getContext('2d');
    const font = 'bold 40px sans-serif';
    ctx.font = font;
    canvas.width = Math.ceil(ctx.measureText(text).width) + 8;
    canvas.height = 52;
    Object.assign(ctx, { font: font, fillStyle: color, textBaseline: 'middle' });
    ctx.fillText(text, 4, 26);
    const texture = new THREE.CanvasTexture(canvas);
    texture.colorSpace = THREE.SRGBColorSpace;
    // A constant size on screen, whatever the zoom.
    const sprite = new THREE.Sprite(new THREE.SpriteMaterial({ map: texture, depthWrite: false, sizeAttenuation: false }));
    sprite.scale.set(0.017 * canvas.width / canvas.height, 0.017, 1);
    sprite.center.set(anchor[0], anchor[1]);
    sprite.position.set(x, y, z);
    scene.add(sprite);
  };
  const metres = (v) => String(Math.round(v * 100) / 100);
  for (let x = x0 + step; x < x1 - 1e-9; x += step) label(metres(x), x, y0, 0, '#333', [0.5, 1.4]);
  for (let y = y0 + step; y < y1 - 1e-9; y += step) label(metres(y), x0, y, 0, '#333', [1.3, 0.5]);
  for (let z = step; z <= z1 + 1e-9; z += step) label(metres(z), x0, y1, z, '#333', [1.3, 0.5]);
  // Axis titles halfway between two numbers near the middle of their edge.
  const between = (a, b) => a + step * (Math.floor(Math.round((b - a) / step) / 2) + 0.5);
  label('x [m]', between(x0, x1), y0, 0, '#c03030', [0.5, 1.4]);
  label('y [m]', x0, between(y0, y1), 0, '#30a030', [1.2, 0.5]);
  label('z [m]', x0, y1, z1, '#3333cc', [0.5, -0.4]);

  // The desired path (dashed green) and a marker at its current point.
  scene.add(line(data.desired, data.desiredColor, true));
  // Links as thick as about 1/80 of the robot (at its first frame), 4 to 20 mm.
  const first = new THREE.Box3();
  runs[0].lines[0].forEach((l) => points(l).forEach((p) => first.expandByPoint(p)));
  const linkRadius = Math.max(0.004, Math.min(0.02, first.getSize(new THREE.Vector3()).length() / 80));
  const target = new THREE.Mesh(new THREE.SphereGeometry(linkRadius * 1.6, 16, 12), new THREE.MeshBasicMaterial({ color: data.desiredColor }));
  scene.add(target);

  // Each run: its tool path, platform path and robot, in its solver colour.
  const unitCylinder = new THREE.CylinderGeometry(1, 1, 1, 12);
  const up = new THREE.Vector3(0, 1, 0);
  const models = runs.map((r) => {
    const group = new THREE.Group();
    const color = new THREE.Color(r.color);
    // The tool path: faint in full, solid up to the time shown.
    const whole = line(r.tool, color, false);
    Object.assign(whole.material, { transparent: true, opacity: 0.3 });
    const trail = line(r.tool, color, false);
    group.add(whole, trail);
    if (r.base) group.add(line(r.base, color, true));
    const solid = new THREE.MeshLambertMaterial({ color: color.clone().multiplyScalar(0.75) });
    const shell = new THREE.MeshLambertMaterial({ color: color, transparent: true, opacity: 0.35, depthWrite: false });
    const platform = new THREE.MeshLambertMaterial({ color: color, transparent: true, opacity: 0.6, depthWrite: false });
    const shapes = r.shapes.map((s) => {
      const g = geometry(s);
      const mesh = g && g.isPoints
        ? new THREE.Points(g, new THREE.PointsMaterial({ color: color, size: 4, sizeAttenuation: false }))
        : new THREE.Mesh(g || new THREE.BufferGeometry(), s.footprint ? platform : shell);
      group.add(mesh);
      return mesh;
    });
    const segments = [];
    r.lines[0].forEach((l) => {
      for (let i = 3; i < l.length; i += 3) {
        const m = new THREE.Mesh(unitCylinder, solid);
        group.add(m);
        segments.push(m);
      }
    });
    const joints = points(r.joints[0]).map(() => {
      const m = new THREE.Mesh(new THREE.SphereGeometry(linkRadius * 1.7, 16, 12), solid);
      group.add(m);
      return m;
    });
    const tool = new THREE.Mesh(new THREE.SphereGeometry(linkRadius * 1.4, 16, 12), new THREE.MeshBasicMaterial({ color: color }));
    group.add(tool);
    scene.add(group);
    return { run: r, group, shapes, segments, joints, tool, trail };
  });

  // The frame of run `r` shown at time `t`: the last one at or before it.
  const frameAt = (r, t) => {
    let lo = 0, hi = r.t.length - 1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (r.t[mid] <= t + 1e-9) lo = mid; else hi = mid - 1;
    }
    return lo;
  };
  const a = new THREE.Vector3(), b = new THREE.Vector3();
  const pose = (m, k) => {
    const r = m.run;
    m.shapes.forEach((mesh, i) => place(mesh, r.poses[k], 7 * i));
    let s = 0;
    r.lines[k].forEach((l) => {
      for (let i = 3; i + 2 < l.length && s < m.segments.length; i += 3, s++) {
        a.set(l[i - 3], l[i - 2], l[i - 1]);
        b.set(l[i], l[i + 1], l[i + 2]);
        const seg = m.segments[s];
        const length = a.distanceTo(b);
        seg.visible = length > 1e-6;
        seg.position.copy(a).add(b).multiplyScalar(0.5);
        seg.quaternion.setFromUnitVectors(up, b.clone().sub(a).normalize());
        seg.scale.set(linkRadius, length, linkRadius);
      }
    });
    const js = r.joints[k];
    m.joints.forEach((j, i) => j.position.set(js[3 * i], js[3 * i + 1], js[3 * i + 2]));
    m.tool.position.set(r.tool[3 * k], r.tool[3 * k + 1], r.tool[3 * k + 2]);
    m.trail.geometry.setDrawRange(0, k + 1);
  };

  // Camera and orbit about `centre`: azimuth and elevation in radians, distance in metres.
  const camera = new THREE.PerspectiveCamera(30, 1, span * 0.01, span * 50);
  camera.up.set(0, 0, 1);
  const centre = box.getCenter(new THREE.Vector3());
  // Far enough that the sphere about everything drawn fills the narrower field of view.
  const fit = () => {
    const half = THREE.MathUtils.degToRad(camera.fov / 2);
    const narrow = Math.min(half, Math.atan(Math.tan(half) * camera.aspect));
    return 1.1 * Math.max(size.length() / 2, 0.3) / Math.sin(narrow);
  };
  const home = { az: -Math.PI / 3, el: 0.6, dist: span * 2, centre: centre.clone() };
  const orbit = { az: home.az, el: home.el, dist: home.dist, centre: centre.clone() };
  const aim = () => {
    const c = Math.cos(orbit.el);
    camera.position.set(
      orbit.centre.x + orbit.dist * c * Math.cos(orbit.az),
      orbit.centre.y + orbit.dist * c * Math.sin(orbit.az),
      orbit.centre.z + orbit.dist * Math.sin(orbit.el));
    camera.lookAt(orbit.centre);
  };
  const render = () => { aim(); renderer.render(scene, camera); };
  let drag = null;
  const canvas = renderer.domElement;
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  canvas.addEventListener('pointerdown', (e) => {
    drag = { x: e.clientX, y: e.clientY, pan: e.button !== 0 || e.shiftKey };
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener('pointerup', () => { drag = null; });
  canvas.addEventListener('pointermove', (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    drag.x = e.clientX; drag.y = e.clientY;
    if (drag.pan) {
      const scale = orbit.dist / canvas.clientHeight;
      const right = new THREE.Vector3().setFromMatrixColumn(camera.matrix, 0);
      const upward = new THREE.Vector3().setFromMatrixColumn(camera.matrix, 1);
      orbit.centre.addScaledVector(right, -dx * scale).addScaledVector(upward, dy * scale);
    } else {
      orbit.az -= dx * 0.008;
      orbit.el = Math.max(-1.5, Math.min(1.5, orbit.el + dy * 0.008));
    }
    render();
  });
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    orbit.dist = Math.max(span * 0.05, Math.min(span * 20, orbit.dist * Math.exp(e.deltaY * 0.001)));
    render();
  }, { passive: false });

  // Time: the slider, the play button, the speed and the run toggles.
  const slider = document.getElementById('replay-slider');
  const shown = document.getElementById('replay-time');
  const play = document.getElementById('replay-play');
  const speed = document.getElementById('replay-speed');
  const start = Math.min(...runs.map((r) => r.t[0]));
  const end = Math.max(...runs.map((r) => r.t[r.t.length - 1]));
  const dt = runs[0].t.length > 1 ? runs[0].t[1] - runs[0].t[0] : 0;
  slider.min = start; slider.max = end; slider.step = dt > 0 ? dt : 'any';
  let time = start;
  const digits = dt > 0 && dt < 0.01 ? 3 : 2;
  // "Follow the robot": the orbit turns about the first shown robot as it moves.
  const follow = document.getElementById('replay-follow');
  const robotBox = () => {
    const m = models.find((m) => m.group.visible) || models[0];
    const around = new THREE.Box3();
    m.run.lines[frameAt(m.run, time)].forEach((l) => points(l).forEach((p) => around.expandByPoint(p)));
    return around;
  };
  const track = () => { if (follow.checked) robotBox().getCenter(orbit.centre); };
  follow.addEventListener('change', () => {
    if (follow.checked) orbit.dist = Math.max(robotBox().getSize(new THREE.Vector3()).length() * 3.5, 0.5);
    else Object.assign(orbit, { dist: home.dist, centre: home.centre.clone() });
    track();
    render();
  });
  const show = (t) => {
    time = Math.max(start, Math.min(end, t));
    slider.value = time;
    models.forEach((m) => pose(m, frameAt(m.run, time)));
    track();
    const k = frameAt(runs[0], time);
    target.position.set(data.desired[3 * k], data.desired[3 * k + 1], data.desired[3 * k + 2]);
    shown.textContent = 't = ' + time.toFixed(digits) + ' s of ' + end.toFixed(digits) + ' s';
    root.setAttribute('data-time', time.toFixed(digits));
    render();
  };
  let playing = null;
  const stop = () => { playing = null; play.textContent = 'Play'; };
  const tick = (now) => {
    if (!playing) return;
    const t = time + (now - playing) / 1000 * Number(speed.value);
    playing = now;
    show(t);
    if (time >= end) stop(); else requestAnimationFrame(tick);
  };
  play.addEventListener('click', () => {
    if (playing) return stop();
    if (time >= end) show(start);
    play.textContent = 'Pause';
    playing = performance.now();
    requestAnimationFrame(tick);
  });
  slider.addEventListener('input', () => { stop(); show(Number(slider.value)); });
  document.getElementById('replay-reset').addEventListener('click', () => {
    follow.checked = false;
    Object.assign(orbit, { az: home.az, el: home.el, dist: home.dist, centre: home.centre.clone() });
    render();
  });
  document.addEventListener('keydown', (e) => {
    if (e.code === 'Space' && document.activeElement === canvas) { e.preventDefault(); play.click(); }
  });
  canvas.tabIndex = 0;
  const toggles = document.getElementById('replay-runs');
  const checks = models.map((m) => {
    const item = Object.assign(document.createElement('label'), { className: 'replay-run' });
    const check = Object.assign(document.createElement('input'), { type: 'checkbox', checked: true });
    check.addEventListener('change', () => { m.group.visible = check.checked; render(); });
    const swatch = Object.assign(document.createElement('span'), { className: 'replay-swatch' });
    swatch.style.background = m.run.color;
    item.append(check, swatch, m.run.label);
    toggles.appendChild(item);
    return check;
  });
  const showRuns = (shown) => {
    checks.forEach((check, i) => {
      check.checked = shown(i);
      models[i].group.visible = check.checked;
    });
  };

  let framed = false;
  const resize = () => {
    const w = view.clientWidth, h = view.clientHeight;
    renderer.setSize(w, h);
    camera.aspect = w / Math.max(h, 1);
    camera.updateProjectionMatrix();
    if (!framed) {
      home.dist = fit();
      orbit.dist = home.dist;
      framed = true;
    }
    render();
  };
  // `#replay&t=12&runs=0,2&follow`: the replay alone, filling the window, at t = 12 s, showing
  // only runs 0 and 2 (in the order of the summary table's columns), following the robot.
  const fromHash = () => {
    const words = location.hash.replace(/^#/, '').split('&');
    const value = (key) => words.filter((w) => w.startsWith(key + '=')).map((w) => w.slice(key.length + 1))[0];
    const full = words.includes('replay');
    if (full !== document.body.classList.contains('replay-full')) framed = false;
    document.body.classList.toggle('replay-full', full);
    const shownRuns = value('runs');
    if (shownRuns !== undefined) {
      const list = shownRuns.split(',').map(Number);
      showRuns((i) => list.includes(i));
    }
    resize();
    if (words.includes('follow') !== follow.checked) {
      follow.checked = !follow.checked;
      follow.dispatchEvent(new Event('change'));
    }
    const t = Number(value('t'));
    show(value('t') !== undefined && Number.isFinite(t) ? t : time);
  };
  window.addEventListener('resize', resize);
  window.addEventListener('hashchange', fromHash);
  fromHash();
  const frames = runs.reduce((n, r) => n + r.t.length, 0);
  status.textContent = 'Drag to orbit, shift-drag or right-drag to pan, wheel to zoom. ' +
    frames + ' frames. Grey: obstacles; dashed green: desired tool path; in each run\'s colour: ' +
    'the robot (links, collision shapes, footprint), its tool path and its platform path (dashed). ' +
    'Address #replay&t=12: the replay alone at t = 12 s.';
  root.setAttribute('data-replay', 'ready');
})();
