// Browser test of the HTML viewer: writes pages with `multinav run --view`, opens them in headless
// Chromium (the system's, driven by playwright-core) and checks from screenshots and the DOM that
// robots are drawn where the report says, that selecting a robot shows its decisions, that clicking
// a contact jumps there, that robots of a mixed fleet are drawn at their own sizes, that stuck
// robots are listed and marked, that no console error is logged and that the page makes no request.
//
//   node browser_test.mjs MULTINAV_BINARY WORK_DIR [--screenshot FILE.png]
//   node browser_test.mjs --measure PAGE.html [--seconds S] [--at T] [--no-trails]
//     (frame rate while playing at 4x from time T)
//
// Exits 77 (ctest: skipped) with a message when Chromium or node_modules are missing.
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import zlib from 'node:zlib';

const SKIP = 77;
const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
const VIEWPORT = { width: 1280, height: 760 };
// A built-in scene with more than 7 robots.
const MANY_ROBOTS_SCENE = 'paper-3';

function skip(why) {
  console.log(`SKIP: ${why}`);
  process.exit(SKIP);
}

function loadPlaywright() {
  if (!fs.existsSync(CHROMIUM)) skip(`no Chromium at ${CHROMIUM} (apt-get install chromium)`);
  const require = createRequire(import.meta.url);
  try {
    return require('playwright-core');
  } catch {
    return skip('playwright-core is not installed (run `npm ci` in render/viewer)');
  }
}

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures += 1;
}

// --- A minimal PNG decoder (8-bit RGB/RGBA, not interlaced: what Chromium's screenshots are). ---
function decodePng(buffer) {
  let offset = 8;
  let width = 0;
  let height = 0;
  let channels = 0;
  const idat = [];
  while (offset < buffer.length) {
    const length = buffer.readUInt32BE(offset);
    const type = buffer.toString('ascii', offset + 4, offset + 8);
    const body = buffer.subarray(offset + 8, offset + 8 + length);
    if (type === 'IHDR') {
      width = body.readUInt32BE(0);
      height = body.readUInt32BE(4);
      const colourType = body[9];
      if (body[8] !== 8 || body[12] !== 0 || (colourType !== 2 && colourType !== 6)) {
        throw new Error('unsupported PNG layout');
      }
      channels = colourType === 6 ? 4 : 3;
    } else if (type === 'IDAT') {
      idat.push(body);
    }
    offset += 12 + length;
  }
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const pixels = Buffer.alloc(stride * height);
  for (let y = 0; y < height; y += 1) {
    const filter = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; x += 1) {
      const a = x >= channels ? pixels[y * stride + x - channels] : 0;
      const b = y > 0 ? pixels[(y - 1) * stride + x] : 0;
      const c = x >= channels && y > 0 ? pixels[(y - 1) * stride + x - channels] : 0;
      let predictor = 0;
      if (filter === 1) predictor = a;
      else if (filter === 2) predictor = b;
      else if (filter === 3) predictor = (a + b) >> 1;
      else if (filter === 4) {
        const p = a + b - c;
        const pa = Math.abs(p - a);
        const pb = Math.abs(p - b);
        const pc = Math.abs(p - c);
        predictor = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      pixels[y * stride + x] = (line[x] + predictor) & 255;
    }
  }
  return {
    width,
    height,
    at(x, y) {
      const i = Math.round(y) * stride + Math.round(x) * channels;
      return [pixels[i], pixels[i + 1], pixels[i + 2]];
    },
  };
}

const near = (a, b, tolerance) => a.every((v, i) => Math.abs(v - b[i]) <= tolerance);

/** The robots' colours a page carries (#viewer-tables; viewer_test checks them against the path
 * plot's), as [r, g, b]. */
function pageTables(file) {
  const html = fs.readFileSync(file, 'utf8');
  const match = html.match(/<script type="application\/json" id="viewer-tables">(.*?)<\/script>/s);
  if (!match) throw new Error(`${file} has no #viewer-tables block`);
  return JSON.parse(match[1]);
}
const pagePalette = (file) =>
  pageTables(file).palette.map((hex) => [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16)));

// --- The report, read here independently of the page. ---
function positionAt(robot, t) {
  const p = robot.path;
  if (t <= p[0][0]) return p[0];
  if (t >= p[p.length - 1][0]) return p[p.length - 1];
  let k = 0;
  while (p[k + 1][0] <= t) k += 1;
  const f = (t - p[k][0]) / (p[k + 1][0] - p[k][0]);
  let dh = (p[k + 1][3] - p[k][3]) % 360;
  if (dh > 180) dh -= 360; else if (dh < -180) dh += 360;
  return [t, p[k][1] + f * (p[k + 1][1] - p[k][1]), p[k][2] + f * (p[k + 1][2] - p[k][2]), p[k][3] + f * dh];
}

/** A time (a path sample time) in the middle of the run at which all robots are far apart. */
function spreadOutTime(report) {
  let best = { t: 0, gap: -1 };
  for (const [t] of report.robots[0].path) {
    if (t < 0.2 * report.end_time_s || t > 0.8 * report.end_time_s) continue;
    const at = report.robots.map((r) => positionAt(r, t));
    let gap = Infinity;
    for (let i = 0; i < at.length; i += 1) {
      for (let j = i + 1; j < at.length; j += 1) {
        gap = Math.min(gap, Math.hypot(at[i][1] - at[j][1], at[i][2] - at[j][2]));
      }
    }
    if (gap > best.gap) best = { t, gap };
  }
  return best.t;
}

function runMultinav(binary, args) {
  const result = spawnSync(binary, args, { encoding: 'utf8' });
  if (result.status !== 0 && result.status !== 1) {
    throw new Error(`multinav ${args.join(' ')} failed (${result.status}): ${result.stderr}`);
  }
}

/** Writes `scene` as NAME.json (its name) in `dir` and runs it with a report and a page: the
 * report, read back, and the page's file. */
function runWrittenScene(dir, binary, scene) {
  const [sceneFile, reportFile, pageFile] = ['.json', '-report.json', '.html']
    .map((end) => path.join(dir, scene.name + end));
  fs.writeFileSync(sceneFile, JSON.stringify(scene));
  runMultinav(binary, ['run', sceneFile, '--report', reportFile, '--view', pageFile, '--no-timings', '--quiet']);
  return { report: JSON.parse(fs.readFileSync(reportFile, 'utf8')), pageFile };
}

// --- The browser. ---
async function openBrowser() {
  const { chromium } = loadPlaywright();
  return chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
}

/** A page that records console errors, page errors and every request other than the page. */
async function newPage(browser, problems) {
  const page = await browser.newPage({ viewport: VIEWPORT, deviceScaleFactor: 1 });
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console error: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('request', (r) => {
    const url = r.url();
    if (!url.startsWith('file:')) problems.push(`network request: ${url}`);
  });
  return page;
}

async function open(page, file, hash) {
  // Through a blank page, so a new hash is a fresh load (not a same-document navigation).
  await page.goto('about:blank');
  await page.goto(`${pathToFileURL(file).href}${hash}`);
  await page.waitForFunction(() => window.multinavViewer !== undefined);
  // Two animation frames: the first draw and the panel are done.
  await page.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
}

/** Where the page draws arena point (x, y), in canvas pixels, and its pixels per metre. */
const screenOf = (page, x, y) => page.evaluate(([a, b]) => window.multinavViewer.toScreen(a, b), [x, y]);
const scaleOf = (page) => page.evaluate(() => {
  const v = window.multinavViewer;
  return v.toScreen(1, 0)[0] - v.toScreen(0, 0)[0];
});

async function canvasShot(page) {
  const box = await page.locator('#arena').boundingBox();
  return { image: decodePng(await page.screenshot()), box };
}

async function robotsDrawnAt(page, report, palette, t, label) {
  const { image, box } = await canvasShot(page);
  const scale = await scaleOf(page);
  const radiusPx = report.params.radius_m * scale;
  let right = 0;
  for (const [index, robot] of report.robots.entries()) {
    const [, x, y, heading] = positionAt(robot, t);
    const [px, py] = await screenOf(page, x, y);
    // Half a radius behind the heading: inside the disk, clear of the white heading line.
    const h = (heading * Math.PI) / 180;
    const colour = image.at(box.x + px - 0.5 * radiusPx * Math.cos(h), box.y + py + 0.5 * radiusPx * Math.sin(h));
    const expected = palette[index % palette.length];
    if (near(colour, expected, 4)) right += 1;
    else {console.log(`     robot ${robot.id} at (${px.toFixed(1)}, ${py.toFixed(1)}) px: got rgb(${colour}), `
      + `expected rgb(${expected})`);}
  }
  check(right === report.robots.length, `${label}: ${right}/${report.robots.length} robots drawn in their colour `
    + `where the report puts them at t = ${t} s`);
}

async function testPositionsAndSelection(browser, dir, binary, problems, screenshot) {
  const reportFile = path.join(dir, 'crossing.json');
  const pageFile = path.join(dir, 'crossing.html');
  runMultinav(binary, ['run', 'crossing', '--report', reportFile, '--view', pageFile, '--no-timings', '--quiet']);
  const report = JSON.parse(fs.readFileSync(reportFile, 'utf8'));
  const page = await newPage(browser, problems);
  const palette = pagePalette(pageFile);
  const t = spreadOutTime(report);
  await open(page, pageFile, `#t=${t}`);
  check(Math.abs(Number(await page.locator('#clock').getAttribute('data-t')) - t) < 1e-9, `#t=${t} opens at that time`);
  await robotsDrawnAt(page, report, palette, t, 'crossing');
  const { roles, role_meanings: meanings } = pageTables(pageFile);
  const legend = await page.locator('#legend').textContent();
  check(['zero', 'partial'].every((name) => legend.includes(`${name}: ${meanings[roles.indexOf(name)]}`)),
    `the legend explains the roles from the page's tables (${legend.trim().replace(/\s+/g, ' ')})`);

  // The same pixels at the start: robots have moved, so most must now show something else.
  await open(page, pageFile, '#t=0');
  const { image, box } = await canvasShot(page);
  let stillThere = 0;
  for (const [index, robot] of report.robots.entries()) {
    const [, x, y] = positionAt(robot, t);
    const [px, py] = await screenOf(page, x, y);
    if (near(image.at(box.x + px, box.y + py), palette[index % palette.length], 4)) stillThere += 1;
  }
  check(stillThere < report.robots.length / 2, `at t = 0 the robots are elsewhere (${stillThere} still there)`);

  // Select the robot with the most decisions by clicking its disk.
  const counts = new Map(report.robots.map((r) => [r.id, 0]));
  for (const d of report.decisions) counts.set(d.robot, counts.get(d.robot) + 1);
  const target = report.robots.reduce((a, b) => (counts.get(b.id) > counts.get(a.id) ? b : a));
  await open(page, pageFile, `#t=${t}`);
  const [, tx, ty] = positionAt(target, t);
  const [cx, cy] = await screenOf(page, tx, ty);
  const canvasBox = await page.locator('#arena').boundingBox();
  await page.mouse.click(canvasBox.x + cx, canvasBox.y + cy);
  await page.waitForTimeout(50);
  check((await page.locator('#robot-panel h2').first().textContent()).includes(`Robot ${target.id}`),
    `clicking robot ${target.id} selects it`);
  const own = report.decisions.filter((d) => d.robot === target.id);
  const rows = await page.locator('#decision-table tbody tr').evaluateAll((trs) =>
    trs.map((tr) => [...tr.cells].map((c) => c.textContent)));
  check(rows.length === own.length && own.length > 0,
    `its decision table has ${rows.length} rows (report: ${own.length})`);
  const roleNames = rows.map((r) => r[7]).join();
  check(roleNames === own.map((d) => d.role).join(), 'the table\'s roles are the report\'s, in order');
  const firstCritical = own.find((d) => d.critical !== null);
  if (firstCritical) {
    const row = rows[own.indexOf(firstCritical)];
    check(row[0] === String(firstCritical.interval) && row[2] === String(firstCritical.critical)
      && row[3] === firstCritical.distance_m.toFixed(2),
    `a decision row reads interval ${row[0]}, critical ${row[2]}, distance ${row[3]} m`);
  }
  const travel = await page.locator('#robot-panel .facts').textContent();
  check(travel.includes(target.travel_time_s.toFixed(2)) && travel.includes(target.straight_line_time_s.toFixed(2)),
    'the panel gives its travel time and straight-line time');
  await page.waitForTimeout(300); // the hash follows the selection after a short pause
  check(page.url().includes(`robot=${target.id}`), `the URL hash names the selection (${new URL(page.url()).hash})`);

  // #robot= opens with that robot selected.
  await open(page, pageFile, `#t=${t}&robot=${report.robots[0].id}`);
  check((await page.locator('#robot-panel h2').first().textContent()).includes(`Robot ${report.robots[0].id}`),
    `#robot=${report.robots[0].id} opens with it selected`);

  // Editing the hash of an open page moves it too.
  await page.evaluate(() => { window.location.hash = '#t=5'; });
  await page.waitForTimeout(100);
  check(Number(await page.locator('#clock').getAttribute('data-t')) === 5, 'changing the hash to #t=5 moves to 5 s');

  // Keyboard: End goes to the end, Home back, right arrow one interval on.
  await page.locator('#arena').focus();
  await page.keyboard.press('End');
  const atEnd = Number(await page.locator('#clock').getAttribute('data-t'));
  await page.keyboard.press('Home');
  await page.keyboard.press('ArrowRight');
  const afterStep = Number(await page.locator('#clock').getAttribute('data-t'));
  check(Math.abs(atEnd - report.end_time_s) < 1e-9 && Math.abs(afterStep - report.params.dt_s) < 1e-9,
    `End goes to ${atEnd} s, Home then right arrow to ${afterStep} s`);

  // Space plays, at the chosen speed, and space pauses.
  await page.locator('#speed').selectOption('8');
  await page.locator('#arena').focus();
  await page.keyboard.press('Space');
  await page.waitForTimeout(600);
  await page.keyboard.press('Space');
  const played = Number(await page.locator('#clock').getAttribute('data-t')) - afterStep;
  check(played > 1 && played < 20, `space plays at 8x and pauses: ${played.toFixed(2)} s of run in about 0.6 s`);
  check(await page.locator('#speed option').evaluateAll((o) => o.map((x) => x.value).join()) ===
    '0.25,0.5,1,2,4,8,16,32,64', 'speeds 0.25x to 64x');

  if (screenshot) {
    // For the README: the moment the chosen robot yields, selected.
    const yielded = own.find((d) => d.role === 'partial') || own[0];
    await open(page, pageFile, `#t=${(yielded.interval + 0.5) * report.params.dt_s}&robot=${target.id}`);
    await page.screenshot({ path: screenshot });
    console.log(`wrote ${screenshot}`);
  }
  await page.close();
}

/** A scene with more robots than the old 7-colour page had: robots 8 on get the plot's 8th colour
 * on, not the first colour again. */
async function testPaletteBeyondSeven(browser, dir, binary, problems) {
  const reportFile = path.join(dir, 'many.json');
  const pageFile = path.join(dir, 'many.html');
  runMultinav(binary, ['run', MANY_ROBOTS_SCENE, '--report', reportFile, '--view', pageFile, '--no-timings',
    '--quiet']);
  const report = JSON.parse(fs.readFileSync(reportFile, 'utf8'));
  const palette = pagePalette(pageFile);
  check(report.robots.length > 7 && palette.length > 7,
    `${MANY_ROBOTS_SCENE}: ${report.robots.length} robots, a palette of ${palette.length} colours`);
  const page = await newPage(browser, problems);
  const t = spreadOutTime(report);
  await open(page, pageFile, `#t=${t}`);
  const drawnWith = await page.evaluate(() => window.multinavViewer.palette);
  check(JSON.stringify(drawnWith.map((hex) => [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16))))
    === JSON.stringify(palette), 'the page draws with the palette it carries');
  await robotsDrawnAt(page, report, palette, t, MANY_ROBOTS_SCENE);
  await page.close();
}

async function testContacts(browser, dir, binary, problems) {
  const reportFile = path.join(dir, 'head-on.json');
  const pageFile = path.join(dir, 'head-on.html');
  runMultinav(binary, ['run', 'head-on', '--planner', 'straight', '--strategy', '1', '--report', reportFile,
    '--view', pageFile, '--no-timings', '--quiet']);
  const report = JSON.parse(fs.readFileSync(reportFile, 'utf8'));
  const contact = report.contacts.find((c) => c.b !== 'wall');
  check(contact !== undefined, 'the head-on run without avoidance has a robot-robot contact');
  if (!contact) return;
  const page = await newPage(browser, problems);
  await open(page, pageFile, '#t=0');
  const items = page.locator('#events button', { hasText: 'contact at' });
  const listed = await items.count();
  check(listed === report.contacts.length, `${listed} contacts listed (report: ${report.contacts.length})`);
  await items.nth(report.contacts.indexOf(contact)).click();
  await page.waitForTimeout(50);
  const t = Number(await page.locator('#clock').getAttribute('data-t'));
  check(Math.abs(t - contact.t) < 1e-3, `clicking the contact jumps to t = ${t} s (report: ${contact.t} s)`);
  const highlight = await page.evaluate(() => window.multinavViewer.state.highlight);
  check(highlight && highlight.a === contact.a && highlight.b === contact.b,
    `the pair ${contact.a} - ${contact.b} is highlighted`);
  check((await page.locator('#robot-panel h2').first().textContent()).includes(`Robot ${contact.a}`),
    `robot ${contact.a} is selected`);
  // The red highlight ring, on the side of robot a away from robot b.
  const robotA = report.robots.find((r) => r.id === contact.a);
  const robotB = report.robots.find((r) => r.id === contact.b);
  const [, ax, ay] = positionAt(robotA, contact.t);
  const [, bx, by] = positionAt(robotB, contact.t);
  const [pax, pay] = await screenOf(page, ax, ay);
  const [pbx, pby] = await screenOf(page, bx, by);
  const scale = await scaleOf(page);
  const ringPx = Math.max(3, report.params.radius_m * scale) + 11;
  const len = Math.hypot(pax - pbx, pay - pby) || 1;
  const { image, box } = await canvasShot(page);
  const ring = image.at(box.x + pax + ((pax - pbx) / len) * ringPx, box.y + pay + ((pay - pby) / len) * ringPx);
  check(ring[0] > 150 && ring[1] < 90 && ring[2] < 90, `a red ring marks robot ${contact.a} (rgb(${ring}))`);
  await page.close();
}

/** Two robots swapping the ends of a corridor too narrow to pass (issue 25): the run ends with
 * both stuck, each behind the other. The list names them; a click goes to the robot's last
 * progress and selects it; from then on it wears a purple ring, and so does the robot it is
 * behind. */
async function testStuck(browser, dir, binary, problems) {
  const { report, pageFile } = runWrittenScene(dir, binary, {
    name: 'corridor-swap',
    arena: [12, 2],
    params: { time_limit_s: 120 },
    robots: [{ id: 1, start: [1, 1], goal: [11, 1] }, { id: 2, start: [11, 1], goal: [1, 1], heading_deg: 180 }],
  });
  check(Array.isArray(report.stuck) && report.stuck.length === 2, 'the corridor swap ends with two robots stuck');
  if (!Array.isArray(report.stuck) || report.stuck.length === 0) return;
  const page = await newPage(browser, problems);
  await open(page, pageFile, '#t=0');
  check((await page.locator('#summary').textContent()).includes(`NOT all reached (${report.stuck.length} stuck)`),
    'the summary counts the stuck robots');
  const items = page.locator('#stuck button');
  check(await items.count() === report.stuck.length, `${await items.count()} stuck robots listed`);
  const stuck = report.stuck[0];
  const text = await items.first().textContent();
  check(text.includes(`robot ${stuck.id}: since ${stuck.since_s.toFixed(1)} s, behind ${stuck.behind.join(', ')}`),
    `the list says robot ${stuck.id} is stuck since ${stuck.since_s} s behind ${stuck.behind} ("${text}")`);
  const ringColourAt = async (id, t, awayFrom) => {
    const [, x, y] = positionAt(report.robots.find((r) => r.id === id), t);
    const [, ox, oy] = positionAt(report.robots.find((r) => r.id === awayFrom), t);
    const [px, py] = await screenOf(page, x, y);
    const [qx, qy] = await screenOf(page, ox, oy);
    const ringPx = Math.max(3, report.params.radius_m * (await scaleOf(page))) + 13;
    const len = Math.hypot(px - qx, py - qy) || 1;
    const { image, box } = await canvasShot(page);
    return image.at(box.x + px + ((px - qx) / len) * ringPx, box.y + py + ((py - qy) / len) * ringPx);
  };
  const purple = (c) => c[0] > 120 && c[1] < 90 && c[2] > 170;
  const before = await ringColourAt(stuck.id, 0, stuck.behind[0]);
  check(!purple(before), `no purple ring at t = 0 (rgb(${before}))`);
  await items.first().click();
  await page.waitForTimeout(50);
  const t = Number(await page.locator('#clock').getAttribute('data-t'));
  check(Math.abs(t - stuck.since_s) < 1e-3, `clicking it goes to its last progress, t = ${t} s`);
  check((await page.locator('#robot-panel h2').first().textContent()).includes(`Robot ${stuck.id}`),
    `robot ${stuck.id} is selected`);
  check((await page.locator('#robot-panel .facts').textContent()).includes('stuck at the end'),
    'its panel says it is stuck');
  // After both robots' last progress, both rings show.
  await page.evaluate((at) => window.multinavViewer.seek(at), report.end_time_s);
  await page.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
  for (const s of report.stuck) {
    const ring = await ringColourAt(s.id, report.end_time_s, s.behind[0]);
    check(purple(ring), `a purple ring marks stuck robot ${s.id} at the end (rgb(${ring}))`);
  }
  await page.close();

  // A complete run lists none.
  const complete = path.join(dir, 'crossing.html');
  const page2 = await newPage(browser, problems);
  await open(page2, complete, '#t=0');
  check((await page2.locator('#stuck li').textContent()) === 'none', 'a complete run lists no stuck robot');
  await page2.close();
}

/** A robot's own model in a report (docs/report-format.md): its keys over the report's params. */
const MODEL_FIELDS = ['radius_m', 'v_max', 'a_min', 'a_max', 'b_max'];
const modelOf = (report, robot) => Object.fromEntries(MODEL_FIELDS.map((k) => [k, robot[k] ?? report.params[k]]));

/** The last pixel from (x, y) along the unit vector (ux, uy) that keeps `colour`: a disk's drawn
 * radius (the white heading line's end may cover the first pixels). */
function colourExtent(image, x, y, ux, uy, colour, limit) {
  const inside = (k) => near(image.at(x + ux * k, y + uy * k), colour, 40);
  let k = 0;
  while (k < 3 && !inside(k + 1)) k += 1;
  while (k < limit && inside(k + 1)) k += 1;
  return k;
}

/** A mixed fleet (a scene written here, two radii): each robot is drawn at its own radius, and
 * its panel shows its own radius and limits. */
async function testMixedFleetSizes(browser, dir, binary, problems) {
  const { report, pageFile } = runWrittenScene(dir, binary, {
    name: 'mixed',
    arena: [19.95, 19.95],
    robots: [
      { id: 1, start: [3, 4], goal: [16, 4] },
      { id: 2, start: [3, 14], goal: [16, 14], radius_m: 1.2, v_max: 0.2, a_max: 0.03 },
    ],
  });
  const models = report.robots.map((r) => modelOf(report, r));
  check(models[1].radius_m > 2 * models[0].radius_m,
    `the report gives robot 2 its own radius (${models[1].radius_m} m; fleet ${models[0].radius_m} m)`);
  const palette = pagePalette(pageFile);
  const page = await newPage(browser, problems);
  const t = spreadOutTime(report);
  await open(page, pageFile, `#t=${t}`);
  const { image, box } = await canvasShot(page);
  const scale = await scaleOf(page);
  const extents = [];
  for (const [index, robot] of report.robots.entries()) {
    const [, x, y, heading] = positionAt(robot, t);
    const [px, py] = await screenOf(page, x, y);
    // Backwards from the centre (the white heading line points ahead), on screen (y down).
    const h = (heading * Math.PI) / 180;
    const drawn = colourExtent(image, box.x + px, box.y + py, -Math.cos(h), Math.sin(h),
      palette[index % palette.length], 4 * models[1].radius_m * scale);
    extents.push(drawn);
    const expected = models[index].radius_m * scale;
    check(Math.abs(drawn - expected) <= 1.5, `robot ${robot.id} drawn ${drawn} px from its centre to its edge `
      + `(its radius ${models[index].radius_m} m: ${expected.toFixed(1)} px)`);
  }
  const expectedGap = (models[1].radius_m - models[0].radius_m) * scale;
  check(Math.abs(extents[1] - extents[0] - expectedGap) <= 1.5,
    `the two disks differ by ${extents[1] - extents[0]} px (radii: ${expectedGap.toFixed(1)} px)`);

  // The panel of robot 2 gives its own radius and limits beside the fleet's.
  await page.evaluate(() => window.multinavViewer.select(2));
  await page.waitForTimeout(50);
  const rows = Object.fromEntries(await page.locator('#robot-panel .facts tr[data-field]').evaluateAll((trs) =>
    trs.map((tr) => [tr.dataset.field, tr.cells[1].textContent])));
  for (const [name, value] of Object.entries(models[1])) {
    const own = value !== models[0][name];
    check(rows[name] !== undefined && rows[name].startsWith(`${value} `) && rows[name].includes('its own') === own,
      `robot 2's panel: ${name} ${rows[name]}`);
  }
  await page.close();
}

async function measure(file, seconds, trails, at) {
  const browser = await openBrowser();
  const problems = [];
  const page = await newPage(browser, problems);
  const opening = Date.now();
  await open(page, file, `#t=${at}`);
  const openSeconds = (Date.now() - opening) / 1000;
  const result = await page.evaluate(async ([duration, withTrails]) => {
    const viewer = window.multinavViewer;
    viewer.state.speed = 4;
    viewer.state.trails = withTrails;
    const before = { draws: viewer.stats.draws, ms: viewer.stats.drawMs };
    let frames = 0;
    const count = () => { frames += 1; requestAnimationFrame(count); };
    viewer.play();
    requestAnimationFrame(count);
    const start = performance.now();
    await new Promise((done) => setTimeout(done, duration * 1000));
    const elapsed = (performance.now() - start) / 1000;
    viewer.pause();
    const draws = viewer.stats.draws - before.draws;
    return { fps: frames / elapsed, draws, meanDrawMs: (viewer.stats.drawMs - before.ms) / Math.max(1, draws) };
  }, [seconds, trails]);
  const robots = await page.evaluate(() => window.multinavViewer.robotCount);
  const bytes = fs.statSync(file).size;
  console.log(`${path.basename(file)}: ${robots} robots, ${bytes} bytes, open in ${openSeconds.toFixed(1)} s, `
    + `from t = ${at} s: `
    + `${result.fps.toFixed(1)} frames/s `
    + `(requestAnimationFrame) while playing${trails ? '' : ' without trails'}, ${result.draws} draws, `
    + `${result.meanDrawMs.toFixed(1)} ms per draw`);
  for (const p of problems) console.log(`FAIL ${p}`);
  await browser.close();
  return problems.length === 0 ? 0 : 1;
}

async function main() {
  const argv = process.argv.slice(2);
  if (argv[0] === '--measure') {
    const seconds = argv.includes('--seconds') ? Number(argv[argv.indexOf('--seconds') + 1]) : 5;
    const trails = !argv.includes('--no-trails');
    const at = argv.includes('--at') ? Number(argv[argv.indexOf('--at') + 1]) : 0;
    process.exit(await measure(path.resolve(argv[1]), seconds, trails, at));
  }
  const [binary, dir] = argv;
  if (!binary || !dir) {
    console.error('usage: node browser_test.mjs MULTINAV_BINARY WORK_DIR [--screenshot FILE.png]');
    process.exit(2);
  }
  const screenshot = argv.includes('--screenshot') ? path.resolve(argv[argv.indexOf('--screenshot') + 1]) : '';
  fs.mkdirSync(dir, { recursive: true });
  const browser = await openBrowser();
  const problems = [];
  try {
    await testPositionsAndSelection(browser, dir, binary, problems, screenshot);
    await testPaletteBeyondSeven(browser, dir, binary, problems);
    await testContacts(browser, dir, binary, problems);
    await testMixedFleetSizes(browser, dir, binary, problems);
    await testStuck(browser, dir, binary, problems);
  } finally {
    await browser.close();
  }
  for (const p of problems) console.log(`     ${p}`);
  check(problems.length === 0, 'no console error, page error or network request');
  console.log(failures === 0 ? 'all checks passed' : `${failures} check(s) failed`);
  process.exit(failures === 0 ? 0 : 1);
}

main().catch((e) => {
  console.error(e);
  process.exit(1);
});
