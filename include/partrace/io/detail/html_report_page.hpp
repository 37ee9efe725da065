#pragma once
/// \file
/// The style and script of report.html (see io/html_report.hpp), as raw string literals. Internal
/// to io/.
///
/// The script reads two JSON blocks of the page: `partrace-report` (run, group analyses with their
/// search results, traces with the events of those that have poses) and `partrace-poses` (the
/// records of poses.jsonl). It draws the summary tables and, when three.js is on the page and there are poses, the replay.
/// When it is done it writes a JSON status into `#partrace-status` (ready, bodies drawn,
/// particles listed, timeline events, ...), which the browser test reads; the URL hash
/// `#probe=PARTICLE,BODY,TIME` shows only that particle at that time (s) and adds the drawn world
/// pose of body BODY (an index or a name) to the status; `#show=I,J&time=T` opens on those
/// particles at T seconds.

namespace partrace::io::detail {

/// The page's CSS.
inline constexpr const char* html_report_style = R"partrace(
body { font-family: system-ui, sans-serif; margin: 0; color: #222; background: #fafafa; }
header { padding: 0.6em 1em; background: #263238; color: #eceff1; }
header h1 { font-size: 1.2em; margin: 0; }
main { padding: 0 1em 2em; }
h2 { font-size: 1.1em; border-bottom: 1px solid #ccc; margin-top: 1.4em; }
h3 { font-size: 1em; margin: 1em 0 0.3em; }
table { border-collapse: collapse; font-size: 0.85em; margin: 0.3em 0; }
td, th { border: 1px solid #ddd; padding: 2px 6px; text-align: left; vertical-align: top; }
th { background: #eceff1; }
.note { background: #fff3cd; border: 1px solid #e0c060; padding: 0.5em 0.8em; }
#replay { display: flex; gap: 0.8em; align-items: stretch; }
#viewer { flex: 1 1 auto; min-width: 320px; }
#scene { width: 100%; height: 480px; background: #dfe6ea; position: relative; }
#scene canvas { display: block; }
#particles { width: 460px; max-height: 560px; overflow: auto; font-size: 0.8em; }
#particles tr.selected { background: #d7ecff; }
#particles tr.failure td.outcome, #particles tr.numerical_failure td.outcome { color: #c62828; font-weight: bold; }
#controls { display: flex; gap: 0.5em; align-items: center; margin: 0.4em 0; font-size: 0.9em; }
#time-slider { flex: 1 1 auto; }
#timeline { position: relative; height: 22px; background: #eceff1; border: 1px solid #ccc; margin-bottom: 0.3em; }
#timeline .event { position: absolute; top: 2px; width: 3px; height: 16px; margin-left: -1px; cursor: pointer; }
#timeline .event.begin { background: #2e7d32; }
#timeline .event.end { background: #757575; }
#timeline .event.slip { background: #ef6c00; }
#timeline .event.stick { background: #1565c0; }
#timeline .cursor { position: absolute; top: 0; bottom: 0; width: 1px; background: #000; pointer-events: none; }
#tooltip { position: fixed; display: none; background: #263238; color: #fff; padding: 2px 6px; font-size: 0.8em;
           border-radius: 3px; pointer-events: none; z-index: 10; }
.plots img { max-width: 48%; border: 1px solid #ddd; margin: 0.2em; background: #fff; }
#partrace-status { display: none; }
)partrace";

/// The page's script (runs after three.js and OrbitControls, when they are present).
inline constexpr const char* html_report_script = R"partrace(
(function () {
  'use strict';
  const report = JSON.parse(document.getElementById('partrace-report').textContent);
  const status = { ready: false, replay: false, particles_listed: 0, bodies_drawn: 0, timeline_events: 0, search_groups: 0 };
  const publish = () => { document.getElementById('partrace-status').textContent = JSON.stringify(status); };
  const esc = (text) => String(text).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);
  const num = (value, digits = 3) => (value === null || value === undefined ? '–' : Number(value).toPrecision(digits));
  const table = (head, rows) => '<table><tr>' + head.map((h) => '<th>' + esc(h) + '</th>').join('') + '</tr>' +
    rows.map((r) => '<tr>' + r.map((c) => '<td>' + c + '</td>').join('') + '</tr>').join('') + '</table>';
  const clusterOf = new Map();  // "group:index" -> cluster position in its group
  const novelParticles = new Set();
  const outlierParticles = new Set();
  const key = (group, index) => group + ':' + index;

  // Summary tables, one block per group.
  function renderSummary() {
    let html = '';
    for (const group of report.groups) {
      group.sequence_clusters.forEach((cluster, position) => {
        for (const particle of cluster.particles) clusterOf.set(key(group.group, particle), position);
      });
      for (const event of group.novel_events) novelParticles.add(key(group.group, event.particle));
      for (const outlier of group.outliers) outlierParticles.add(key(group.group, outlier.particle));
      const o = group.outcomes;
      const ttf = group.time_to_failure;
      const kinds = Object.entries(group.failure_kinds).map(([k, n]) => esc(k) + ': ' + n).join('<br>') || '–';
      html += '<h3>Group ' + group.group + ': ' + esc(group.name) + '</h3>' + table(
        ['particles', 'success', 'failure', 'numerical failure', 'success rate (95 % CI)', 'mean time to failure (s)',
         'median (s)', 'horizon (s)', 'failure kinds'],
        [[group.particles, o.success, o.failure, o.numerical_failure,
          num(group.success_rate) + ' (' + num(group.success_ci95[0]) + ' – ' + num(group.success_ci95[1]) + ')',
          num(ttf.mean), num(ttf.median), num(ttf.horizon), kinds]]);
      html += '<b>Contact-sequence clusters</b>' + table(['#', 'count', 'novel', 'representative', 'signature'],
        group.sequence_clusters.map((c, i) => [i, c.count, c.novel ? 'novel' : '', c.representative,
          esc(c.signature.length > 400 ? c.signature.slice(0, 400) + ' …' : c.signature)]));
      html += '<b>Novel events</b>' + (group.novel_events.length ? table(['particle', 'time (s)', 'pair', 'kind', 'location (m)', 'rarity'],
        group.novel_events.map((e) => [e.particle, num(e.time, 4), esc(e.pair), e.kind, e.location.map((x) => num(x)).join(', '), num(e.rarity)]))
        : ' none<br>');
      html += '<b>Outcome outliers</b>' + (group.outliers.length ? table(['particle', 'cluster', 'metric', 'value', 'score'],
        group.outliers.map((e) => [e.particle, e.cluster, esc(e.metric), num(e.value), num(e.score)])) : ' none<br>');
      html += '<b>Sensitivity</b>' + (group.sensitivity.length ? table(['parameter', 'AUC', 'rank-biserial', 'direction', 'failures', 'successes'],
        group.sensitivity.map((s) => [esc(s.parameter), num(s.auc), num(s.rank_biserial), esc(s.direction), s.failures, s.successes]))
        : ' none (needs failures and successes)<br>');
      const search = group.search;
      if (search) {
        status.search_groups += 1;
        const p = search.failure_probability;
        if (p) {
          html += '<b>Search: failure probability (' + esc(p.method) + ')</b>' + table(
            ['P(margin < 0)', 'CV', '95 % interval', 'simulations', 'numerical failures'],
            [[num(p.estimate), num(p.cv), num(p.ci95[0]) + ' – ' + num(p.ci95[1]), p.simulations, p.numerical_failures]]);
        }
        if (search.boundaries.length) {
          html += '<b>Search: boundary points</b>' + table(['#', 'point', 'inside', 'outside', 'evaluations', 'differing events'],
            search.boundaries.map((b, i) => [i, Object.entries(b.point).map(([name, x]) => esc(name) + ' = ' + num(x, 4)).join('<br>'),
              esc(b.inside), esc(b.outside), b.evaluations, esc((b.differing_events || []).join('; '))]));
        }
      }
    }
    document.getElementById('summary').innerHTML = html;
  }
  renderSummary();

  const replayNote = document.getElementById('replay-note');
  if (!report.replay) {
    replayNote.textContent = report.why_no_replay;
    status.ready = true;
    status.why_no_replay = report.why_no_replay;
    publish();
    return;
  }

  // Tracks: the poses of each trace, decoded from base64 float32.
  const tracks = new Map();
  for (const record of JSON.parse(document.getElementById('partrace-poses').textContent)) {
    const bytes = Uint8Array.from(atob(record.poses), (c) => c.charCodeAt(0));
    const view = new DataView(bytes.buffer);
    const values = new Float32Array(bytes.length / 4);
    for (let i = 0; i < values.length; ++i) values[i] = view.getFloat32(4 * i, true);
    record.values = values;
    tracks.set(key(record.group, record.index), record);
  }
  const traces = report.traces.filter((t) => tracks.has(key(t.group, t.index)));
  const outcomeOrder = { failure: 0, numerical_failure: 1, success: 2 };
  const firstOfGroup = new Map();
  for (const t of report.traces) if (!firstOfGroup.has(t.group) || t.index < firstOfGroup.get(t.group)) firstOfGroup.set(t.group, t.index);
  const isFirst = (t) => firstOfGroup.get(t.group) === t.index;
  traces.sort((a, b) => a.group - b.group || isFirst(b) - isFirst(a) || outcomeOrder[a.outcome] - outcomeOrder[b.outcome] ||
    (clusterOf.get(key(a.group, a.index)) ?? 1e9) - (clusterOf.get(key(b.group, b.index)) ?? 1e9) || a.index - b.index);
  let endTime = 0;
  for (const track of tracks.values()) if (track.times.length) endTime = Math.max(endTime, track.times[track.times.length - 1]);

  // State of the replay: the selected particle (its events on the timeline) and the overlaid ones.
  // Particle 0 is the nominal robot when the particle type puts it first; it is drawn solid.
  const nominal = traces.find((t) => t.index === 0) || traces[0];
  const firstFailure = traces.find((t) => t.outcome !== 'success' && t.group === nominal.group && t !== nominal);
  let selected = nominal;
  const shown = new Set([nominal]);
  if (firstFailure) shown.add(firstFailure);
  let time = 0;
  let playing = false;
  let speed = 1;

  // The particle list.
  const list = document.getElementById('particles');
  function renderList() {
    let html = '<table><tr><th>show</th><th>group</th><th>particle</th><th>outcome</th><th>cluster</th><th>end (s)</th><th>notes</th></tr>';
    for (const t of traces) {
      const k = key(t.group, t.index);
      const notes = [t === nominal ? 'nominal (solid)' : '', novelParticles.has(k) ? 'novel event' : '', outlierParticles.has(k) ? 'outlier' : '',
        esc(t.outcome_detail)].filter((n) => n).join('; ');
      html += '<tr data-key="' + k + '" class="' + t.outcome + (t === selected ? ' selected' : '') + '"><td><input type="checkbox"' +
        (shown.has(t) ? ' checked' : '') + '></td><td>' + esc(t.group_name) + '</td><td>' + t.index + '</td><td class="outcome">' +
        t.outcome + '</td><td>' + (clusterOf.get(k) ?? '–') + '</td><td>' + num(t.end_time, 4) + '</td><td>' + notes + '</td></tr>';
    }
    list.innerHTML = html + '</table>';
    status.particles_listed = traces.length;
    status.left_out = report.replay_left_out;
  }
  list.addEventListener('click', (event) => {
    const row = event.target.closest('tr[data-key]');
    if (!row) return;
    const t = traces.find((x) => key(x.group, x.index) === row.dataset.key);
    if (event.target.type === 'checkbox') {
      if (event.target.checked) shown.add(t); else if (shown.size > 1) shown.delete(t); else event.target.checked = true;
    } else {
      selected = t;
      shown.add(t);
    }
    rebuild();
  });

  if (typeof THREE === 'undefined') {
    replayNote.textContent = 'three.js was not found when this report was written, so there is no 3D replay.';
    renderList();
    status.ready = true;
    publish();
    return;
  }

  // The scene: z up, orbit controls, lights.
  const container = document.getElementById('scene');
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (error) {
    replayNote.textContent = 'This browser could not start WebGL (' + error.message + '), so the replay cannot be drawn.';
    renderList();
    status.ready = true;
    status.webgl = false;
    publish();
    return;
  }
  status.webgl = true;
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(container.clientWidth, container.clientHeight);
  renderer.setClearColor(0xdfe6ea);
  container.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(40, container.clientWidth / container.clientHeight, 0.01, 1000);
  camera.up.set(0, 0, 1);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 0.9));
  const sun = new THREE.DirectionalLight(0xffffff, 0.6);
  sun.position.set(3, -4, 6);
  scene.add(sun);

  const palette = [0x1e88e5, 0x43a047, 0xfdd835, 0x8e24aa, 0x00acc1, 0xfb8c00, 0x6d4c41, 0x3949ab, 0xc0ca33, 0x5e35b1, 0x00897b, 0xd81b60];
  const failureColour = 0xe53935;

  // Scale of the scene (m): the spread of every recorded body position.
  const low = new THREE.Vector3(Infinity, Infinity, Infinity);
  const high = new THREE.Vector3(-Infinity, -Infinity, -Infinity);
  for (const track of tracks.values()) {
    const v = track.values;
    for (let i = 0; i < v.length; i += 7) {
      low.set(Math.min(low.x, v[i]), Math.min(low.y, v[i + 1]), Math.min(low.z, v[i + 2]));
      high.set(Math.max(high.x, v[i]), Math.max(high.y, v[i + 1]), Math.max(high.z, v[i + 2]));
    }
  }
  const centre = low.clone().add(high).multiplyScalar(0.5);
  const extent = Math.max(high.clone().sub(low).length(), 0.5);
  // Size of the robot (m): the spread of the bodies at the start and the size of their shapes.
  let robotSize = 0;
  for (const track of tracks.values()) {
    const v = track.values;
    for (let b = 0; b < track.bodies.length; ++b) {
      for (let c = b + 1; c < track.bodies.length; ++c) {
        robotSize = Math.max(robotSize, Math.hypot(v[7 * b] - v[7 * c], v[7 * b + 1] - v[7 * c + 1], v[7 * b + 2] - v[7 * c + 2]));
      }
    }
    for (const shape of track.shapes) {
      if (shape.body >= 0) robotSize = Math.max(robotSize, 2 * Math.hypot(...shape.position) + 2 * Math.max(0, ...shape.size));
    }
  }
  robotSize = Math.max(robotSize, 0.05 * extent, 1e-3);

  function shapeMesh(shape, material) {
    const s = shape.size;
    const group = new THREE.Group();
    const add = (geometry) => { const mesh = new THREE.Mesh(geometry, material); group.add(mesh); return mesh; };
    switch (shape.type) {
      case 'sphere': add(new THREE.SphereBufferGeometry(s[0], 24, 16)); break;
      case 'box': add(new THREE.BoxBufferGeometry(2 * s[0], 2 * s[1], 2 * s[2])); break;
      case 'cylinder': add(new THREE.CylinderBufferGeometry(s[0], s[0], 2 * s[1], 24)).rotation.x = Math.PI / 2; break;
      case 'capsule':
        add(new THREE.CylinderBufferGeometry(s[0], s[0], 2 * s[1], 24)).rotation.x = Math.PI / 2;
        add(new THREE.SphereBufferGeometry(s[0], 24, 12)).position.z = s[1];
        add(new THREE.SphereBufferGeometry(s[0], 24, 12)).position.z = -s[1];
        break;
      case 'disk_edge': add(new THREE.CylinderBufferGeometry(s[0], s[0], 0.04 * s[0], 32)).rotation.x = Math.PI / 2; break;
      case 'convex': add(new THREE.SphereBufferGeometry(s[0], 12, 8)).material = new THREE.MeshBasicMaterial({ color: material.color, wireframe: true }); break;
      case 'half_space': {
        const size = 3 * extent;
        const plane = add(new THREE.PlaneBufferGeometry(size, size));
        plane.material = new THREE.MeshLambertMaterial({ color: 0xb0bec5, side: THREE.DoubleSide });
        const grid = new THREE.GridHelper(size, Math.min(400, Math.ceil(size / (0.5 * robotSize))), 0x546e7a, 0x78909c);
        grid.rotation.x = Math.PI / 2;
        grid.position.z = 1e-3 * extent;
        group.add(grid);
        group.userData.plane = true;
        break;
      }
    }
    group.position.set(shape.position[0], shape.position[1], shape.position[2]);
    group.quaternion.set(shape.quaternion[1], shape.quaternion[2], shape.quaternion[3], shape.quaternion[0]);
    return group;
  }

  // Drawn particles: one root per shown particle, one group per body.
  let drawn = [];
  let environment = null;
  const linkMaterial = (t) => new THREE.MeshLambertMaterial({ color: t.outcome !== 'success' ? 0x8e0000 : 0x455a64,
    transparent: t !== nominal, opacity: t === nominal ? 1 : 0.35, depthWrite: t === nominal });
  // Rods (unit cylinders along y, scaled) draw the links between bodies and from a body to its shapes.
  const rodGeometry = new THREE.CylinderBufferGeometry(1, 1, 1, 10);
  const unitY = new THREE.Vector3(0, 1, 0);
  function placeRod(rod, from, to) {
    const direction = to.clone().sub(from);
    const length = direction.length();
    rod.visible = length > 1e-9;
    if (!rod.visible) return;
    const radius = 0.012 * robotSize;
    rod.position.copy(from).addScaledVector(direction, 0.5);
    rod.quaternion.setFromUnitVectors(unitY, direction.divideScalar(length));
    rod.scale.set(radius, length, radius);
  }
  function material(t, body) {
    const solid = t === nominal;
    const colour = t.outcome !== 'success' ? failureColour : palette[body % palette.length];
    return new THREE.MeshLambertMaterial({ color: colour, transparent: !solid, opacity: solid ? 1 : 0.35, depthWrite: solid });
  }
  function rebuild() {
    for (const d of drawn) scene.remove(d.root);
    if (environment) scene.remove(environment);
    drawn = [];
    const envTrack = tracks.get(key(selected.group, selected.index));
    environment = new THREE.Group();
    for (const shape of envTrack.shapes.filter((s) => s.body === -1)) {
      const mesh = shapeMesh(shape, new THREE.MeshLambertMaterial({ color: 0x9e9e9e }));
      if (mesh.userData.plane) {  // centre the finite ground under the robots
        mesh.updateMatrixWorld(true);
        const local = mesh.worldToLocal(centre.clone());
        mesh.children.forEach((c) => { c.position.x = local.x; c.position.y = local.y; });
      }
      environment.add(mesh);
    }
    scene.add(environment);
    for (const t of shown) {
      const track = tracks.get(key(t.group, t.index));
      const root = new THREE.Group();
      const bodies = track.bodies.map((name, b) => {
        const body = new THREE.Group();
        body.name = name;
        const m = material(t, b);
        const shapes = track.shapes.filter((s) => s.body === b);
        for (const shape of shapes) {
          body.add(shapeMesh(shape, m));
          const bone = new THREE.Mesh(rodGeometry, m);
          placeRod(bone, new THREE.Vector3(), new THREE.Vector3(...shape.position));
          body.add(bone);
        }
        if (!shapes.length) body.add(new THREE.Mesh(new THREE.SphereBufferGeometry(0.02 * robotSize, 12, 8), m));
        root.add(body);
        return body;
      });
      // Links from each body's origin to its parent's, moved with the poses.
      const linked = track.parents.map((p, b) => [p, b]).filter(([p]) => p >= 0);
      const links = linked.map(() => new THREE.Mesh(rodGeometry, linkMaterial(t)));
      for (const link of links) root.add(link);
      scene.add(root);
      drawn.push({ trace: t, track, root, bodies, links, linked });
    }
    status.bodies_drawn = drawn.reduce((n, d) => n + d.bodies.length, 0);
    status.shown = drawn.map((d) => d.trace.index);
    status.selected = selected.index;
    renderList();
    renderTimeline();
    seek(time);
  }

  // The timeline: a slider and the selected particle's events, named on hover.
  const slider = document.getElementById('time-slider');
  const timeline = document.getElementById('timeline');
  const tooltip = document.getElementById('tooltip');
  slider.max = endTime;
  slider.step = endTime / 2000 || 0.001;
  function renderTimeline() {
    const events = selected.events || [];
    timeline.innerHTML = events.map((e, i) => '<div class="event ' + e[1] + '" data-i="' + i + '" style="left:' +
      (endTime > 0 ? 100 * e[0] / endTime : 0) + '%"></div>').join('') + '<div class="cursor"></div>';
    status.timeline_events = events.length;
    status.timeline_particle = selected.index;
  }
  const eventName = (e) => e[1] + ' ' + e[2] + ' (' + e[3] + ') at ' + num(e[0], 5) + ' s';
  timeline.addEventListener('mousemove', (event) => {
    const marker = event.target.closest('.event');
    if (!marker) { tooltip.style.display = 'none'; return; }
    tooltip.textContent = eventName(selected.events[marker.dataset.i]);
    tooltip.style.display = 'block';
    tooltip.style.left = event.clientX + 10 + 'px';
    tooltip.style.top = event.clientY + 14 + 'px';
  });
  timeline.addEventListener('mouseleave', () => { tooltip.style.display = 'none'; });
  timeline.addEventListener('click', (event) => {
    const marker = event.target.closest('.event');
    if (marker) seek(selected.events[marker.dataset.i][0]);
  });
  slider.addEventListener('input', () => seek(Number(slider.value)));

  // The sample shown at `t`: the last one at or before it (a particle that ended stays as it ended).
  function sampleAt(times, t) {
    let lowIndex = 0, highIndex = times.length - 1;
    if (t <= times[0]) return 0;
    while (lowIndex < highIndex) {
      const mid = (lowIndex + highIndex + 1) >> 1;
      if (times[mid] <= t) lowIndex = mid; else highIndex = mid - 1;
    }
    return lowIndex;
  }
  function seek(t) {
    time = Math.min(Math.max(t, 0), endTime);
    for (const d of drawn) {
      const i = sampleAt(d.track.times, time);
      const v = d.track.values;
      d.bodies.forEach((body, b) => {
        const o = (i * d.bodies.length + b) * 7;
        body.position.set(v[o], v[o + 1], v[o + 2]);
        body.quaternion.set(v[o + 4], v[o + 5], v[o + 6], v[o + 3]);
      });
      d.linked.forEach(([parent, child], k) => placeRod(d.links[k], d.bodies[parent].position, d.bodies[child].position));
    }
    // The camera follows the selected particle's first body.
    const followed = drawn.find((d) => d.trace === selected);
    if (follow.checked && followed) {
      const shift = followed.bodies[0].position.clone().sub(controls.target);
      controls.target.add(shift);
      camera.position.add(shift);
      controls.update();
    }
    slider.value = time;
    document.getElementById('time-label').textContent = time.toFixed(3) + ' s';
    const cursor = timeline.querySelector('.cursor');
    if (cursor) cursor.style.left = (endTime > 0 ? 100 * time / endTime : 0) + '%';
    renderer.render(scene, camera);
  }

  const playButton = document.getElementById('play');
  playButton.addEventListener('click', () => {
    playing = !playing;
    if (playing && time >= endTime) time = 0;
    playButton.textContent = playing ? 'pause' : 'play';
  });
  document.getElementById('speed').addEventListener('change', (event) => { speed = Number(event.target.value); });
  let last = null;
  function frame(now) {
    if (playing && last !== null) {
      seek(time + speed * (now - last) / 1000);
      if (time >= endTime) { playing = false; playButton.textContent = 'play'; }
    } else {
      renderer.render(scene, camera);
    }
    last = now;
    requestAnimationFrame(frame);
  }
  controls.addEventListener('change', () => renderer.render(scene, camera));
  window.addEventListener('resize', () => {
    camera.aspect = container.clientWidth / container.clientHeight;
    camera.updateProjectionMatrix();
    renderer.setSize(container.clientWidth, container.clientHeight);
  });

  const follow = document.getElementById('follow');
  const start = tracks.get(key(selected.group, selected.index)).values;
  controls.target.set(start[0], start[1], start[2]);
  camera.position.copy(controls.target).add(new THREE.Vector3(0.9, -1.6, 0.6).multiplyScalar(1.1 * robotSize));
  // Keep the camera above every ground plane (a ramp may slope up behind it).
  for (const shape of tracks.get(key(selected.group, selected.index)).shapes) {
    if (shape.type !== 'half_space' || shape.body !== -1) continue;
    const q = shape.quaternion;
    const normal = new THREE.Vector3(0, 0, 1).applyQuaternion(new THREE.Quaternion(q[1], q[2], q[3], q[0]));
    const height = camera.position.clone().sub(new THREE.Vector3(...shape.position)).dot(normal);
    if (height < 0.5 * robotSize) camera.position.addScaledVector(normal, 0.5 * robotSize - height);
  }
  controls.update();

  // #show=I,J,...&time=T: those particles (the last one selected) at T seconds, e.g. to share a view.
  const hash = decodeURIComponent(location.hash);
  const showHash = /show=([0-9,]+)/.exec(hash);
  const timeHash = /time=([-+0-9.eE]+)/.exec(hash);
  if (showHash) {
    const picked = showHash[1].split(',').map((i) => traces.find((t) => String(t.index) === i)).filter((t) => t);
    if (picked.length) {
      shown.clear();
      for (const t of picked) shown.add(t);
      selected = picked[picked.length - 1];
    }
  }
  if (timeHash) time = Number(timeHash[1]);
  // #probe=PARTICLE,BODY,TIME: only that particle, at that time; its body's drawn world pose.
  const probe = /probe=([^,]+),([^,]+),([^,&]+)/.exec(hash);
  if (probe) {
    const t = traces.find((x) => String(x.index) === probe[1]);
    if (t) {
      selected = t;
      shown.clear();
      shown.add(t);
    }
    time = Number(probe[3]);
  }
  rebuild();
  if (probe) {
    const d = drawn.find((x) => String(x.trace.index) === probe[1]);
    const body = d && (d.bodies[Number(probe[2])] || d.bodies.find((b) => b.name === probe[2]));
    if (body) {
      scene.updateMatrixWorld(true);
      const position = new THREE.Vector3();
      const quaternion = new THREE.Quaternion();
      body.matrixWorld.decompose(position, quaternion, new THREE.Vector3());
      const e = body.matrixWorld.elements;
      status.probe = { particle: d.trace.index, body: body.name, time: time,
        sample_time: d.track.times[sampleAt(d.track.times, time)],
        position: [e[12], e[13], e[14]], quaternion: [quaternion.w, quaternion.x, quaternion.y, quaternion.z] };
    } else {
      status.probe = { error: 'no particle ' + probe[1] + ' with body ' + probe[2] + ' in the replay' };
    }
  }
  requestAnimationFrame(frame);
  const rect = container.getBoundingClientRect();
  status.scene_rect = [rect.left + window.scrollX, rect.top + window.scrollY, rect.width, rect.height];
  status.load_ms = Math.round(performance.now());  // since navigation began
  status.ready = true;
  status.replay = true;
  publish();
})();
)partrace";

}  // namespace partrace::io::detail
