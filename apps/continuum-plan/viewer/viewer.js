/* The viewer page's script (docs/viewer.md). It reads the scene from #viewer-data, draws the
 * arm's body by the arm's exact constant-curvature kinematics (docs/arm_model.md) at the
 * configuration interpolated linearly between the trajectory's rows, and keeps
 * <output id="viewer-state"> as JSON {"t", "tip", "trajectories", ...} of the shown time. */
(function () {
  'use strict';

  var data = JSON.parse(document.getElementById('viewer-data').textContent);
  var arm = data.arm;
  var L = arm.section_length_m;
  var R_OFFSET = arm.actuator_offset_m;
  var BODY_R = arm.body_radius_m;
  var SQRT3 = Math.sqrt(3);
  var SECTION_COLOURS = ['#8e44ad', '#16a085', '#f39c12'];  // base, middle, tip section
  var SIM_COLOUR = '#5b6470';

  // ---- kinematics: the closed form of docs/arm_model.md, with its series near straight ----

  // S = sin(a)/a and C = (1 - cos a)/a^2 of x = a^2 (a = xi phi).
  function shapeFunctions(x) {
    if (x < 1e-2) {
      return {
        S: 1 + x * (-1 / 6 + x * (1 / 120 + x * (-1 / 5040 + x / 362880))),
        C: 0.5 + x * (-1 / 24 + x * (1 / 720 + x * (-1 / 40320 + x / 3628800)))
      };
    }
    var a = Math.sqrt(x), h = Math.sin(0.5 * a);
    return { S: Math.sin(a) / a, C: 2 * h * h / x };
  }

  // Rotation (row-major 3x3) and position of a section's point at xi in its base frame.
  function localSection(l2, l3, xi) {
    var u = (l2 + l3) / R_OFFSET, v = (l3 - l2) / (SQRT3 * R_OFFSET), P = u * u + v * v;
    var f = shapeFunctions(xi * xi * P), s = xi * f.S, c = xi * xi * f.C;
    return {
      R: [1 - c * u * u, -c * u * v, s * u,
          -c * u * v, 1 - c * v * v, s * v,
          -s * u, -s * v, 1 - c * P],
      p: [L * u * c, L * v * c, L * s]
    };
  }

  function mul(A, B) {
    var C = new Array(9);
    for (var i = 0; i < 3; i++) {
      for (var j = 0; j < 3; j++) {
        C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
      }
    }
    return C;
  }

  function apply(A, x) {
    return [A[0] * x[0] + A[1] * x[1] + A[2] * x[2],
            A[3] * x[0] + A[4] * x[1] + A[5] * x[2],
            A[6] * x[0] + A[7] * x[1] + A[8] * x[2]];
  }

  function add(a, b) { return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]; }
  function sub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
  function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
  function norm(a) { return Math.sqrt(dot(a, a)); }

  // Frames {R, P} at the base of each section (0..2) and at the tip (3).
  function sectionFrames(q) {
    var frames = [{ R: [1, 0, 0, 0, 1, 0, 0, 0, 1], P: [0, 0, 0] }];
    for (var i = 0; i < 3; i++) {
      var f = frames[i], local = localSection(q[2 * i], q[2 * i + 1], 1);
      frames.push({ R: mul(f.R, local.R), P: add(f.P, apply(f.R, local.p)) });
    }
    return frames;
  }

  // Frame of the backbone point at xi on section i.
  function backboneFrame(frames, q, i, xi) {
    var local = localSection(q[2 * i], q[2 * i + 1], xi);
    return { R: mul(frames[i].R, local.R), P: add(frames[i].P, apply(frames[i].R, local.p)) };
  }

  function tipOf(q) { return sectionFrames(q)[3].P; }

  // ---- distances (the collision checker's body: capsules between backbone samples) ----------

  function segmentPointDistance(a, b, p) {
    var ab = sub(b, a), ap = sub(p, a), len2 = dot(ab, ab);
    var s = len2 > 0 ? Math.min(1, Math.max(0, dot(ap, ab) / len2)) : 0;
    return norm(sub(ap, [ab[0] * s, ab[1] * s, ab[2] * s]));
  }

  // Smallest distance between the body's surface and a sphere's surface, and which sphere.
  function clearance(q) {
    if (data.obstacles.length === 0) return null;
    var n = arm.collision_samples_per_section, frames = sectionFrames(q), points = [[0, 0, 0]];
    for (var i = 0; i < 3; i++) {
      for (var j = 1; j <= n; j++) points.push(backboneFrame(frames, q, i, j / n).P);
    }
    var best = { value: Infinity, sphere: -1 };
    data.obstacles.forEach(function (o, k) {
      for (var m = 0; m + 1 < points.length; m++) {
        var d = segmentPointDistance(points[m], points[m + 1], o) - o[3] - arm.checked_body_radius_m;
        if (d < best.value) best = { value: d, sphere: k };
      }
    });
    return best;
  }

  function targetDistance(p) {
    var t = data.target;
    if (t.length === 0) return null;
    if (t.length === 1) return norm(sub(p, t[0]));
    var best = Infinity;
    for (var k = 0; k + 1 < t.length; k++) best = Math.min(best, segmentPointDistance(t[k], t[k + 1], p));
    return best;
  }

  // ---- tracks: rows [t, q...] interpolated linearly in time -----------------------------------

  function Track(rows) {
    this.rows = rows;
    this.duration = rows[rows.length - 1][0];
  }

  // Index k with rows[k][0] <= t < rows[k + 1][0] (t inside the track).
  Track.prototype.segment = function (t) {
    var lo = 0, hi = this.rows.length - 1;
    while (hi - lo > 1) {
      var mid = (lo + hi) >> 1;
      if (this.rows[mid][0] <= t) lo = mid; else hi = mid;
    }
    return lo;
  };

  // Columns [from, from + count) at time t (held before the start and after the end).
  Track.prototype.at = function (t, from, count) {
    var rows = this.rows, n = rows.length, out = new Array(count), m;
    if (!(t > rows[0][0])) return rows[0].slice(from, from + count);
    if (t >= rows[n - 1][0]) return rows[n - 1].slice(from, from + count);
    var k = this.segment(t), r0 = rows[k], r1 = rows[k + 1];
    var a = (t - r0[0]) / (r1[0] - r0[0]);
    for (m = 0; m < count; m++) out[m] = r0[from + m] + a * (r1[from + m] - r0[from + m]);
    return out;
  };

  Track.prototype.configurationAt = function (t) { return this.at(t, 1, 6); };

  // Tip positions along the track, with extra samples where rows are far apart (<= 2 mm gaps).
  Track.prototype.tipSamples = function () {
    var times = [], points = [], rows = this.rows;
    var previous = tipOf(rows[0].slice(1, 7));
    times.push(0); points.push(previous);
    for (var k = 1; k < rows.length; k++) {
      var end = tipOf(rows[k].slice(1, 7));
      var pieces = Math.min(16, Math.max(1, Math.ceil(norm(sub(end, previous)) / 0.002)));
      for (var j = 1; j <= pieces; j++) {
        var t = rows[k - 1][0] + (rows[k][0] - rows[k - 1][0]) * j / pieces;
        times.push(t);
        points.push(j === pieces ? end : tipOf(this.configurationAt(t)));
      }
      previous = end;
    }
    return { times: times, points: points };
  };

  // ---- three.js scene ---------------------------------------------------------------------

  var stage = document.getElementById('stage');
  var renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  stage.appendChild(renderer.domElement);
  var scene = new THREE.Scene();
  scene.background = new THREE.Color('#f4f5f7');

  function v3(p) { return new THREE.Vector3(p[0], p[1], p[2]); }

  // "Up" on screen is against gravity: the arm hangs from its base as it does in the model.
  var g = arm.gravity_mps2;
  var up = norm(g) > 0 ? v3(g).normalize().negate() : new THREE.Vector3(0, 0, -1);
  var east = new THREE.Vector3(1, 0, 0).projectOnPlane(up);
  if (east.length() < 1e-6) east = new THREE.Vector3(0, 1, 0).projectOnPlane(up);
  east.normalize();
  var north = new THREE.Vector3().crossVectors(up, east).normalize();

  var camera = new THREE.PerspectiveCamera(35, 1, 0.005, 50);
  camera.up.copy(up);
  scene.add(camera);
  var controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.enableDamping = false;
  controls.screenSpacePanning = true;

  scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8f99, 0.75));
  var headLight = new THREE.DirectionalLight(0xffffff, 0.55);
  headLight.position.set(0.3, 0.6, 1);
  camera.add(headLight);

  var fatLines = [];  // LineMaterials need the canvas size

  function makeLine(points, colour, width, options) {
    options = options || {};
    var flat = [];
    points.forEach(function (p) { flat.push(p[0], p[1], p[2]); });
    if (points.length === 1) flat.push(points[0][0], points[0][1], points[0][2]);
    var geometry = new THREE.LineGeometry();
    geometry.setPositions(flat);
    var material = new THREE.LineMaterial({
      color: new THREE.Color(colour).getHex(), linewidth: width,
      transparent: options.opacity !== undefined, opacity: options.opacity === undefined ? 1 : options.opacity
    });
    if (options.dashed) {
      material.defines.USE_DASH = '';
      material.dashSize = options.dashed[0];
      material.gapSize = options.dashed[1];
    }
    var line = new THREE.Line2(geometry, material);
    if (options.dashed) line.computeLineDistances();
    line.frustumCulled = false;
    fatLines.push(material);
    return line;
  }

  // Bounding box of everything drawn, for the camera and the floor.
  var box = new THREE.Box3().expandByPoint(new THREE.Vector3(0, 0, 0));
  box.expandByPoint(up.clone().multiplyScalar(-3 * L));
  data.obstacles.forEach(function (o) {
    box.expandByPoint(v3(o).addScalar(o[3])).expandByPoint(v3(o).addScalar(-o[3]));
  });
  data.target.forEach(function (p) { box.expandByPoint(v3(p)); });

  // ---- the arm's body: one tube per section, rings in the exact frames of the backbone -------

  var RINGS = 24, AROUND = 18;

  function ArmBody(colours, opacity, scale) {
    this.radius = BODY_R * (scale || 1);
    this.group = new THREE.Group();
    this.sections = [];
    var transparent = opacity < 1;
    for (var i = 0; i < 3; i++) {
      var geometry = new THREE.BufferGeometry();
      var count = (RINGS + 1) * AROUND;
      geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * count), 3));
      geometry.setAttribute('normal', new THREE.BufferAttribute(new Float32Array(3 * count), 3));
      var index = [];
      for (var r = 0; r < RINGS; r++) {
        for (var a = 0; a < AROUND; a++) {
          var i0 = r * AROUND + a, i1 = r * AROUND + (a + 1) % AROUND;
          index.push(i0, i1, i0 + AROUND, i1, i1 + AROUND, i0 + AROUND);
        }
      }
      geometry.setIndex(index);
      var material = new THREE.MeshPhongMaterial({
        color: colours[i], shininess: 30, transparent: transparent, opacity: opacity,
        depthWrite: !transparent
      });
      var mesh = new THREE.Mesh(geometry, material);
      mesh.frustumCulled = false;
      this.group.add(mesh);
      this.sections.push(geometry);
    }
    this.tipCap = new THREE.Mesh(new THREE.SphereBufferGeometry(this.radius, 18, 12),
      new THREE.MeshPhongMaterial({ color: colours[2], transparent: transparent, opacity: opacity, depthWrite: !transparent }));
    this.group.add(this.tipCap);
  }

  ArmBody.prototype.update = function (q) {
    var frames = sectionFrames(q);
    for (var i = 0; i < 3; i++) {
      var pos = this.sections[i].attributes.position, nrm = this.sections[i].attributes.normal;
      for (var r = 0; r <= RINGS; r++) {
        var f = backboneFrame(frames, q, i, r / RINGS);
        for (var a = 0; a < AROUND; a++) {
          var angle = 2 * Math.PI * a / AROUND;
          var n = apply(f.R, [Math.cos(angle), Math.sin(angle), 0]);
          var k = r * AROUND + a;
          nrm.setXYZ(k, n[0], n[1], n[2]);
          pos.setXYZ(k, f.P[0] + this.radius * n[0], f.P[1] + this.radius * n[1], f.P[2] + this.radius * n[2]);
        }
      }
      pos.needsUpdate = true;
      nrm.needsUpdate = true;
    }
    this.tipCap.position.copy(v3(frames[3].P));
  };

  // ---- the static scene: floor grid, base frame, spheres, target -----------------------------

  function label(text, colour) {
    var canvas = document.createElement('canvas');
    canvas.width = canvas.height = 64;
    var c = canvas.getContext('2d');
    c.font = 'bold 44px sans-serif';
    c.fillStyle = colour;
    c.textAlign = 'center';
    c.textBaseline = 'middle';
    c.fillText(text, 32, 34);
    var sprite = new THREE.Sprite(new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(canvas), depthTest: false }));
    sprite.scale.set(0.035, 0.035, 1);
    return sprite;
  }

  var gridGroup = new THREE.Group();
  var obstacleGroup = new THREE.Group();
  var marginGroup = new THREE.Group();
  var targetGroup = new THREE.Group();

  function buildStatic() {
    // Floor grid: 10 cm squares under the lowest point of the scene.
    var extent = box.getSize(new THREE.Vector3()).length();
    var half = Math.max(0.5, Math.ceil(extent * 5) / 10 + 0.1);
    var grid = new THREE.GridHelper(2 * half, Math.round(20 * half), 0x9aa1ab, 0xd5d9df);
    grid.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), up);
    var corners = [];
    for (var i = 0; i < 8; i++) {
      corners.push(new THREE.Vector3(i & 1 ? box.max.x : box.min.x, i & 2 ? box.max.y : box.min.y, i & 4 ? box.max.z : box.min.z));
    }
    var lowest = Math.min.apply(null, corners.map(function (c) { return c.dot(up); }));
    grid.position.copy(up.clone().multiplyScalar(lowest - 0.05));
    gridGroup.add(grid);

    // Base: a mounting plate and the base frame's axes (x red, y green, z blue, 12 cm).
    var plate = new THREE.Mesh(new THREE.CylinderBufferGeometry(0.05, 0.05, 0.008, 40),
      new THREE.MeshPhongMaterial({ color: 0x7d8590 }));
    plate.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), up);
    plate.position.copy(up.clone().multiplyScalar(0.004 + 0.001));
    scene.add(plate);
    [[1, 0, 0, '#e02020', 'x'], [0, 1, 0, '#20a020', 'y'], [0, 0, 1, '#2050e0', 'z']].forEach(function (a) {
      var dir = new THREE.Vector3(a[0], a[1], a[2]);
      scene.add(new THREE.ArrowHelper(dir, new THREE.Vector3(0, 0, 0), 0.12, new THREE.Color(a[3]).getHex(), 0.025, 0.012));
      var tag = label(a[4], a[3]);
      tag.position.copy(dir.multiplyScalar(0.145));
      scene.add(tag);
    });

    data.obstacles.forEach(function (o) {
      var sphere = new THREE.Mesh(new THREE.SphereBufferGeometry(o[3], 48, 32),
        new THREE.MeshPhongMaterial({ color: 0x9aa3ad, transparent: true, opacity: 0.6, depthWrite: false }));
      sphere.position.copy(v3(o));
      obstacleGroup.add(sphere);
      var shell = new THREE.Mesh(new THREE.SphereBufferGeometry(o[3] + data.safety_margin_m, 48, 32),
        new THREE.MeshBasicMaterial({ color: 0x8796a8, transparent: true, opacity: 0.16, depthWrite: false }));
      shell.position.copy(v3(o));
      marginGroup.add(shell);
    });

    if (data.target.length > 0) {
      targetGroup.add(makeLine(data.target, '#222222', 1.5, { dashed: [0.008, 0.005] }));
      data.target.slice(0, 1).forEach(function (p) {
        var start = new THREE.Mesh(new THREE.SphereBufferGeometry(0.004, 12, 8), new THREE.MeshBasicMaterial({ color: 0x222222 }));
        start.position.copy(v3(p));
        targetGroup.add(start);
      });
    }
    [gridGroup, obstacleGroup, marginGroup, targetGroup].forEach(function (group) { scene.add(group); });
  }

  // ---- trajectories ------------------------------------------------------------------------

  // A growing line: the samples up to time t, and the current point.
  function TraceSoFar(samples, colour, width, options) {
    this.samples = samples;
    var points = samples.points.concat([samples.points[samples.points.length - 1]]);
    this.line = makeLine(points, colour, width, options);
    this.array = this.line.geometry.attributes.instanceStart.data.array;
    this.patched = -1;
  }

  TraceSoFar.prototype.update = function (t, current) {
    var times = this.samples.times, points = this.samples.points, lo = 0, hi = times.length - 1;
    while (hi - lo > 1) {
      var mid = (lo + hi) >> 1;
      if (times[mid] <= t) lo = mid; else hi = mid;
    }
    var segment = Math.min(lo, times.length - 2);  // segment from sample lo toward the current point
    if (this.patched >= 0) {  // restore the end of the segment patched last time
      var end = points[this.patched + 1];
      this.array.set(end, 6 * this.patched + 3);
    }
    this.array.set(current, 6 * segment + 3);
    this.patched = segment;
    this.line.geometry.attributes.instanceStart.data.needsUpdate = true;
    this.line.geometry.maxInstancedCount = segment + 1;
  };

  function TrajectoryView(spec, index) {
    var self = this;
    this.index = index;
    this.spec = spec;
    this.track = new Track(spec.rows);
    this.visible = true;
    this.group = new THREE.Group();
    var samples = this.track.tipSamples();
    samples.points.forEach(function (p) { box.expandByPoint(v3(p)); });
    this.wholePath = makeLine(samples.points, spec.colour, 1.5, { opacity: 0.45 });
    this.soFar = new TraceSoFar(samples, spec.colour, 3.5);
    this.group.add(this.wholePath, this.soFar.line);
    this.solid = new ArmBody(SECTION_COLOURS, 1);
    // Thinner than the solid body, so that where both coincide the solid one is seen.
    this.ghost = new ArmBody([spec.colour, spec.colour, spec.colour], 0.35, 0.8);
    this.group.add(this.solid.group, this.ghost.group);
    this.tipMarker = new THREE.Mesh(new THREE.SphereBufferGeometry(0.007, 16, 12),
      new THREE.MeshPhongMaterial({ color: new THREE.Color(spec.colour).getHex() }));
    this.group.add(this.tipMarker);
    this.simulatedPath = null;
    if (spec.simulated_tip_path.length > 1) {
      this.simulatedPath = makeLine(spec.simulated_tip_path, spec.colour, 1.5, { dashed: [0.006, 0.004] });
      this.group.add(this.simulatedPath);
    }
    this.sims = spec.sims.map(function (sim) {
      var track = new Track(sim.rows);
      var points = sim.rows.map(function (row) { return tipOf(row.slice(1, 7)); });
      var view = {
        spec: sim, track: track, body: new ArmBody([SIM_COLOUR, SIM_COLOUR, SIM_COLOUR], 0.3, 0.8),
        path: makeLine(points, spec.colour, 1.5, { dashed: [0.006, 0.004] }),
        reference: new THREE.Mesh(new THREE.SphereBufferGeometry(0.006, 12, 8),
          new THREE.MeshBasicMaterial({ color: new THREE.Color(spec.colour).getHex(), wireframe: true }))
      };
      self.group.add(view.body.group, view.path, view.reference);
      return view;
    });
    scene.add(this.group);
  }

  TrajectoryView.prototype.update = function (t, selected) {
    this.q = this.track.configurationAt(t);
    this.tip = tipOf(this.q);
    this.group.visible = this.visible;
    this.solid.group.visible = selected && showArms;
    this.ghost.group.visible = !selected && showArms;
    (selected ? this.solid : this.ghost).update(this.q);
    this.tipMarker.position.copy(v3(this.tip));
    this.soFar.update(t, this.tip);
    this.sims.forEach(function (sim) {
      sim.q = sim.track.configurationAt(t);
      sim.tip = tipOf(sim.q);
      sim.ref = sim.track.at(t, 7, 3);
      sim.body.group.visible = showArms;
      sim.body.update(sim.q);
      sim.reference.position.copy(v3(sim.ref));
    });
  };

  // ---- state, readouts, controls -----------------------------------------------------------

  var showArms = true;
  var views = data.trajectories.map(function (spec, k) { return new TrajectoryView(spec, k); });
  var selected = 0;
  var duration = 0;
  views.forEach(function (v) {
    duration = Math.max(duration, v.track.duration);
    v.sims.forEach(function (s) { duration = Math.max(duration, s.track.duration); });
  });
  var state = { t: 0, playing: false, speed: 1, loop: true };
  buildStatic();

  var el = function (id) { return document.getElementById(id); };
  var slider = el('time');
  slider.max = String(duration);

  function mm(x) { return (1000 * x).toFixed(1); }

  function legendRow(html) {
    var row = el('legend').insertRow();
    row.innerHTML = html;
    return row;
  }

  function buildLegend() {
    el('title').textContent = data.title;
    el('notes').textContent = data.notes.join(' ');
    var dashedNote = false;
    views.forEach(function (v, k) {
      var row = legendRow('<td><input type="checkbox" checked title="show"></td>' +
        '<td><input type="radio" name="selected" title="readouts and section colours for this one"' + (k === 0 ? ' checked' : '') + '></td>' +
        '<td><span class="swatch"></span></td><td class="name"></td><td class="num"></td>');
      row.querySelector('.swatch').style.background = v.spec.colour;
      row.querySelector('.name').textContent = v.spec.name;
      row.querySelector('.num').textContent = v.track.duration.toFixed(2) + ' s';
      row.cells[0].firstChild.addEventListener('change', function (e) { v.visible = e.target.checked; refresh(); });
      row.cells[1].firstChild.addEventListener('change', function () { selected = k; refresh(); });
      if (v.spec.note) {
        legendRow('<td colspan="3"></td><td colspan="2" class="note"></td>').querySelector('.note').textContent = v.spec.note;
      }
      dashedNote = dashedNote || v.simulatedPath !== null;
      v.sims.forEach(function (s) {
        var simRow = legendRow('<td></td><td></td><td><span class="swatch dashed"></span></td><td class="name"></td><td class="num"></td>');
        simRow.querySelector('.swatch').style.borderColor = v.spec.colour;
        simRow.querySelector('.name').textContent = s.spec.name + ' (grey body)';
        simRow.querySelector('.num').textContent = s.track.duration.toFixed(2) + ' s';
      });
    });
    if (dashedNote) {
      legendRow('<td colspan="3"><span class="swatch dashed" style="border-color:#555"></span></td><td colspan="2" class="note">simulated tip at the validated duration</td>');
    }
    var key = legendRow('<td colspan="3" class="sections"><span></span><span></span><span></span></td><td colspan="2" class="note">body sections 1-3 (base to tip), radius ' + mm(BODY_R) + ' mm</td>');
    key.querySelectorAll('.sections span').forEach(function (s, i) { s.style.background = SECTION_COLOURS[i]; });
  }

  function readouts() {
    var v = views[selected];
    el('ro-time').textContent = state.t.toFixed(3) + ' s of ' + duration.toFixed(3) + ' s' +
      (state.t > v.track.duration ? ' (' + v.spec.name + ' ended)' : '');
    el('ro-tip').textContent = v.tip.map(mm).join(', ') + ' mm';
    var c = clearance(v.q), clearanceText = el('ro-clearance');
    clearanceText.textContent = c === null ? 'no spheres' :
      mm(c.value) + ' mm to sphere ' + (c.sphere + 1) + ' (margin ' + mm(data.safety_margin_m) + ' mm)';
    clearanceText.className = c !== null && c.value < data.safety_margin_m ? 'warn' : '';
    var d = targetDistance(v.tip);
    el('ro-target').textContent = d === null ? 'no target' : mm(d) + ' mm';
    var sim = v.sims[0];
    el('ro-sim-label').style.display = el('ro-sim').style.display = sim ? '' : 'none';
    if (sim) el('ro-sim').textContent = 'tip ' + mm(norm(sub(sim.tip, sim.ref))) + ' mm from its reference';
    el('time-label').textContent = state.t.toFixed(2) + ' / ' + duration.toFixed(2) + ' s';
    el('play').innerHTML = state.playing ? '&#10074;&#10074;' : '&#9654;';
    var out = { t: state.t, tip: v.tip, trajectories: views.length, selected: selected,
      tips: views.map(function (w) { return w.tip; }),
      clearance_m: c === null ? null : c.value, target_distance_m: d,
      sim_tip: sim ? sim.tip : null };
    el('viewer-state').textContent = JSON.stringify(out);
    // A page that embeds this one (an iframe: a report, the tests) gets the same state.
    if (window.parent !== window) {
      window.parent.postMessage({ state: out, errors: window.viewerErrors, fragment: window.location.hash }, '*');
    }
  }

  function render() { renderer.render(scene, camera); }

  // Shows time t: every body, trace and readout follows it.
  function refresh() {
    views.forEach(function (v, k) { v.update(state.t, k === selected); });
    slider.value = String(state.t);
    readouts();
    render();
  }

  function setTime(t) {
    state.t = Math.min(duration, Math.max(0, t));
    refresh();
  }

  function setPlaying(playing) {
    state.playing = playing;
    if (playing && state.t >= duration) state.t = 0;
    lastFrame = null;
    refresh();
  }

  // Camera from a direction (seen from centre) at a distance that fits the scene.
  function look(direction) {
    var centre = box.getCenter(new THREE.Vector3());
    var radius = box.getSize(new THREE.Vector3()).length() / 2;
    var distance = 1.1 * radius / Math.sin(camera.fov * Math.PI / 360);
    controls.target.copy(centre);
    camera.position.copy(centre).add(direction.clone().normalize().multiplyScalar(distance));
    controls.update();
    render();
  }

  var viewDirections = {
    '3d': function () { return east.clone().multiplyScalar(0.8).add(north.clone().multiplyScalar(-1.3)).add(up.clone().multiplyScalar(0.55)); },
    top: function () { return up.clone().add(north.clone().multiplyScalar(-1e-3)); },
    side: function () { return north.clone().negate(); },
    front: function () { return east.clone(); }
  };

  function resize() {
    var w = stage.clientWidth || window.innerWidth, h = stage.clientHeight || window.innerHeight;
    renderer.setSize(w, h);
    camera.aspect = w / h;
    // Centre the picture in the part of the stage right of the panel.
    var panel = el('panel'), shift = panel.offsetWidth < 0.5 * w ? (panel.offsetWidth + 10) / 2 : 0;
    camera.setViewOffset(w, h, -shift, 0, w, h);
    camera.updateProjectionMatrix();
    fatLines.forEach(function (m) { m.resolution.set(w, h); });
    render();
  }

  // #t=SECONDS opens paused at that time; &view=top|side|front|3d picks the camera; &arm=0
  // hides the bodies (the tests' negative render check).
  function readFragment() {
    var params = {};
    window.location.hash.replace(/^#/, '').split('&').forEach(function (part) {
      var kv = part.split('=');
      if (kv[0]) params[decodeURIComponent(kv[0])] = decodeURIComponent(kv[1] || '');
    });
    if (params.view && viewDirections[params.view]) look(viewDirections[params.view]());
    if (params.arm !== undefined) showArms = params.arm !== '0';
    if (params.t !== undefined && isFinite(parseFloat(params.t))) {
      state.playing = false;
      setTime(parseFloat(params.t));
      return true;
    }
    refresh();
    return false;
  }

  // Playback advances by the clock: on every animation frame, and every 250 ms when the
  // browser withholds animation frames (headless virtual time runs timers only).
  var lastFrame = null, lastTick = 0;
  function tick(now) {
    lastTick = now;
    if (!state.playing) { lastFrame = null; return; }
    if (lastFrame !== null) {
      var t = state.t + state.speed * (now - lastFrame) / 1000;
      if (t >= duration) {
        if (state.loop) t = 0; else { t = duration; state.playing = false; }
      }
      setTime(t);
    }
    lastFrame = now;
  }
  function frame(now) {
    tick(now);
    requestAnimationFrame(frame);
  }
  setInterval(function () {
    var now = performance.now();
    if (now - lastTick > 250) tick(now);
  }, 250);

  function wireControls() {
    el('play').addEventListener('click', function () { setPlaying(!state.playing); });
    slider.addEventListener('input', function () { setTime(parseFloat(slider.value)); });
    el('speed').addEventListener('change', function (e) { state.speed = parseFloat(e.target.value); });
    el('loop').addEventListener('change', function (e) { state.loop = e.target.checked; });
    el('show-margin').addEventListener('change', function (e) { marginGroup.visible = e.target.checked; render(); });
    el('show-obstacles').addEventListener('change', function (e) { obstacleGroup.visible = e.target.checked; render(); });
    el('show-target').addEventListener('change', function (e) { targetGroup.visible = e.target.checked; render(); });
    el('show-grid').addEventListener('change', function (e) { gridGroup.visible = e.target.checked; render(); });
    el('show-path').addEventListener('change', function (e) {
      views.forEach(function (v) { v.wholePath.visible = e.target.checked; });
      render();
    });
    ['3d', 'top', 'side', 'front'].forEach(function (name) {
      el('view-' + name).addEventListener('click', function () { look(viewDirections[name]()); });
    });
    controls.addEventListener('change', render);
    window.addEventListener('resize', resize);
    window.addEventListener('hashchange', readFragment);
    window.addEventListener('keydown', function (e) {
      if (e.code === 'Space' && e.target.tagName !== 'INPUT' && e.target.tagName !== 'SELECT') {
        e.preventDefault();
        setPlaying(!state.playing);
      }
    });
  }

  buildLegend();
  wireControls();
  resize();
  look(viewDirections['3d']());
  var paused = readFragment();
  if (!paused) setPlaying(true);  // without #t= the page plays from 0
  requestAnimationFrame(frame);
})();
