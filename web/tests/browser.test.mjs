// The viewer in a real browser (Debian's Chromium, driven by playwright-core) against a real
// `tangle serve`: the page loads with no console errors, the scene renders (pixels where the
// card and the robot are differ from the background), a plan plays (the ring moves between two
// screenshots), Grow changes the roadmap, Save writes it; the API answers bad requests with a
// 4xx and a message and keeps serving. Screenshots go to --out.
//
// node tests/browser.test.mjs --tangle build/tangle --out build/tests/browser [--chromium /usr/bin/chromium]
import { execFileSync, spawn } from 'node:child_process';
import { copyFileSync, mkdirSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { chromium } from 'playwright-core';

const args = Object.fromEntries(process.argv.slice(2).reduce((acc, a, i, all) => (a.startsWith('--') ? [...acc, [a.slice(2), all[i + 1]]] : acc), []));
const tangle = resolve(args.tangle ?? '../build/tangle');
const out = resolve(args.out ?? 'test-output');
const browserPath = args.chromium ?? '/usr/bin/chromium';
const source = resolve(new URL('../..', import.meta.url).pathname);
mkdirSync(out, { recursive: true });

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) ++failures;
}

// A copy of the bundled roadmap, so that Save does not touch the source tree.
const work = mkdtempSync(join(tmpdir(), 'tangle-browser-'));
const roadmapFile = join(work, 'roadmap.json');
copyFileSync(join(source, 'problems/ring_card/roadmap.json'), roadmapFile);

// `tangle serve` on the bundled scene with this roadmap file; its address and what it printed.
async function startServer(roadmap) {
  const child = spawn(tangle, ['serve', '--scene', join(source, 'problems/ring_card/scene.yaml'), '--port', '0', '--roadmap', roadmap, '--grow-time', '3'], { stdio: ['ignore', 'pipe', 'inherit'] });
  let text = '';
  const address = await new Promise((ok, fail) => {
    const timer = setTimeout(() => fail(new Error('tangle serve printed no address within 60 s')), 60000);
    child.stdout.on('data', (d) => {
      text += d;
      const m = text.match(/http:\/\/[\d.]+:(\d+)\//);
      if (m) { clearTimeout(timer); ok(m[0]); }
    });
    child.on('exit', (code) => fail(new Error('tangle serve exited with ' + code)));
  });
  return { child, address, printed: () => text };
}
const { child: server, address: base } = await startServer(roadmapFile);
console.log('server at ' + base);

// Whatever goes wrong from here on, the server does not outlive the test (it holds CTest's pipe).
process.on('exit', () => server.kill('SIGKILL'));
const browser = await chromium.launch({
  executablePath: browserPath,
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
}).catch((e) => { console.log('FAIL cannot start Chromium: ' + e.message); process.exit(1); });
const page = await browser.newPage({ viewport: { width: 1200, height: 800 } });
const consoleErrors = [];
page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
page.on('pageerror', (e) => consoleErrors.push(String(e)));

try {
  await page.goto(base);
  await page.waitForFunction(() => window.tangle && window.tangle.ready, null, { timeout: 60000 });
  await page.waitForFunction(() => window.tangle.frameCount > 3);
  // Idle, the page does not draw frame after frame.
  await page.waitForTimeout(500);
  const idle0 = await page.evaluate(() => window.tangle.renderCount);
  await page.waitForTimeout(1000);
  const idle1 = await page.evaluate(() => window.tangle.renderCount);
  check(idle1 - idle0 <= 2, `idle, the page draws no frames (${idle1 - idle0} in 1 s)`);
  // The idle page's CPU, reported (not asserted: CI is loaded): the renderer's task time over 3 s.
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Performance.enable');
  const taskTime = async () => (await cdp.send('Performance.getMetrics')).metrics.find((m) => m.name === 'TaskDuration').value;
  const task0 = await taskTime();
  await page.waitForTimeout(3000);
  const idleShare = (await taskTime() - task0) / 3;
  console.log(`info idle, the page's main thread is busy ${(100 * idleShare).toFixed(1)} % of the time (3 s)`);
  const st0 = await page.evaluate(() => window.tangle.state());
  check(st0.roadmap && st0.roadmap.vertices > 0, `the roadmap is drawn (${st0.roadmap?.vertices} vertices, components ${st0.roadmap?.components})`);
  check(st0.handles.length === 2 && st0.handles.every((h) => h.valid), 'start and goal handles placed at the first problem, both free');

  // The scene renders: with the roadmap and the handles hidden, the card and the robot's torso
  // are drawn where they are (not the background colour).
  await page.uncheck('#show-roadmap');
  await page.uncheck('#show-handles');
  const differs = (c, bg) => Math.abs(c[0] - bg[0]) + Math.abs(c[1] - bg[1]) + Math.abs(c[2] - bg[2]) > 30;
  const probe = await page.evaluate(() => {
    const t = window.tangle;
    const card = t.worldPoint('card', -0.06, 0.03, 0.0);       // a solid corner of the card
    const torso = t.worldPoint('torso_lift_link', 0, 0, 0.0);
    // The card and the torso must lie in view for their pixels to mean anything.
    const inView = [card, torso].every((p) => { const s = t.project(...p); return s.x > 0 && s.y > 0 && s.x < innerWidth && s.y < innerHeight; });
    return { inView, card: t.pixelAt(...card), torso: t.pixelAt(...torso), sky: t.pixelAtScreen(0.97, 0.04), bg: t.background };
  });
  check(probe.inView, 'the card and the torso are in view');
  check(differs(probe.card, probe.bg), `the card is drawn (pixel ${probe.card} vs background ${probe.bg})`);
  check(differs(probe.torso, probe.bg), `the robot is drawn (pixel ${probe.torso})`);
  check(!differs(probe.sky, probe.bg), `empty space (the top right corner) shows the background (pixel ${probe.sky})`);
  await page.screenshot({ path: join(out, 'scene.png') });

  // Roadmap view.
  await page.check('#show-roadmap');
  await page.screenshot({ path: join(out, 'roadmap.png') });

  // Plan TakeOut from the page and watch it.
  await page.selectOption('#problem', 'takeout');
  await page.waitForTimeout(300);
  await page.click('#plan');
  await page.waitForFunction(() => window.tangle.state().duration > 0 || /planning: /.test(window.tangle.state().status), null, { timeout: 300000 });
  const planned = await page.evaluate(() => window.tangle.state());
  check(planned.duration > 0, `Plan: ${planned.status.split('\n')[0]}`);
  if (planned.duration > 0) {
    check(!/REJECTS/.test(planned.status), 'the validator accepts the plan');
    await page.waitForTimeout(700);
    const drawn0 = await page.evaluate(() => window.tangle.renderCount);
    await page.waitForTimeout(500);
    const moving = await page.evaluate(() => window.tangle.state());
    const drawn1 = await page.evaluate(() => window.tangle.renderCount);
    check(moving.time > 0, `it plays (t = ${moving.time.toFixed(2)} s after 1.2 s)`);
    check(drawn1 > drawn0, `playing, it draws (${drawn1 - drawn0} frames in 0.5 s: ${((drawn1 - drawn0) / 0.5).toFixed(0)} fps here, headless Chromium with software GL)`);
    check(!(await page.isChecked('#show-handles')) && !(await page.isChecked('#show-roadmap')), 'playing, the handles and the roadmap are hidden');
    await page.evaluate((d) => window.tangle.setTime(0.5 * d), planned.duration);
    const a = await page.evaluate(() => window.tangle.state());
    // The camera follows the ring: it is near the middle of the picture, a few tens of cm away.
    const onScreen = await page.evaluate((o) => window.tangle.project(o[0], o[1], o[2]), a.object);
    const away = Math.hypot(a.camera[0] - a.object[0], a.camera[1] - a.object[1], a.camera[2] - a.object[2]);
    check(Math.abs(onScreen.x - 600) < 120 && Math.abs(onScreen.y - 368) < 120 && away < 0.8,
          `the camera follows the ring (on screen at ${onScreen.x.toFixed(0)}, ${onScreen.y.toFixed(0)}, ${(away * 100).toFixed(0)} cm away)`);
    const arms = await page.evaluate(() => window.tangle.arms());
    check(arms.length === 2 && arms.every((x) => x.labelled) && arms[0].color !== arms[1].color,
          `the two arms are labelled and drawn in their own colours (${arms.map((x) => x.name + ' #' + x.color.toString(16)).join(', ')})`);
    const shotA = await page.screenshot({ path: join(out, 'plan-half.png') });
    await page.evaluate((d) => window.tangle.setTime(0.85 * d), planned.duration);
    const b = await page.evaluate(() => window.tangle.state());
    const shotB = await page.screenshot({ path: join(out, 'plan-later.png') });
    const moved = Math.hypot(a.object[0] - b.object[0], a.object[1] - b.object[1], a.object[2] - b.object[2]);
    check(moved > 0.01, `the ring moves between the two screenshots (${(moved * 100).toFixed(1)} cm)`);
    check(!shotA.equals(shotB), 'the two screenshots differ');
    check(/held by|resting/.test(a.holder), `the holder is shown ("${a.holder}")`);
    const marks = await page.locator('#marks div').count();
    check(marks >= 2, `grasp and release events marked on the timeline (${marks})`);
    // The grippers opening at the start hold nothing: the first event is a grasp.
    const firstMark = await page.evaluate(() => { const m = document.querySelector('#marks div'); return { kind: m.className, title: m.title }; });
    check(firstMark.kind === 'grasp' && /grasps the ring/.test(firstMark.title), `the first event is a grasp ("${firstMark.title}")`);
    // A tick shows its tooltip under the pointer (it is what the pointer meets) and seeks when clicked.
    const tick = await page.evaluate(() => {
      const m = document.querySelectorAll('#marks div')[1], r = m.getBoundingClientRect();
      const hit = document.elementFromPoint(r.left + r.width / 2, r.top + r.height / 2);
      return { x: r.left + r.width / 2, y: r.top + r.height / 2, reached: hit === m, title: m.title };
    });
    check(tick.reached, `a grasp/release tick is under the pointer, its tooltip "${tick.title}"`);
    await page.mouse.click(tick.x, tick.y);
    const atTick = await page.evaluate(() => window.tangle.state());
    const tickTime = Number(tick.title.split(' ')[0]);
    check(Math.abs(atTick.time - tickTime) < 0.05 && !atTick.playing, `clicking the tick seeks to it (t = ${atTick.time.toFixed(2)} s, the tick ${tickTime} s)`);
    // Clicking the holders' band seeks to that point of the plan.
    const band = await page.locator('#holders').boundingBox();
    await page.mouse.click(band.x + 0.25 * band.width, band.y + band.height / 2);
    const atBand = await page.evaluate(() => window.tangle.state());
    check(Math.abs(atBand.time - 0.25 * planned.duration) < 0.02 * planned.duration, `clicking the band at a quarter seeks there (${atBand.time.toFixed(1)} of ${planned.duration.toFixed(1)} s)`);
    // The validator's verdict is on the page, with the seed and strategy the plan was made with.
    const answer = await page.evaluate(() => window.tangle.lastAnswer);
    check(/validated: valid \(\d+ states checked/.test(planned.status) && answer.valid && answer.seed === 1 && answer.strategy === 'lazy',
          `the validator's verdict is shown ("${planned.status.split('\n').find((l) => /validated/.test(l))}", seed ${answer.seed}, ${answer.strategy})`);
    // Segment kinds on the timeline, and stepping from event to event.
    const kinds = await page.evaluate(() => [...document.querySelectorAll('#kinds div')].map((d) => d.dataset.kind));
    check(['transit', 'approach', 'grasp', 'transfer', 'release'].every((k) => kinds.includes(k)), `the timeline shows the segment kinds (${[...new Set(kinds)].join(', ')})`);
    const events = await page.evaluate(() => { window.tangle.setTime(0); return [...document.querySelectorAll('#marks div')].map((m) => Number(m.title.split(' ')[0])); });
    await page.click('#next-event');
    const e1 = (await page.evaluate(() => window.tangle.state())).time;
    await page.keyboard.press('n');
    const e2 = (await page.evaluate(() => window.tangle.state())).time;
    await page.keyboard.press('p');
    const e3 = (await page.evaluate(() => window.tangle.state())).time;
    check(Math.abs(e1 - events[0]) < 0.01 && Math.abs(e2 - events[1]) < 0.01 && Math.abs(e3 - events[0]) < 0.01,
          `next and previous event step between grasps and releases (${e1.toFixed(2)}, ${e2.toFixed(2)}, back to ${e3.toFixed(2)} s)`);
    // A handover: the new hand has grasped and the old one not yet let go; who holds what is
    // readable (the arms labelled and tinted, the ring in its holder's colour).
    const handover = await page.evaluate(() => {
      const m = [...document.querySelectorAll('#marks div')].map((d) => ({ kind: d.className, t: Number(d.title.split(' ')[0]), title: d.title }));
      for (let i = 1; i < m.length; ++i)
        if (m[i].kind === 'grasp') { const r = m.slice(i + 1).find((x) => x.kind === 'release'); if (r && i > 0) return { t: (m[i].t + r.t) / 2, grasp: m[i].title, release: r.title }; }
      return null;
    });
    check(handover !== null, `the plan has a handover (${handover ? handover.grasp + ', then ' + handover.release : 'none'})`);
    if (handover) {
      await page.evaluate((t) => window.tangle.setTime(t), handover.t);
      await page.click('#view-front');  // from in front of the robot: both hands at the ring
      await page.waitForTimeout(100);
      await page.screenshot({ path: join(out, 'handover.png') });
      const during = await page.evaluate(() => window.tangle.state().holder);
      check(/held by \w+; \w+ (closes on it|lets go|approaches|backs off)/.test(during), `mid-handover the timeline says who holds it and what the other hand does ("${during}")`);
    }
    // The joint readout follows the time shown: at a waypoint it reads the plan's values.
    await page.click('#joints-panel summary');
    const jointCheck = await page.evaluate(() => {
      const plan = window.tangle.lastPlan, w = plan.segments[Math.floor(plan.segments.length / 2)].waypoints[0];
      window.tangle.setTime(w.time);
      const shown = window.tangle.joints();
      let worst = 0;
      plan.variables.forEach((n, i) => { worst = Math.max(worst, Math.abs(shown[n] - w.q[i])); });
      return { worst, n: plan.variables.length, t: w.time };
    });
    check(jointCheck.worst < 2e-3, `the joint readout shows the plan's ${jointCheck.n} values at t = ${jointCheck.t.toFixed(2)} s (worst difference ${jointCheck.worst.toExponential(1)})`);
    // A joint slider poses the robot (the server's forward kinematics): the forearm moves.
    const links = (await (await fetch(base + 'api/scene')).json()).robot.links.map((l) => l.name);
    const forearm = ['r_forearm_link', 'r_elbow_flex_link', 'r_forearm_roll_link'].find((n) => links.includes(n));
    await page.evaluate((n) => { window.tangle.forearm = n; }, forearm);
    const elbow = await page.evaluate(() => {
      const before = window.tangle.worldPoint(window.tangle.forearm, 0, 0, 0);
      const row = [...document.querySelectorAll('#joints .joint')].find((r) => r.firstChild.textContent === 'r_shoulder_lift_joint');
      if (!row) return null;
      const input = row.querySelector('input');
      input.value = String(Number(input.value) + (Number(input.value) + 0.3 < Number(input.max) ? 0.3 : -0.3));
      input.dispatchEvent(new Event('input'));
      return before;
    });
    await page.waitForTimeout(600);
    const elbowAfter = await page.evaluate(() => window.tangle.worldPoint(window.tangle.forearm, 0, 0, 0));
    check(elbow !== null && Math.hypot(elbowAfter[0] - elbow[0], elbowAfter[1] - elbow[1], elbowAfter[2] - elbow[2]) > 0.02,
          `the r_shoulder_lift_joint slider moves the forearm (${elbow ? (100 * Math.hypot(elbowAfter[0] - elbow[0], elbowAfter[1] - elbow[1], elbowAfter[2] - elbow[2])).toFixed(1) : '-'} cm)`);
    await page.screenshot({ path: join(out, 'joint-sliders.png') });
    await page.click('#joints-panel summary');
    // The halo: the ring is small from the view of the whole robot (it shows), large close up (not).
    await page.click('#view-robot');
    const far = await page.evaluate(() => window.tangle.halo());
    await page.click('#view-front');
    const near = await page.evaluate(() => window.tangle.halo());
    check(far.shown && !near.shown, `the ring has a halo when small (${far.pixels.toFixed(0)} px: ${far.shown}), none close up (${near.pixels.toFixed(0)} px: ${near.shown})`);
  }

  // Click on Plan to playing against `tangle plan` + `tangle validate` on the command line,
  // TakeOut, seed 1, lazy, both on every core: interleaved pairs, the medians and the median of
  // the pairs' ratios reported (not asserted: CI machines are loaded).
  {
    const pairs = [], file = join(work, 'takeout-cli.json');
    for (let i = 0; i < 5; ++i) {
      await page.evaluate(() => { window.tangle.pause(); window.tangle.lastAnswer = null; });
      const t0 = performance.now();
      await page.click('#plan');
      await page.waitForFunction(() => window.tangle.lastAnswer && window.tangle.state().playing, null, { timeout: 300000, polling: 10 });
      const pageS = (performance.now() - t0) / 1000;
      const t1 = performance.now();
      execFileSync(tangle, ['plan', 'takeout', '-o', file, '--seed', '1', '-q']);
      execFileSync(tangle, ['validate', 'takeout', file]);
      pairs.push({ page: pageS, cli: (performance.now() - t1) / 1000 });
    }
    const median = (xs) => { const v = [...xs].sort((a, b) => a - b); return v.length % 2 ? v[(v.length - 1) >> 1] : 0.5 * (v[v.length / 2 - 1] + v[v.length / 2]); };
    const answer = await page.evaluate(() => window.tangle.lastAnswer);
    check(answer && answer.valid && answer.seed === 1, `TakeOut planned from the page ${pairs.length} times, valid, seed ${answer?.seed}`);
    // Why these grasps: the panel says what level 2 tried, as `tangle plan --explain` does.
    const why = await page.evaluate(() => document.getElementById('why').textContent);
    const cli = execFileSync(tangle, ['plan', 'takeout', '-o', file, '--seed', '1', '-q', '--explain']).toString();
    check(/follows 24 grasps/.test(why) && /takes over/.test(why) && cli.includes(why.trim().split('\n')[1]),
          `the Why panel says what level 2 tried, as --explain does ("${why.split('\n')[1]?.slice(0, 90)}...")`);
    await page.click('#why-panel summary');
    await page.screenshot({ path: join(out, 'why-panel.png') });
    await page.click('#why-panel summary');
    console.log(`info click on Plan to playing, TakeOut: median ${median(pairs.map((p) => p.page)).toFixed(2)} s; tangle plan + validate: median ` +
                `${median(pairs.map((p) => p.cli)).toFixed(2)} s; page/CLI median of ${pairs.length} interleaved pairs ${median(pairs.map((p) => p.page / p.cli)).toFixed(2)} ` +
                `(${pairs.map((p) => `${p.page.toFixed(2)}/${p.cli.toFixed(2)}`).join(', ')})`);
  }

  // Progress while planning, and Cancel: CenterHook with the paper's strategy takes a few seconds.
  // Cancel is clicked as soon as progress shows; a plan that ended before Cancel reached the
  // server (a fast machine) is tried again with the next seed, so the check never races.
  await page.selectOption('#problem', 'center_hook');
  await page.selectOption('#strategy', 'paper');
  let progressText = '', cancelShown = false, cancelled = '', cancelTries = 0;
  for (let seed = 2; seed <= 7 && !/cancelled/.test(cancelled); ++seed) {
    ++cancelTries;
    await page.fill('#seed', String(seed));
    await page.evaluate(() => { window.tangle.lastProgress = null; });  // what the plans before left
    await page.click('#plan');
    const progressing = await page.waitForFunction(() => { const p = window.tangle.lastProgress; return p && p.running && p.lines > 0 ? p : null; },
                                                   null, { timeout: 120000, polling: 10 }).then((h) => h.jsonValue()).catch(() => null);
    progressText = progressing === null ? '' : await page.evaluate(() => window.tangle.state().status);
    cancelShown = await page.isVisible('#cancel');
    await page.click('#cancel', { timeout: 5000 }).catch(() => {});  // hidden again when the plan ended meanwhile
    if (cancelTries === 1) await page.screenshot({ path: join(out, 'plan-progress.png') });
    await page.waitForFunction(() => !document.getElementById('plan').disabled, null, { timeout: 120000 });
    cancelled = await page.evaluate(() => window.tangle.state().status);
  }
  check(/planning center_hook \(\d+\.\d s, \d+ steps\)/.test(progressText),
        `while planning, the page shows the stage and the time ("${progressText.slice(0, 110)}")`);
  check(cancelShown, 'a Cancel button shows while planning');
  check(/cancelled/.test(cancelled) && !(await page.isVisible('#cancel')),
        `Cancel ends the plan ("${cancelled.slice(0, 100)}"; ${cancelTries} plans started)`);
  await page.selectOption('#strategy', 'lazy');
  await page.fill('#seed', '1');
  // CenterHook planned and shown at the moment the ring is nearest the card's middle (between the holes).
  await page.evaluate(() => { window.tangle.lastAnswer = null; });
  await page.click('#plan');
  await page.waitForFunction(() => !document.getElementById('plan').disabled, null, { timeout: 300000 });
  const hook = await page.evaluate(() => ({ ...window.tangle.state(), answered: window.tangle.lastAnswer !== null }));
  check(hook.answered && hook.duration > 0 && /validated: valid/.test(hook.status), `CenterHook plans and validates from the page (${hook.status.split('\n')[0].slice(0, 80)})`);
  if (hook.duration > 0) {
    const atHoles = await page.evaluate(() => {
      const card = window.tangle.worldPoint('card', 0, 0, 0), d = window.tangle.state().duration;
      let best = 0, bestD = Infinity;
      for (let k = 0; k <= 400; ++k) {
        window.tangle.setTime(d * k / 400);
        const o = window.tangle.state().object;
        const dist = Math.hypot(o[0] - card[0], o[1] - card[1], o[2] - card[2]);
        if (dist < bestD) { bestD = dist; best = d * k / 400; }
      }
      window.tangle.setTime(best);
      return { t: best, dist: bestD };
    });
    await page.click('#view-front');
    await page.waitForTimeout(100);
    await page.screenshot({ path: join(out, 'center-hook-at-holes.png') });
    check(atHoles.dist < 0.05, `CenterHook shown where the ring passes the holes (t = ${atHoles.t.toFixed(1)} s, ${(100 * atHoles.dist).toFixed(1)} cm from the card's middle)`);
  }

  // The view presets: from the top the camera stands above what it looks at.
  await page.click('#view-top');
  const top = await page.evaluate(() => window.tangle.state());
  check(top.camera[2] - top.target[2] > 0.4 && Math.hypot(top.camera[0] - top.target[0], top.camera[1] - top.target[1]) < 0.1,
        `the top view looks down (${((top.camera[2] - top.target[2]) * 100).toFixed(0)} cm above)`);
  await page.screenshot({ path: join(out, 'plan-top.png') });
  // The camera followed the ring; back to the view of the whole robot for the editing below.
  await page.click('#view-robot');
  // Grow: a start and a goal in free space, far from every vertex: Algorithm 1 adds them as a
  // new component.
  await page.check('#show-handles');
  const before = await page.evaluate(() => window.tangle.state().roadmap);
  await page.evaluate(() => window.tangle.setHandles([0.40, 0.22, 1.2, 1, 0, 0, 0], [0.40, -0.22, 1.2, 1, 0, 0, 0]));
  const placed = await page.evaluate(() => window.tangle.state().handles);
  check(placed.every((h) => h.valid), 'the two free handle poses check free');
  await page.click('#grow');
  await page.waitForFunction(() => window.tangle.lastGrow !== null || /growing the roadmap: /.test(window.tangle.state().status), null, { timeout: 120000 });
  const grown = await page.evaluate(() => window.tangle.state());
  check(grown.roadmap.vertices > before.vertices, `Grow adds vertices (${before.vertices} -> ${grown.roadmap.vertices}): ${grown.status.split('\n')[0]}`);
  check(JSON.stringify(grown.roadmap.components) !== JSON.stringify(before.components), `the components change (${before.components} -> ${grown.roadmap.components})`);
  await page.screenshot({ path: join(out, 'roadmap-grown.png') });
  // The roadmap's vertices: oriented (axes drawn), a hover says what one is, a click selects it,
  // Delete removes it and Undo brings it back; Undo also takes back the Grow.
  // A vertex drawn clear of the panel and the timeline.
  const where = await page.evaluate((n) => {
    for (let i = 0; i < n; ++i) {
      const p = window.tangle.vertexOnScreen(i);
      if (p.x > 340 && p.x < 1150 && p.y > 60 && p.y < 700) return p;
    }
    return window.tangle.vertexOnScreen(0);
  }, grown.roadmap.vertices);
  await page.mouse.move(where.x, where.y);
  await page.waitForTimeout(100);
  const hover = await page.evaluate(() => ({ shown: !document.getElementById('vertex-tip').hidden, text: document.getElementById('vertex-tip').textContent }));
  check(hover.shown && /^vertex \d+.*component \d+ \(\d+ vertices\), \d+ edges/.test(hover.text), `hovering a vertex says what it is ("${hover.text}")`);
  await page.mouse.click(where.x, where.y);
  const picked = await page.evaluate(() => window.tangle.selectedVertex);
  check(picked !== null && await page.isVisible('#delete-vertex'), `clicking a vertex selects it (vertex ${picked})`);
  // Close to the card, where the hooked vertices are: their axes tell the orientations apart.
  await page.evaluate(() => { const c = window.tangle.worldPoint('card', 0, 0, 0); window.tangle.lookAt(c[0], c[1], c[2], 0.32); });
  await page.uncheck('#show-handles');
  await page.waitForTimeout(100);
  await page.screenshot({ path: join(out, 'roadmap-orientations.png') });
  await page.check('#show-handles');
  await page.check('#follow');
  await page.click('#view-robot');
  await page.click('#delete-vertex');
  await page.waitForFunction(() => /^deleted vertex|deleting the vertex: /.test(window.tangle.state().status), null, { timeout: 30000 });
  const deleted = await page.evaluate(() => window.tangle.state());
  check(deleted.roadmap.vertices === grown.roadmap.vertices - 1, `Delete removes it (${grown.roadmap.vertices} -> ${deleted.roadmap.vertices} vertices): ${deleted.status}`);
  await page.click('#undo');
  await page.waitForFunction(() => /^undone|undoing: /.test(window.tangle.state().status), null, { timeout: 30000 });
  const undone = await page.evaluate(() => window.tangle.state());
  check(undone.roadmap.vertices === grown.roadmap.vertices, `Undo brings it back (${undone.roadmap.vertices} vertices)`);
  await page.evaluate(() => { document.getElementById('status').textContent = ''; });
  await page.click('#undo');
  await page.waitForFunction(() => /^undone|undoing: /.test(window.tangle.state().status), null, { timeout: 30000 });
  const ungrown = await page.evaluate(() => window.tangle.state());
  check(ungrown.roadmap.vertices === before.vertices, `Undo again takes back the Grow (${ungrown.roadmap.vertices} vertices, as before it)`);
  // Grow again, for the Save below.
  await page.evaluate(() => { window.tangle.lastGrow = null; });
  await page.click('#grow');
  await page.waitForFunction(() => window.tangle.lastGrow !== null || /growing the roadmap: /.test(window.tangle.state().status), null, { timeout: 120000 });
  const regrown = await page.evaluate(() => window.tangle.state());
  grown.roadmap = regrown.roadmap;

  // Drag the goal handle with the mouse along its x arrow (TransformControls, as a person does):
  // find the arrow on screen by hovering along the projected x axis, then drag. Start and goal
  // stand at the same pose (as in FlipReinsert): only the goal, the handle edited, may move.
  await page.evaluate(() => window.tangle.setHandles([0.40, -0.22, 1.2, 1, 0, 0, 0], [0.40, -0.22, 1.2, 1, 0, 0, 0]));
  await page.click('#edit-goal');
  const before_drag = (await page.evaluate(() => window.tangle.state())).handles[1].pose;
  const origin = await page.evaluate((p) => window.tangle.project(p[0], p[1], p[2]), before_drag);
  const tip = await page.evaluate((p) => window.tangle.project(p[0] + 0.05, p[1], p[2]), before_drag);
  const len = Math.hypot(tip.x - origin.x, tip.y - origin.y), ux = (tip.x - origin.x) / len, uy = (tip.y - origin.y) / len;
  let grab = null;
  for (let d = 12; d < 160 && !grab; d += 6) {
    await page.mouse.move(origin.x + ux * d, origin.y + uy * d);
    if ((await page.evaluate(() => window.tangle.hoveredAxis(1))) === 'X') grab = { x: origin.x + ux * d, y: origin.y + uy * d };
  }
  check(grab !== null, 'the goal handle\'s x arrow is found under the mouse');
  if (grab) {
    await page.mouse.down();
    for (let k = 1; k <= 10; ++k) await page.mouse.move(grab.x + ux * 6 * k, grab.y + uy * 6 * k);
    await page.mouse.up();
    await page.waitForTimeout(400);  // the collision check after a drag
    const after_drag = (await page.evaluate(() => window.tangle.state())).handles[1].pose;
    const dx = after_drag[0] - before_drag[0];
    check(dx > 0.005 && Math.abs(after_drag[1] - before_drag[1]) < 1e-6 && Math.abs(after_drag[2] - before_drag[2]) < 1e-6,
          `dragging the x arrow moves the goal along x only (${(dx * 100).toFixed(1)} cm)`);
    const startAfter = (await page.evaluate(() => window.tangle.state())).handles[0].pose;
    check(startAfter.every((v, i) => Math.abs(v - before_drag[i]) < 1e-9), 'the start, at the same pose, stays where it was');
    await page.screenshot({ path: join(out, 'handle-dragged.png') });
  }

  // A colliding handle turns red (the ring lying inside the table top).
  await page.evaluate(() => {
    const table = window.tangle.worldPoint('table', 0, 0, 0);
    return window.tangle.setHandles([table[0], table[1], table[2], 1, 0, 0, 0], [0.40, -0.22, 1.2, 1, 0, 0, 0]);
  });
  const red = await page.evaluate(() => window.tangle.state());
  check(!red.handles[0].valid && /start collides with table/.test(red.status), `a start inside the table is shown as colliding ("${red.status.split('\n')[0]}")`);
  await page.screenshot({ path: join(out, 'handle-colliding.png') });

  // Plan with the start in the table: it fails, and the plan before is no longer shown.
  await page.click('#plan');
  await page.waitForFunction(() => /^planning: /.test(window.tangle.state().status), null, { timeout: 120000 });
  const failed = await page.evaluate(() => ({ ...window.tangle.state(), error: document.getElementById('status').classList.contains('error') }));
  check(failed.duration === 0 && !failed.playing && failed.object === null && failed.error,
        `a failed Plan clears the plan before ("${failed.status.split('\n')[0].slice(0, 90)}")`);

  // Out of the table again: the red message goes.
  await page.evaluate(() => window.tangle.setHandles([0.40, 0.22, 1.2, 1, 0, 0, 0], [0.40, -0.22, 1.2, 1, 0, 0, 0]));
  const cleared = await page.evaluate(() => ({ ...window.tangle.state(), error: document.getElementById('status').classList.contains('error') }));
  check(cleared.handles.every((h) => h.valid) && !/collides/.test(cleared.status) && !cleared.error, `the collision message clears once both are free ("${cleared.status}")`);

  // Save writes the grown roadmap atomically to the file the server was given.
  await page.click('#save');
  await page.waitForFunction(() => /^saved|saving the roadmap: /.test(window.tangle.state().status), null, { timeout: 30000 });
  const saved = JSON.parse(readFileSync(roadmapFile, 'utf8'));
  check(saved.vertices.length === grown.roadmap.vertices, `Save wrote ${saved.vertices.length} vertices to the roadmap file`);

  // The API and bad requests (with the page's token: these test what the handlers refuse).
  const session = await (await fetch(base + 'api/session')).json();
  const post = (path, body, type = 'application/json', token = session.token) =>
    fetch(base + path.replace(/^\//, ''), { method: 'POST', headers: { 'Content-Type': type, 'X-Tangle-Token': token }, body });
  const noToken = await post('/api/save', '{}', 'application/json', 'wrong');
  check(noToken.status === 403, `a POST without the page's token is refused (${noToken.status})`);
  const formSave = await post('/api/save', 'a=1', 'application/x-www-form-urlencoded');
  check(formSave.status === 415, `a form-encoded POST is refused (${formSave.status})`);
  const { request } = await import('node:http');
  const rebound = await new Promise((ok) => {
    const r = request(base + 'api/scene', { headers: { Host: 'evil.example:' + new URL(base).port } }, (res) => { res.resume(); ok(res.statusCode); });
    r.on('error', (e) => ok('error ' + e.message));
    r.end();
  });
  check(rebound === 403, `a request naming another Host (DNS rebinding) is refused (${rebound})`);

  // A page of another origin tries what a malicious site would: Grow three times, then Save,
  // as "simple" no-cors requests (text/plain, no custom header: no preflight). The roadmap file
  // must not change. The attacker's page is served from another port, so its origin differs.
  const roadmapBefore = readFileSync(roadmapFile, "utf8");
  const { createServer } = await import('node:http');
  const evil = createServer((req, res) => {
    res.writeHead(200, { 'Content-Type': 'text/html' });
    res.end(`<html><body><script>
      const target = ${JSON.stringify(base)};
      const pose = [0.5, 0.3, 1.3, 1, 0, 0, 0];
      const body = JSON.stringify({ start: pose, goal: [0.5, -0.3, 1.3, 1, 0, 0, 0], keep: true });
      (async () => {
        for (let i = 0; i < 3; ++i)
          await fetch(target + 'api/grow', { method: 'POST', mode: 'no-cors', headers: { 'Content-Type': 'text/plain' }, body }).catch(() => {});
        await fetch(target + 'api/save', { method: 'POST', mode: 'no-cors', headers: { 'Content-Type': 'text/plain' }, body: '{}' }).catch(() => {});
        await fetch(target + 'api/save', { method: 'POST', mode: 'no-cors', body: new URLSearchParams({ a: '1' }) }).catch(() => {});
        let read = 'unread';
        try { read = await (await fetch(target + 'api/session')).text(); } catch (e) { read = 'blocked'; }
        document.title = 'done:' + read;
      })();
    </script></body></html>`);
  });
  await new Promise((ok) => evil.listen(0, '127.0.0.1', ok));
  const attacker = await browser.newPage();
  await attacker.goto(`http://127.0.0.1:${evil.address().port}/`);
  await attacker.waitForFunction(() => document.title.startsWith('done:'), null, { timeout: 30000 });
  const stolen = await attacker.title();
  await attacker.close();
  evil.close();
  check(readFileSync(roadmapFile, "utf8") === roadmapBefore, 'a cross-origin page\'s Grow and Save leave the roadmap file unchanged');
  check(!stolen.includes(session.token), `a cross-origin page cannot read the session token (${stolen.slice(0, 40)})`);
  for (const [what, path, body] of [
    ['malformed JSON', '/api/check', '{"pose": [0.5, '],
    ['a wrong type', '/api/check', '{"pose": "here"}'],
    ['a short pose', '/api/check', '{"pose": [1, 2, 3]}'],
    ['a non-unit quaternion', '/api/check', '{"pose": [0.5, 0, 1, 2, 0, 0, 0]}'],
    ['a missing field', '/api/grow', '{"start": [0.5, 0.3, 1.3, 1, 0, 0, 0]}'],
    ['an unknown problem', '/api/plan', '{"problem": "nope"}'],
    ['a plan of another shape', '/api/playback', '{"format": "something else"}'],
  ]) {
    const r = await post(path, body);
    const j = await r.json().catch(() => ({}));
    check(r.status >= 400 && r.status < 500 && typeof j.error === 'string', `${what} -> ${r.status} "${j.error}"`);
  }
  const huge = await post('/api/check', 'x'.repeat(40 << 20)).catch((e) => ({ status: 'connection closed: ' + e.message }));
  check(huge.status === 413 || String(huge.status).startsWith('connection closed'), `a 40 MB body is refused (${huge.status})`);
  const traversal = await fetch(base + '..%2f..%2f..%2fetc%2fpasswd');
  const traversalText = await traversal.text();
  check(traversal.status >= 400 && !/root:/.test(traversalText), `a path out of the web folder is refused (${traversal.status})`);
  const still = await fetch(base + 'api/scene');
  check(still.status === 200, 'the server still serves after the bad requests');

  // Open plan: a TakeOut plan file opened while another problem is chosen plays, and the list
  // and the handles follow it.
  const planFile = join(work, 'takeout.plan.json');
  execFileSync(tangle, ['plan', 'takeout', '-o', planFile, '-q'], { stdio: 'inherit' });
  await page.selectOption('#problem', 'change_hole');
  await page.waitForTimeout(300);
  await page.setInputFiles('#open', planFile);
  await page.waitForFunction(() => { const s = window.tangle.state(); return s.duration > 0 || (/^opening /.test(s.status) && !s.status.endsWith('...')); }, null, { timeout: 60000 });
  const opened = await page.evaluate(() => ({ ...window.tangle.state(), problem: document.getElementById('problem').value }));
  const takeoutStart = JSON.parse(readFileSync(planFile, 'utf8')).segments[0].waypoints[0].object;
  const startPose = opened.handles[0].pose;
  check(opened.duration > 0 && opened.problem === 'takeout', `Open plan plays it and chooses its problem (${opened.problem})`);
  check(Math.hypot(startPose[0] - takeoutStart.position[0], startPose[1] - takeoutStart.position[1], startPose[2] - takeoutStart.position[2]) < 1e-3,
        'Open plan puts the start handle at the plan\'s start');

  // The offline report: one HTML file from `tangle plan --html`, played from file:// with no server.
  const html = join(work, 'takeout.html');
  execFileSync(tangle, ['plan', 'takeout', '-o', join(work, 'takeout.offline.json'), '--html', html, '-q'], { stdio: 'inherit' });
  const offline = await browser.newPage({ viewport: { width: 1200, height: 800 } });
  const offlineErrors = [];
  offline.on('console', (m) => { if (m.type() === 'error') offlineErrors.push(m.text()); });
  offline.on('pageerror', (e) => offlineErrors.push(String(e)));
  offline.on('request', (r) => { if (!r.url().startsWith('file:') && !r.url().startsWith('data:')) offlineErrors.push('fetched ' + r.url()); });
  await offline.goto('file://' + html);
  await offline.waitForFunction(() => window.tangle && window.tangle.ready, null, { timeout: 60000 });
  const o1 = await offline.evaluate(() => { window.tangle.setTime(0.3 * window.tangle.state().duration); return window.tangle.state(); });
  await offline.screenshot({ path: join(out, 'offline-report.png') });
  const o2 = await offline.evaluate(() => { window.tangle.setTime(0.9 * window.tangle.state().duration); return window.tangle.state(); });
  check(o1.duration > 0 && Math.hypot(o1.object[0] - o2.object[0], o1.object[1] - o2.object[1], o1.object[2] - o2.object[2]) > 0.01,
        `the offline report plays TakeOut (${o1.duration.toFixed(1)} s of motion) and the ring moves`);
  check(o1.roadmap && o1.roadmap.vertices > 0, 'the offline report draws the roadmap');
  check(await offline.isHidden('#grow') && await offline.isHidden('#problem'), 'the offline report hides the editor (it has no server)');
  check(offlineErrors.length === 0, `the offline report loads nothing from a server and logs no errors${offlineErrors.length ? ': ' + offlineErrors.join(' | ') : ''}`);

  check(consoleErrors.length === 0, `no console errors${consoleErrors.length ? ': ' + consoleErrors.join(' | ') : ''}`);

  // A scene whose roadmap file does not exist yet: served with an empty roadmap, which Save writes.
  mkdirSync(join(work, 'fresh'));
  const freshFile = join(work, 'fresh', 'roadmap.json');
  const fresh = await startServer(freshFile);
  try {
    const empty = await (await fetch(fresh.address + 'api/roadmap')).json();
    const freshToken = (await (await fetch(fresh.address + 'api/session')).json()).token;
    const freshSave = await fetch(fresh.address + 'api/save', { method: 'POST', headers: { 'Content-Type': 'application/json', 'X-Tangle-Token': freshToken }, body: '{}' });
    check(empty.vertices.length === 0 && /does not exist yet/.test(fresh.printed()), `without a roadmap file the server starts with an empty roadmap ("${fresh.printed().split('\n')[0]}")`);
    check(freshSave.status === 200 && JSON.parse(readFileSync(freshFile, 'utf8')).vertices.length === 0, `Save then writes it (${freshSave.status})`);
  } finally {
    fresh.child.kill('SIGKILL');
  }

  // The server stopped: the page says so in words.
  server.kill('SIGKILL');
  await new Promise((ok) => setTimeout(ok, 300));
  await page.click('#save');
  await page.waitForFunction(() => /^saving the roadmap: /.test(window.tangle.state().status), null, { timeout: 30000 });
  const gone = await page.evaluate(() => window.tangle.state().status);
  check(/does not answer/.test(gone), `a stopped server is reported as such ("${gone}")`);
} catch (e) {
  check(false, 'the browser test ran to the end: ' + (e.stack || e));
} finally {
  await browser.close();
  server.kill('SIGTERM');
}
writeFileSync(join(out, 'result.txt'), failures ? `${failures} failures\n` : 'passed\n');
console.log(failures ? `${failures} checks failed; screenshots in ${out}` : `all checks passed; screenshots in ${out}`);
process.exit(failures ? 1 : 0);
