// The page of `spacedyn view` and `spacedyn reproduce` (docs/viewer.md): the runs of the data
// block drawn with three.js r111 (the global THREE), poses as the library computed them; the
// controls, the plots, and the state written into #spacedyn-state for tests.
(function () {
  'use strict';

  var data = JSON.parse(document.getElementById('spacedyn-data').textContent);
  var stateElement = document.getElementById('spacedyn-state');
  var sceneElement = document.getElementById('scene');
  var labelsElement = document.getElementById('labels');
  var plotsElement = document.getElementById('plots');
  var runSelect = document.getElementById('run');
  var playButton = document.getElementById('play');
  var speedSelect = document.getElementById('speed');
  var timeSlider = document.getElementById('time');
  var clock = document.getElementById('clock');
  var trailSelect = document.getElementById('trail-measure');

  var ARM = 0xff8c1a;  // the links (the pixel test looks for this colour)
  var SERIES = ['#5ab0ff', '#ff6ad5'];  // plot colour of the first and second pane's run
  var JOINT_COLOURS = ['#4dd0e1', '#7986cb', '#ba68c8', '#f06292', '#90caf9', '#80cbc4',
                       '#ce93d8', '#b0bec5'];

  // the choices of the selector: every run, then every pair side by side
  var selections = [];
  function runIndex(name) {
    for (var i = 0; i < data.runs.length; ++i) if (data.runs[i].name === name) return i;
    return -1;
  }
  data.runs.forEach(function (run, i) {
    selections.push({label: run.title && run.title !== run.name ? run.name + ': ' + run.title
                                                                : run.name,
                     runs: [i]});
  });
  (data.pairs || []).forEach(function (pair) {
    var a = runIndex(pair[0]), b = runIndex(pair[1]);
    if (a >= 0 && b >= 0) selections.push({label: pair[0] + ' | ' + pair[1], runs: [a, b]});
  });
  selections.forEach(function (s, i) {
    var option = document.createElement('option');
    option.value = String(i);
    option.textContent = s.label;
    runSelect.appendChild(option);
  });
  if (selections.length < 2) runSelect.hidden = true;

  function vec(array, offset) {
    return new THREE.Vector3(array[offset], array[offset + 1], array[offset + 2]);
  }

  // the last sample at or before t (the first if t is earlier)
  function sampleAt(run, t) {
    var times = run.samples.t, lo = 0, hi = times.length - 1;
    if (!(t >= times[0])) return 0;
    while (lo < hi) {
      var mid = (lo + hi + 1) >> 1;
      if (times[mid] <= t) lo = mid; else hi = mid - 1;
    }
    return lo;
  }

  // the size of the robot: the largest distance of a joint or the end point from the centroid
  function robotScale(run) {
    var s = run.samples, g = vec(s.centroid[0], 0), r = 0;
    var points = [vec(s.end[0], 0), vec(s.base[0], 0)];
    for (var j = 0; j < s.joints[0].length; j += 6) points.push(vec(s.joints[0], j));
    points.forEach(function (p) { r = Math.max(r, p.distanceTo(g)); });
    var box = run.model.bodies[0].box || [0, 0, 0];
    r = Math.max(r, 0.5 * Math.max(box[0], box[1], box[2]));
    return isFinite(r) && r > 0 ? r : 1;
  }

  function trailColour(u, colour) {
    // low (near a singularity): magenta, high: cyan
    colour.setRGB(1 - 0.8 * u, 0.25 + 0.6 * u, 1);
    return colour;
  }

  // One run drawn in its own scene: base box with axes, links as capsules from joint to joint,
  // joint axes, the end point with its trail, the commanded line and the system centroid.
  function Pane(run) {
    var s = run.samples, model = run.model, n = model.bodies.length - 1;
    var L = robotScale(run);
    this.run = run;
    this.scale = L;
    this.scene = new THREE.Scene();
    this.scene.add(new THREE.AmbientLight(0xffffff, 0.55));
    var sun = new THREE.DirectionalLight(0xffffff, 0.6);
    sun.position.set(1, -2, 3);
    this.scene.add(sun);
    // the run's inertial frame, shifted so that its initial centroid is at the origin
    var root = new THREE.Group();
    root.position.copy(vec(s.centroid[0], 0)).negate();
    this.scene.add(root);
    this.root = root;
    root.add(new THREE.AxesHelper(0.3 * L));
    // base: the box of its inertia, its body axes
    var base = new THREE.Group();
    var box = model.bodies[0].box, bq = model.bodies[0].box_q;
    var sides = box && box[0] > 0 && box[1] > 0 && box[2] > 0 ? box : [0.2 * L, 0.2 * L, 0.2 * L];
    var boxGeometry = new THREE.BoxGeometry(sides[0], sides[1], sides[2]);
    var boxMesh = new THREE.Mesh(boxGeometry, new THREE.MeshPhongMaterial(
        {color: 0x8a9bb0, transparent: true, opacity: 0.3, depthWrite: false}));
    boxMesh.add(new THREE.LineSegments(new THREE.EdgesGeometry(boxGeometry),
                                       new THREE.LineBasicMaterial({color: 0xb0bccc})));
    if (bq) boxMesh.quaternion.set(bq[1], bq[2], bq[3], bq[0]);
    base.add(boxMesh);
    base.add(new THREE.AxesHelper(0.6 * Math.max(sides[0], sides[1], sides[2])));
    root.add(base);
    this.base = base;
    // links: one capsule per segment (a joint to a child joint, to the end point, or to the
    // centroid of a link that has neither)
    var children = [];
    for (var b = 0; b <= n; ++b) children.push([]);
    for (b = 1; b <= n; ++b) children[model.bodies[b].parent].push(b);
    this.segments = [];
    var radius = 0.025 * L;
    var armMaterial = new THREE.MeshPhongMaterial({color: ARM, shininess: 30});
    var cylinder = new THREE.CylinderGeometry(radius, radius, 1, 20, 1, true);
    var sphere = new THREE.SphereGeometry(radius, 20, 12);
    var self = this;
    var mountMaterial = new THREE.MeshPhongMaterial({color: 0x9aa8ba});
    function addSegment(from, to) {
      // the base's mounts (base centroid to a first joint) in the base's colour, half as thick
      var mount = from.body === 0;
      var mesh = new THREE.Mesh(cylinder, mount ? mountMaterial : armMaterial);
      var cap = new THREE.Mesh(sphere, mount ? mountMaterial : armMaterial);
      if (mount) mesh.userData.thickness = 0.5;
      root.add(mesh);
      root.add(cap);
      self.segments.push({from: from, to: to, mesh: mesh, cap: cap});
    }
    for (b = 1; b <= n; ++b) {
      children[b].forEach(function (c) { addSegment({joint: b}, {joint: c}); });
      if (model.end_point_body === b) addSegment({joint: b}, {end: true});
      if (!children[b].length && model.end_point_body !== b) addSegment({joint: b}, {body: b});
    }
    children[0].forEach(function (c) { addSegment({body: 0}, {joint: c}); });
    // joint axes and joint spheres
    this.joints = [];
    for (var i = 0; i < n; ++i) {
      var prismatic = model.joints[i].type === 'prismatic';
      var axisGeometry = new THREE.BufferGeometry();
      axisGeometry.setAttribute('position', new THREE.Float32BufferAttribute(new Float32Array(6), 3));
      var axis = new THREE.Line(axisGeometry, new THREE.LineBasicMaterial(
          {color: prismatic ? 0xe040fb : 0x60d0ff}));
      var ball = new THREE.Mesh(new THREE.SphereGeometry(1.5 * radius, 20, 12),
                                new THREE.MeshPhongMaterial({color: 0x505a6a}));
      root.add(axis);
      root.add(ball);
      this.joints.push({axis: axis, ball: ball});
    }
    // the end point and its trail, coloured by a singular measure
    this.end = new THREE.Mesh(new THREE.SphereGeometry(1.6 * radius, 20, 12),
                              new THREE.MeshPhongMaterial({color: 0x40ff80}));
    root.add(this.end);
    var k = s.t.length;
    var trailGeometry = new THREE.BufferGeometry();
    var positions = new Float32Array(3 * k);
    for (var j = 0; j < k; ++j) {
      positions[3 * j] = s.end[j][0];
      positions[3 * j + 1] = s.end[j][1];
      positions[3 * j + 2] = s.end[j][2];
    }
    trailGeometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    trailGeometry.setAttribute('color', new THREE.BufferAttribute(new Float32Array(3 * k), 3));
    this.trail = new THREE.Line(trailGeometry,
                                new THREE.LineBasicMaterial({vertexColors: THREE.VertexColors}));
    root.add(this.trail);
    // the commanded line through the first end point
    if (run.command) {
      var o = new THREE.Vector3().fromArray(run.command.origin);
      var d = new THREE.Vector3().fromArray(run.command.direction);
      var reach = 0;
      for (j = 0; j < k; ++j) reach = Math.max(reach, vec(s.end[j], 0).sub(o).dot(d));
      var lineGeometry = new THREE.BufferGeometry().setFromPoints(
          [o.clone().addScaledVector(d, -0.3 * L), o.clone().addScaledVector(d, reach + 0.5 * L)]);
      var line = new THREE.Line(lineGeometry, new THREE.LineDashedMaterial(
          {color: 0xcfd8dc, dashSize: 0.04 * L, gapSize: 0.03 * L}));
      line.computeLineDistances();
      root.add(line);
    }
    // the system centroid (fixed under zero momentum)
    this.centroid = new THREE.Group();
    this.centroid.add(new THREE.Mesh(new THREE.SphereGeometry(0.9 * radius, 16, 10),
                                     new THREE.MeshBasicMaterial({color: 0xffffff})));
    this.centroid.add(new THREE.AxesHelper(0.12 * L));
    root.add(this.centroid);
    this.colourTrail(trailSelect.value);
  }

  Pane.prototype.colourTrail = function (measure) {
    var values = this.run.samples[measure] || this.run.samples.sigma_min;
    var lo = Infinity, hi = -Infinity;
    values.forEach(function (v) {
      if (v > 0) { lo = Math.min(lo, Math.log(v)); hi = Math.max(hi, Math.log(v)); }
    });
    var colours = this.trail.geometry.attributes.color, c = new THREE.Color();
    for (var j = 0; j < values.length; ++j) {
      var u = values[j] > 0 && hi > lo ? (Math.log(values[j]) - lo) / (hi - lo) : (hi > lo ? 0 : 1);
      trailColour(u, c);
      colours.setXYZ(j, c.r, c.g, c.b);
    }
    colours.needsUpdate = true;
  };

  Pane.prototype.point = function (k, ref) {
    var s = this.run.samples;
    if (ref.joint) return vec(s.joints[k], 6 * (ref.joint - 1));
    if (ref.end) return vec(s.end[k], 0);
    return vec(s.bodies[k], 7 * ref.body);
  };

  var Y = new THREE.Vector3(0, 1, 0);
  Pane.prototype.setSample = function (k) {
    var s = this.run.samples, self = this;
    this.sample = k;
    var b = s.base[k];
    this.base.position.set(b[0], b[1], b[2]);
    this.base.quaternion.set(b[4], b[5], b[6], b[3]);
    this.segments.forEach(function (seg) {
      var p = self.point(k, seg.from), q = self.point(k, seg.to);
      var d = q.clone().sub(p), length = d.length();
      seg.mesh.visible = length > 1e-12;
      if (seg.mesh.visible) {
        seg.mesh.position.copy(p).add(q).multiplyScalar(0.5);
        seg.mesh.quaternion.setFromUnitVectors(Y, d.divideScalar(length));
        var r = seg.mesh.userData.thickness || 1;
        seg.mesh.scale.set(r, length, r);
      }
      seg.cap.position.copy(q);
    });
    var a = 0.15 * this.scale;
    this.joints.forEach(function (joint, i) {
      var p = vec(s.joints[k], 6 * i), z = vec(s.joints[k], 6 * i + 3);
      joint.ball.position.copy(p);
      var position = joint.axis.geometry.attributes.position;
      position.setXYZ(0, p.x - a * z.x, p.y - a * z.y, p.z - a * z.z);
      position.setXYZ(1, p.x + a * z.x, p.y + a * z.y, p.z + a * z.z);
      position.needsUpdate = true;
      joint.axis.geometry.computeBoundingSphere();
    });
    this.end.position.set(s.end[k][0], s.end[k][1], s.end[k][2]);
    this.centroid.position.set(s.centroid[k][0], s.centroid[k][1], s.centroid[k][2]);
    this.trail.geometry.setDrawRange(0, k + 1);
  };

  Pane.prototype.state = function () {
    var q = this.base.quaternion, p = this.base.position, e = this.end.position;
    var g = this.centroid.position;
    return {run: this.run.name, sample: this.sample, t: this.run.samples.t[this.sample],
            end_point: [e.x, e.y, e.z], base_position: [p.x, p.y, p.z],
            base_quaternion: [q.w, q.x, q.y, q.z], centroid: [g.x, g.y, g.z]};
  };

  // the renderer: the page still works (plots, state) where WebGL is missing
  var renderer = null;
  try {
    renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setClearColor(0x10141c);
    sceneElement.insertBefore(renderer.domElement, sceneElement.firstChild);
  } catch (error) {
    renderer = null;
    document.getElementById('no-webgl').hidden = false;
  }
  var camera = new THREE.PerspectiveCamera(40, 1, 0.01, 1000);
  camera.up.set(0, 0, 1);
  var controls = null;
  if (renderer && THREE.OrbitControls) {
    controls = new THREE.OrbitControls(camera, renderer.domElement);
    controls.addEventListener('change', function () { render(); });
  }

  var panes = [], selection = -1, time = 0, t0 = 0, t1 = 0;
  var playing = false, lastFrame = null;
  var plots = [];

  function select(index) {
    if (!(index >= 0 && index < selections.length)) index = 0;
    selection = index;
    runSelect.value = String(index);
    panes = selections[index].runs.map(function (r) { return new Pane(data.runs[r]); });
    t0 = Infinity;
    t1 = -Infinity;
    labelsElement.textContent = '';
    panes.forEach(function (pane) {
      var t = pane.run.samples.t;
      t0 = Math.min(t0, t[0]);
      t1 = Math.max(t1, t[t.length - 1]);
      var label = document.createElement('div');
      label.textContent = pane.run.title && pane.run.title !== pane.run.name
                              ? pane.run.name + ': ' + pane.run.title : pane.run.name;
      labelsElement.appendChild(label);
    });
    var L = Math.max.apply(null, panes.map(function (p) { return p.scale; }));
    camera.near = 0.01 * L;
    camera.far = 100 * L;
    camera.position.set(1.9 * L, -1.9 * L, 1.3 * L);
    camera.lookAt(0, 0, 0);
    if (controls) {
      controls.target.set(0, 0, 0);
      controls.update();
    }
    buildPlots();
    resize();
    setTime(time);
  }

  // plots: one canvas per quantity, every run of the selection, a cursor at the current time
  function series(run, key) {
    var s = run.samples;
    if (key === 'qd') return s.qd[0].map(function (_, i) { return s.qd.map(function (r) { return r[i]; }); });
    return s[key] ? [s[key]] : [];
  }
  var PLOTS = [
    {key: 'qd', title: 'joint rates dq [rad/s]'},
    {key: 'det_JJt', title: 'det(J J\u1d40)', log: true},
    {key: 'sigma_min', title: '\u03c3_min', log: true},
    {key: 'cTc', title: 'c\u1d40c', log: true},
    {key: 'base_angle', title: 'base angle [rad]'}];

  function buildPlots() {
    plotsElement.textContent = '';
    plots = [];
    PLOTS.forEach(function (spec) {
      var lines = [];
      panes.forEach(function (pane, p) {
        series(pane.run, spec.key).forEach(function (values, i) {
          lines.push({t: pane.run.samples.t, v: values,
                      colour: spec.key === 'qd' && panes.length === 1
                                  ? JOINT_COLOURS[i % JOINT_COLOURS.length] : SERIES[p % 2]});
        });
      });
      if (!lines.length) return;
      var canvas = document.createElement('canvas');
      canvas.title = spec.title;
      plotsElement.appendChild(canvas);
      var plot = {spec: spec, lines: lines, canvas: canvas, image: null};
      function seek(event) {
        var r = canvas.getBoundingClientRect();
        var u = (event.clientX - r.left - plotMargin) / Math.max(1, r.width - plotMargin - 6);
        setTime(t0 + Math.min(1, Math.max(0, u)) * (t1 - t0));
      }
      canvas.addEventListener('mousedown', function (e) { seek(e); pause(); });
      canvas.addEventListener('mousemove', function (e) { if (e.buttons & 1) seek(e); });
      plots.push(plot);
    });
  }

  var plotMargin = 44;
  function drawPlot(plot) {
    var ratio = window.devicePixelRatio || 1;
    var w = plot.canvas.clientWidth || 300, h = plot.canvas.clientHeight || 110;
    plot.canvas.width = Math.round(w * ratio);
    plot.canvas.height = Math.round(h * ratio);
    var image = document.createElement('canvas');
    image.width = plot.canvas.width;
    image.height = plot.canvas.height;
    var ctx = image.getContext('2d');
    ctx.scale(ratio, ratio);
    var transform = plot.spec.log ? function (v) { return v > 0 ? Math.log10(v) : NaN; }
                                  : function (v) { return v; };
    var lo = Infinity, hi = -Infinity;
    plot.lines.forEach(function (line) {
      line.v.forEach(function (v) {
        var y = transform(v);
        if (isFinite(y)) { lo = Math.min(lo, y); hi = Math.max(hi, y); }
      });
    });
    if (!(hi > lo)) { lo = (isFinite(lo) ? lo : 0) - 1; hi = lo + 2; }
    var x0 = plotMargin, x1 = w - 6, y0 = h - 16, y1 = 16;
    plot.x = function (t) { return x0 + (t1 > t0 ? (t - t0) / (t1 - t0) : 0) * (x1 - x0); };
    ctx.fillStyle = '#141a24';
    ctx.fillRect(0, 0, w, h);
    ctx.fillStyle = '#aab4c8';
    ctx.font = '11px system-ui, sans-serif';
    ctx.fillText(plot.spec.title + (plot.spec.log ? ' (log10)' : ''), x0, 11);
    ctx.fillText(hi.toPrecision(3), 2, y1 + 4);
    ctx.fillText(lo.toPrecision(3), 2, y0);
    ctx.fillText(t0.toPrecision(3) + ' s', x0, h - 3);
    ctx.fillText(t1.toPrecision(3) + ' s', x1 - 40, h - 3);
    ctx.strokeStyle = '#2a3344';
    ctx.strokeRect(x0, y1, x1 - x0, y0 - y1);
    plot.lines.forEach(function (line) {
      ctx.strokeStyle = line.colour;
      ctx.lineWidth = 1.2;
      ctx.beginPath();
      var pen = false;
      for (var j = 0; j < line.v.length; ++j) {
        var y = transform(line.v[j]);
        if (!isFinite(y)) { pen = false; continue; }
        var px = plot.x(line.t[j]), py = y0 - (y - lo) / (hi - lo) * (y0 - y1);
        if (pen) ctx.lineTo(px, py); else ctx.moveTo(px, py);
        pen = true;
      }
      ctx.stroke();
    });
    plot.image = image;
  }

  function drawCursor(plot) {
    if (!plot.image) drawPlot(plot);
    var ctx = plot.canvas.getContext('2d');
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.drawImage(plot.image, 0, 0);
    var ratio = window.devicePixelRatio || 1;
    ctx.scale(ratio, ratio);
    var x = plot.x(time);
    ctx.strokeStyle = '#ffffff';
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.moveTo(x, 14);
    ctx.lineTo(x, (plot.canvas.clientHeight || 110) - 14);
    ctx.stroke();
  }

  function resize() {
    var w = sceneElement.clientWidth || 800, h = sceneElement.clientHeight || 600;
    if (renderer) renderer.setSize(w, h);
    camera.aspect = w / Math.max(1, panes.length) / h;
    camera.updateProjectionMatrix();
    plots.forEach(function (plot) { plot.image = null; drawCursor(plot); });
    render();
  }

  function render() {
    if (!renderer) return;
    var w = sceneElement.clientWidth || 800, h = sceneElement.clientHeight || 600;
    var k = Math.max(1, panes.length), pw = Math.floor(w / k);
    renderer.setScissorTest(k > 1);
    panes.forEach(function (pane, i) {
      renderer.setViewport(i * pw, 0, pw, h);
      renderer.setScissor(i * pw, 0, pw, h);
      renderer.render(pane.scene, camera);
    });
  }

  function writeState() {
    stateElement.textContent = JSON.stringify({
      selection: selections[selection].label, time: time, webgl: renderer !== null,
      ms: Math.round(performance.now()),
      panes: panes.map(function (pane) { return pane.state(); })});
  }

  function setTime(t) {
    time = isFinite(t) ? Math.min(t1, Math.max(t0, t)) : t0;
    panes.forEach(function (pane) { pane.setSample(sampleAt(pane.run, time)); });
    timeSlider.value = String(Math.round(t1 > t0 ? 1000 * (time - t0) / (t1 - t0) : 0));
    clock.textContent = 't = ' + time.toFixed(3) + ' s';
    plots.forEach(drawCursor);
    writeState();
    render();
  }

  function pause() {
    playing = false;
    playButton.textContent = 'Play';
  }

  function frame(now) {
    if (!playing) return;
    if (lastFrame !== null) {
      var next = time + (now - lastFrame) / 1000 * Number(speedSelect.value);
      if (next >= t1) { next = t1; pause(); }
      setTime(next);
    }
    lastFrame = now;
    if (playing) requestAnimationFrame(frame);
  }

  playButton.addEventListener('click', function () {
    if (playing) { pause(); return; }
    if (time >= t1) setTime(t0);
    playing = true;
    lastFrame = null;
    playButton.textContent = 'Pause';
    requestAnimationFrame(frame);
  });
  timeSlider.addEventListener('input', function () {
    pause();
    setTime(t0 + Number(timeSlider.value) / 1000 * (t1 - t0));
  });
  runSelect.addEventListener('change', function () { pause(); select(Number(runSelect.value)); });
  trailSelect.addEventListener('change', function () {
    panes.forEach(function (pane) { pane.colourTrail(trailSelect.value); });
    render();
  });
  window.addEventListener('resize', resize);

  // the test hook: #t=1.25 sets the time, #run=NAME or #pair=K (0-based) the selection
  function readHash() {
    var wanted = {};
    location.hash.replace(/^#/, '').split('&').forEach(function (item) {
      var eq = item.indexOf('=');
      if (eq > 0) wanted[item.slice(0, eq)] = decodeURIComponent(item.slice(eq + 1));
    });
    var index = selection >= 0 ? selection : 0;
    if (wanted.run !== undefined && runIndex(wanted.run) >= 0) index = runIndex(wanted.run);
    if (wanted.pair !== undefined) {
      var k = Number(wanted.pair);
      if (k >= 0 && data.runs.length + k < selections.length) index = data.runs.length + k;
    }
    var t = wanted.t !== undefined ? Number(wanted.t) : time;
    if (isFinite(t)) time = t;
    if (index !== selection) select(index); else setTime(time);
  }
  window.addEventListener('hashchange', readHash);
  time = -Infinity;
  readHash();
  if (data.live) startLive(data.live);

  // Live mode (`spacedyn rt --serve`): the state streamed over a WebSocket replaces the one
  // sample of the run; keys, a gamepad and buttons send commands (docs/viewer.md, "Live mode").
  function startLive(live) {
    var pane = panes[0], run = pane.run, s = run.samples;
    [playButton, timeSlider, speedSelect.parentNode, trailSelect.parentNode].forEach(
        function (e) { e.hidden = true; });
    var bar = document.getElementById('bar');
    function add(tag, text, title) {
      var e = document.createElement(tag);
      if (text) e.textContent = text;
      if (title) e.title = title;
      bar.appendChild(e);
      return e;
    }
    var lawSelect = add('select', '', 'control law');
    lawSelect.id = 'live-law';
    live.laws.forEach(function (name) {
      var option = document.createElement('option');
      option.value = option.textContent = name;
      lawSelect.appendChild(option);
    });
    lawSelect.value = live.law;
    var speedLabel = add('label', 'speed ');
    var speedInput = document.createElement('input');
    speedInput.id = 'live-speed';
    speedInput.type = 'number';
    speedInput.min = '0';
    speedInput.step = '0.01';
    speedInput.value = '0.05';
    speedInput.style.width = '5em';
    speedLabel.appendChild(speedInput);
    var holdButton = add('button', 'Hold', 'zero speed (space)');
    var stopButton = add('button', 'Stop', 'end the run');
    var status = add('span', 'connecting', '');
    status.id = 'live-status';
    add('span', 'keys: W/S A/D R/F move x y z, I/K J/L U/O turn about x y z, space hold', '');
    plotsElement.textContent = '';
    var readout = document.createElement('pre');
    readout.id = 'live-readout';
    readout.style.padding = '8px';
    plotsElement.appendChild(readout);

    // the trail of the end point: the last TRAIL positions
    var TRAIL = 4000, trailCount = 0;
    var trailPositions = new Float32Array(3 * TRAIL);
    var trailGeometry = new THREE.BufferGeometry();
    trailGeometry.setAttribute('position', new THREE.BufferAttribute(trailPositions, 3));
    trailGeometry.setDrawRange(0, 0);
    pane.trail.visible = false;
    pane.root.add(new THREE.Line(trailGeometry, new THREE.LineBasicMaterial({color: 0x40ff80})));

    var token = new URLSearchParams(location.search).get('token') || '';
    var socket = new WebSocket('ws://' + location.host + live.path + '?token=' +
                               encodeURIComponent(token));
    var frames = 0, last = null, open = false, ended = null, lastError = '';
    function send(message) {
      if (open) socket.send(JSON.stringify(message));
    }
    socket.onopen = function () { open = true; status.textContent = 'connected'; show(); };
    socket.onclose = function () {
      open = false;
      status.textContent = ended ? 'the run has ended (' + ended + ')' : 'disconnected';
      show();
    };
    socket.onmessage = function (event) {
      var f;
      try { f = JSON.parse(event.data); } catch (e) { return; }
      if (f.type === 'error') { lastError = f.message; show(); return; }
      if (f.type !== 'state') return;
      ++frames;
      last = f;
      if (f.stop) ended = f.stop;
      s.t[0] = f.t;
      s.q[0] = f.q;
      s.qd[0] = f.qd;
      s.base[0] = f.base;
      s.end[0] = f.end;
      s.joints[0] = f.joints;
      s.bodies[0] = f.bodies;
      s.centroid[0] = f.centroid;
      s.det_JJt[0] = f.det_JJt;
      s.sigma_min[0] = f.sigma_min;
      if (trailCount === TRAIL) {
        trailPositions.copyWithin(0, 3);
        --trailCount;
      }
      trailPositions.set(f.end, 3 * trailCount++);
      trailGeometry.setDrawRange(0, trailCount);
      trailGeometry.attributes.position.needsUpdate = true;
      trailGeometry.computeBoundingSphere();
      if (document.activeElement !== lawSelect) lawSelect.value = f.law;
      pane.setSample(0);
      time = f.t;
      clock.textContent = 't = ' + Number(f.t).toFixed(3) + ' s';
      show();
      render();
    };
    function show() {
      var lines = ['status     ' + status.textContent];
      if (last) {
        lines.push('t          ' + Number(last.t).toFixed(3) + ' s', 'law        ' + last.law,
                   'speed      ' + last.speed, 'sigma_min  ' + last.sigma_min,
                   'det(J J^T) ' + last.det_JJt, 'dq         ' + last.qd.map(function (v) {
                     return typeof v === 'number' ? v.toFixed(4) : String(v);
                   }).join(' '));
      }
      if (lastError) lines.push('refused    ' + lastError);
      readout.textContent = lines.join('\n');
      var state = {live: true, connected: open, frames: frames, ended: ended, error: lastError,
                   ms: Math.round(performance.now()), panes: [pane.state()]};
      if (last) { state.t = last.t; state.law = last.law; state.qd = last.qd; }
      stateElement.textContent = JSON.stringify(state);
    }

    // commands: the twist of the keys held (a unit screw times the speed), hold when none
    var KEYS = {w: [0, 1], s: [0, -1], a: [1, 1], d: [1, -1], r: [2, 1], f: [2, -1],
                i: [3, 1], k: [3, -1], j: [4, 1], l: [4, -1], u: [5, 1], o: [5, -1]};
    var held = {}, sent = '';
    function speed() {
      var v = Number(speedInput.value);
      return isFinite(v) && v >= 0 ? v : 0;
    }
    function sendTwist(screw) {
      var norm = Math.sqrt(screw.reduce(function (a, x) { return a + x * x; }, 0));
      var message = norm > 0 ? {cmd: screw.map(function (x) { return x / norm; }), speed: speed()}
                             : {hold: true};
      var text = JSON.stringify(message);
      if (text !== sent) { sent = text; send(message); }
    }
    function keyTwist() {
      var screw = [0, 0, 0, 0, 0, 0];
      Object.keys(held).forEach(function (k) { screw[KEYS[k][0]] += KEYS[k][1]; });
      sendTwist(screw);
    }
    function typing(event) {
      var t = event.target && event.target.tagName;
      return t === 'INPUT' || t === 'SELECT';
    }
    window.addEventListener('keydown', function (event) {
      if (typing(event)) return;
      var k = event.key.toLowerCase();
      if (k === ' ') { held = {}; sent = ''; sendTwist([0, 0, 0, 0, 0, 0]); event.preventDefault(); }
      if (KEYS[k] && !held[k]) { held[k] = true; keyTwist(); }
    });
    window.addEventListener('keyup', function (event) {
      var k = event.key.toLowerCase();
      if (held[k]) { delete held[k]; keyTwist(); }
    });
    window.addEventListener('blur', function () { held = {}; keyTwist(); });
    holdButton.addEventListener('click', function () { held = {}; sent = ''; sendTwist([0, 0, 0, 0, 0, 0]); });
    stopButton.addEventListener('click', function () { send({stop: true}); });
    lawSelect.addEventListener('change', function () { send({law: lawSelect.value}); });

    // a gamepad (the Gamepad API, where the browser has one): sticks 0/1 move x/y, 2/3 turn
    // about z and move z; polled at display rate, sent when it changes
    var padActive = false;
    function pollPad() {
      var pads = navigator.getGamepads ? navigator.getGamepads() : [];
      var pad = null;
      for (var i = 0; pads && i < pads.length; ++i) if (pads[i]) { pad = pads[i]; break; }
      if (pad && pad.axes.length >= 4) {
        var dead = function (x) { return Math.abs(x) > 0.15 ? x : 0; };
        var screw = [-dead(pad.axes[1]), -dead(pad.axes[0]), -dead(pad.axes[3]), 0, 0,
                     -dead(pad.axes[2])];
        var any = screw.some(function (x) { return x !== 0; });
        if (any || padActive) sendTwist(screw);
        padActive = any;
      }
      requestAnimationFrame(pollPad);
    }
    requestAnimationFrame(pollPad);
    show();
  }
})();
