// The viewer, checked as a user would use it: a real `huddle serve` (match at 2x speed, fixed
// coach tokens) and the page in headless Chromium. The steps share one server and one page and
// run in order, like one coach's session: watch, call a timeout, upload a broken playbook, force
// a play and resume, survive a server restart, replay the first server's recorded match, then
// open an experiment's results file. What the page shows (its text, the field's and the
// timeline's pixels) is compared with the WebSocket frames it received, in the replay with the
// log's records, and in the results view with the file `huddle experiment` wrote. Script errors,
// console.error messages, failed requests and HTTP errors the steps did not cause fail the run.
// Screenshots go to <artefacts>/screenshots (support.mjs).
//
// Run: node --test (from web/tests), or ctest -R WebViewer from the build tree.

import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { after, before, test } from 'node:test';
import { isDeepStrictEqual as isDeepEqual } from 'node:util';

import { Stats } from '../tables.js';
import {
  ARTIFACTS, HuddleServer, TOKENS, launchBrowser, makeResults, prepareArtifacts, screenshotPath,
} from './support.mjs';
import { assertFieldDrawn, comparable, expectedText, readPage, shows } from './shown.mjs';

const STEP_TIMEOUT = 90000;
let server;
let context;
let page;
let match; // /api/match: the field's figures
let resultsFile; // makeResults(): the path of a results.json, once the experiment has run
// What the page's WebSockets received, in order: the state frames, and every record (state
// frames and the events messages' event records) as the page's statistics take them.
const received = { states: [], records: [] };
// Script errors, console.error messages, failed requests and HTTP errors: each fails the run,
// but the page's failed reconnection attempts while the server is down on purpose.
const problems = [];
let serverDown = false;

function watchPage(p) {
  p.on('websocket', (ws) => ws.on('framereceived', ({ payload }) => {
    const msg = JSON.parse(payload);
    if (msg.type === 'state') {
      received.states.push(msg);
      received.records.push(msg);
    } else if (msg.type === 'events') {
      received.records.push(...msg.events);
    }
  }));
  p.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  p.on('console', (m) => {
    if (m.type() !== 'error') return;
    if (serverDown && /WebSocket connection to .* failed/.test(m.text())) return;
    problems.push(`console.error: ${m.text()}`);
  });
  p.on('requestfailed', (r) => {
    if (serverDown && r.url().endsWith('/ws')) return;
    problems.push(`request failed: ${r.method()} ${r.url()}: ${r.failure()?.errorText}`);
  });
  p.on('response', (r) => {
    if (r.status() >= 400) problems.push(`HTTP ${r.status()} for ${r.request().method()} ${r.url()}`);
  });
}

before(async () => {
  prepareArtifacts();
  resultsFile = makeResults(); // runs beside the match; awaited where it is opened
  resultsFile.catch(() => {}); // its failure is reported there, not as an unhandled rejection
  server = new HuddleServer();
  await server.start();
  match = await (await fetch(`${server.url}api/match`)).json();
  context = await launchBrowser();
  page = await context.newPage();
  watchPage(page);
  page.setDefaultTimeout(30000);
  await page.goto(server.url);
});

after(async () => {
  if (context) await context.close();
  if (server) await server.stop();
});

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/** Reads `read()` again until `holds` its result, for a generous minute; the last result. */
async function until(read, holds) {
  let result;
  for (const deadline = Date.now() + 60000; Date.now() < deadline; await sleep(200)) {
    result = await read();
    if (holds(result)) break;
  }
  return result;
}

// The page draws at most once per screen refresh and the test hears of a frame a little after
// the page does: the frame shown is among the newest received when the page was read (2 s of
// frames at the default rate, generous for a loaded machine; a page stuck on an older frame
// fails).
const RECENT_FRAMES = 40;

/**
 * What the page shows now and the state frame it shows, one of the newest it received (from
 * `since` on, an index into received.states): the scoreboard, the teams panel and the robots
 * table must read exactly as that frame says. Retries while the page catches up; fails, with
 * the difference from the newest frame, when it does not within a generous minute.
 */
async function shownFrame(since = 0) {
  const deadline = Date.now() + 60000;
  let seen;
  while (Date.now() < deadline) {
    const count = received.states.length;
    seen = await readPage(page, match.field, match.robot_radius);
    for (let polls = 0; polls < 20 && received.states.length <= count + RECENT_FRAMES; polls++) {
      const frame = received.states.slice(Math.max(since, count - RECENT_FRAMES)).findLast((f) => shows(seen, f));
      if (frame) return { seen, frame };
      await sleep(50);
    }
  }
  assert.ok(received.states.length > since, 'state frames received');
  assert.deepEqual(comparable(seen), expectedText(received.states.at(-1)), 'the page shows the newest frame');
  throw new Error(`the page shows the newest frame only now, not within a minute of its arrival`);
}

/** The text of the home team's "play" in the teams panel. */
const homePlay = () => page.getAttribute('.team-card[data-team="0"] .team-play', 'data-play');

/**
 * Clicks robot `number` of `team` where the field shows it (its row in the robots table gives
 * its position) until the selected-robot panel names it: a robot may move between the reading
 * and the click.
 */
async function selectRobot(team, number) {
  const name = `${team === 0 ? 'home' : 'away'} #${number}`;
  const field = await page.evaluate(async () => (await (await fetch('/api/match')).json()).field);
  const margin = field.margin; // around the lines: the canvas shows it beyond the field
  // Generous: a loaded machine may let the robot move away from several clicks.
  for (const deadline = Date.now() + 60000; Date.now() < deadline;) {
    await page.locator('#field').scrollIntoViewIfNeeded(); // a slider below may have scrolled it away
    const box = await page.locator('#field').boundingBox();
    const [x, y] = await page.evaluate(([t, n]) => {
      const row = document.querySelector(`#robots-table tbody tr[data-team="${t}"][data-number="${n}"]`);
      return [Number(row.children[5].textContent), Number(row.children[6].textContent)];
    }, [team, number]);
    await page.mouse.click(box.x + ((x + field.length / 2 + margin) / (field.length + 2 * margin)) * box.width,
      box.y + ((field.width / 2 + margin - y) / (field.width + 2 * margin)) * box.height);
    try {
      await page.waitForFunction((n) => document.getElementById('selected').textContent.includes(n), name, { timeout: 2000 });
      return;
    } catch {
      // moved away from the click: read its position again
    }
  }
  throw new Error(`could not select ${name} by clicking it`);
}

/** The selected robot as the table shows it, and the region the field drew for it, read at once. */
const selectedAndRegion = (team, number) => page.evaluate(([t, n]) => {
  const canvas = document.getElementById('field');
  const row = document.querySelector(`#robots-table tbody tr[data-team="${t}"][data-number="${n}"]`);
  const [x0, y0, x1, y1] = (canvas.dataset.region || '').split(' ').map(Number);
  return {
    role: row.children[2].textContent, x: Number(row.children[5].textContent), y: Number(row.children[6].textContent),
    regionRole: canvas.dataset.regionRole, regionTeam: canvas.dataset.regionTeam,
    region: canvas.dataset.region ? { x0, y0, x1, y1 } : null,
  };
}, [team, number]);

test('the field renders every robot and the ball', { timeout: STEP_TIMEOUT }, async () => {
  await page.waitForSelector('#connection[data-state="connected"]');
  // The scoreboard, the teams panel and the accessible table read as a frame the page got, and
  // the canvas draws that frame's robots where it puts them.
  const { seen, frame } = await shownFrame();
  assert.equal(frame.robots.length, 2 * match.team_size);
  assert.equal(seen.robots.length, 2 * match.team_size);
  assertFieldDrawn(seen, frame);
  // The field keeps the field's proportions (6 m x 4 m plus margins on the legged profile).
  const box = await page.locator('#field').boundingBox();
  assert.ok(box.width > 400 && box.height > 250, `the field is drawn at ${box.width}x${box.height}`);
  // Select a robot: its details appear, and its role's region and view cone are drawn.
  await selectRobot(0, 2);
  await page.waitForFunction(() => document.getElementById('field').dataset.regionRole);
  const home2 = await selectedAndRegion(0, 2);
  assert.equal(home2.regionTeam, '0');
  assert.equal(home2.regionRole, home2.role, 'the region drawn is the role the robot holds now');
  const field = await page.evaluate(async () => (await (await fetch('/api/match')).json()).field);
  const r = home2.region;
  assert.ok(r.x0 < r.x1 && r.y0 < r.y1 && r.x0 >= -field.length / 2 && r.x1 <= field.length / 2 &&
    r.y0 >= -field.width / 2 && r.y1 <= field.width / 2, `a region on the field: ${JSON.stringify(r)}`);
  assert.match(await page.textContent('#selected-region'), /^REGION /);
  // The camera's figures are the match's as the server sends them (docs/protocol.md), not a copy.
  const camera = await page.evaluate(async () => (await (await fetch('/api/match')).json()).camera);
  assert.ok(camera && camera.field_of_view > 0 && camera.range > 0,
    `the match's camera: ${JSON.stringify(camera)}`);
  assert.equal(await page.textContent('#selected-camera'),
    `${(camera.field_of_view * 180 / Math.PI).toFixed(1)}° wide, ${camera.range} m (legged)`);
  await page.screenshot({ path: screenshotPath('01-live'), fullPage: true });
});

test("the selected robot's region is drawn where it plays, turned for the away team", { timeout: STEP_TIMEOUT }, async () => {
  // Away's robot 1 always keeps goal (FIXED 1 Goalkeeper). Its REGION -1 -0.5 -0.7 0.5 means its
  // own goal's end; the away team defends positive x, so that is the right-hand end of the field,
  // and the keeper stands in it.
  await selectRobot(1, 1);
  await page.waitForFunction(() => document.getElementById('field').dataset.regionTeam === '1');
  const keeper = await selectedAndRegion(1, 1);
  assert.equal(keeper.role, 'Goalkeeper');
  assert.equal(keeper.regionRole, 'Goalkeeper');
  const field = await page.evaluate(async () => (await (await fetch('/api/match')).json()).field);
  const hx = field.length / 2;
  const hy = field.width / 2;
  const r = keeper.region;
  const near = (a, b) => Math.abs(a - b) < 1e-3;
  assert.ok(near(r.x0, 0.7 * hx) && near(r.x1, hx) && near(r.y0, -0.5 * hy) && near(r.y1, 0.5 * hy),
    `the away goalkeeper's region at the away goal: ${JSON.stringify(r)}`);
  const slack = 0.2; // m: a keeper steps a little off its line
  assert.ok(keeper.x >= r.x0 - slack && keeper.x <= r.x1 + slack && keeper.y >= r.y0 - slack && keeper.y <= r.y1 + slack,
    `the keeper at (${keeper.x}, ${keeper.y}) plays in its drawn region ${JSON.stringify(r)}`);
  await page.locator('#field').screenshot({ path: screenshotPath('01b-away-keeper-region') });
});

test('the clock advances', { timeout: STEP_TIMEOUT }, async () => {
  const first = await page.textContent('#score-clock');
  assert.match(first, /^\d\d:\d\d$/);
  // At 2x a second of wall time is two of match time; the kickoff set-up may stop the clock
  // for a moment, so allow for it.
  await page.waitForFunction((t) => document.getElementById('score-clock').textContent !== t, first, { timeout: 60000 });
  const later = await page.textContent('#score-clock');
  const secs = (s) => Number(s.slice(0, 2)) * 60 + Number(s.slice(3));
  assert.ok(secs(later) < secs(first), `the half's clock counts down: ${first} then ${later}`);
});

test('a coach calls a timeout and the buttons follow what the server allows', { timeout: STEP_TIMEOUT }, async () => {
  // A spectator may only sign in.
  assert.equal(await page.isDisabled('#timeout-button'), true);
  assert.equal(await page.isDisabled('#auth-button'), false);
  await page.fill('#token', 'not-a-real-token');
  await page.click('#auth-button');
  await page.waitForSelector('#coach-log li[data-ok="false"]');
  assert.notEqual(await page.getAttribute('#coach-identity', 'data-role'), 'coach');

  // A typo sent and its fix sent straight after: the fix reaches the server inside the backoff
  // after the failed login, is refused unchecked with `retry_after`, and the page sends it
  // again by itself when the backoff is over.
  await page.evaluate((good) => {
    const form = document.getElementById('auth-form');
    for (const token of ['not-a-real-token-either', good]) {
      document.getElementById('token').value = token;
      form.requestSubmit();
    }
  }, TOKENS.home);
  await page.waitForSelector('#coach-log li:has-text("sign-in waits")');
  await page.waitForSelector('#coach-identity[data-role="coach"]');
  assert.match(await page.textContent('#coach-identity'), /home/);
  await page.waitForSelector('#timeout-button:enabled', { timeout: 60000 });
  assert.equal(await page.isDisabled('#force-play-button'), true, 'no strategy change while playing');
  await page.click('#timeout-button');
  // The server's answer, then the stoppage it starts.
  const answer = page.locator('#coach-log li', { hasText: /^timeout (called|refused)/ });
  await answer.waitFor({ timeout: 60000 });
  assert.equal(await answer.getAttribute('data-ok'), 'true', await answer.textContent());
  await page.waitForSelector('#score-phase[data-phase="timeout"]');
  await page.waitForSelector('#force-play-button:enabled');
  assert.equal(await page.isDisabled('#upload-button'), false);
  assert.equal(await page.isDisabled('#resume-button'), false);
  assert.equal(await page.isDisabled('#timeout-button'), true, 'the one timeout is used');
});

/** The statistics tables as the page shows them, per team: each table's rows of cell texts. */
const readTables = () => page.evaluate(() => ({
  scope: document.getElementById('tables-scope').textContent,
  teams: [0, 1].map((team) => {
    const rows = (cls) => [...document.querySelectorAll(`.team-tables[data-team="${team}"] .${cls} tr`)]
      .map((tr) => [...tr.children].map((c) => c.textContent));
    return { plays: rows('time-per-play'), roles: rows('time-per-role'), changes: rows('role-changes') };
  }),
}));

/**
 * The tables `stats` must show, written out as docs/log.md's metrics read (tables.js's Stats is
 * held to `huddle run --json` by unit/metrics.test.mjs): seconds to 0.1, shares in whole per
 * cent, the time between changes to 0.01 s, "–" where there is none.
 */
function expectedTables(stats) {
  const fmt = (x, digits = 1) => (x === null ? '–' : x.toFixed(digits));
  const meanStd = (xs) => {
    if (xs.length === 0) return [null, null];
    const mean = xs.reduce((a, b) => a + b, 0) / xs.length;
    if (xs.length < 2) return [mean, null];
    return [mean, Math.sqrt(xs.reduce((a, b) => a + (b - mean) ** 2, 0) / (xs.length - 1))];
  };
  return {
    scope: `since connecting: ${fmt(stats.played)} s of play`,
    teams: [0, 1].map((team) => {
      const numbers = stats.robots(team);
      const plays = [...stats.playSeconds[team]].sort((a, b) => b[1] - a[1]);
      const total = plays.reduce((a, [, x]) => a + x, 0);
      const perRobot = numbers.map((n) => stats.roleSeconds.get(`${team}:${n}`) || new Map());
      const roles = [...new Set(perRobot.flatMap((m) => [...m.keys()]))].sort();
      const pooled = numbers.flatMap((n) => stats.between.get(`${team}:${n}`) || []);
      const changes = (n) => stats.changes.get(`${team}:${n}`) || 0;
      return {
        plays: [['play', 's', '%'], ...plays.map(([play, x]) => [play, fmt(x), fmt(100 * x / total, 0)])],
        roles: [['role', ...numbers.map((n) => `#${n}`)],
          ...roles.map((role) => [role, ...perRobot.map((m) => (m.has(role) ? fmt(m.get(role)) : ''))]),
          ['off the field', ...numbers.map((n) => fmt(stats.offSeconds.get(`${team}:${n}`) || 0))]],
        changes: [['robot', 'changes', 'mean between (s)', 'std (s)'],
          ...numbers.map((n) => [`#${n}`, String(changes(n)),
            ...meanStd(stats.between.get(`${team}:${n}`) || []).map((x) => fmt(x, 2))]),
          ['team', String(numbers.reduce((a, n) => a + changes(n), 0)), ...meanStd(pooled).map((x) => fmt(x, 2))]],
      };
    }),
  };
}

test('in the timeout the page shows the match as the frames it got say', { timeout: STEP_TIMEOUT }, async () => {
  // The game is stopped: the figures of play stand still while the page is read.
  const { seen, frame } = await shownFrame();
  assert.equal(frame.phase, 'timeout');
  assert.match(seen.scoreboard.phase, /^timeout \d\d:\d\d$/);
  assertFieldDrawn(seen, frame);

  // The tables: every record the page got (since it connected), by the metrics' rules. They are
  // redrawn twice a second: wait for a redraw after the last record that changed them.
  const tablesNow = async () => {
    const stats = new Stats();
    for (const r of received.records) stats.add(r);
    return { shown: await readTables(), expected: expectedTables(stats) };
  };
  const tables = await until(tablesNow, ({ shown, expected }) => isDeepEqual(shown, expected));
  assert.deepEqual(tables.shown, tables.expected);
  assert.ok(tables.expected.teams.every((t) => t.plays.length > 1), 'some play to show');

  // The timeline's right end is now: the colours there of each team's play and of each robot's
  // role are the legend's for those names (read with the frame shown, as roles may change).
  const timelineNow = async () => {
    const { frame: now } = await shownFrame();
    const timeline = await page.evaluate(() => {
      const canvas = document.getElementById('timeline');
      const dpr = window.devicePixelRatio || 1;
      const column = canvas.getContext('2d')
        .getImageData(canvas.width - Math.round(8 * dpr), 0, 1, canvas.height).data;
      const colours = new Set();
      for (let i = 0; i < column.length; i += 4) colours.add(`rgb(${column[i]}, ${column[i + 1]}, ${column[i + 2]})`);
      const legend = {};
      for (const item of document.querySelectorAll('#timeline-legend > span')) {
        const swatch = item.querySelector('.swatch');
        if (swatch) legend[item.textContent] = getComputedStyle(swatch).backgroundColor;
      }
      return { colours: [...colours], legend };
    });
    const names = [...now.teams.map((t) => t.play), ...now.robots.filter((r) => r.active).map((r) => r.role)];
    return names.filter(Boolean).map((name) => ({ name, legend: timeline.legend[name] || null,
      atNow: Boolean(timeline.legend[name]) && timeline.colours.includes(timeline.legend[name]) }));
  };
  const shownNow = await until(timelineNow, (names) => names.every((n) => n.atNow));
  assert.ok(shownNow.length > 0);
  for (const n of shownNow) {
    assert.ok(n.legend, `the legend names ${n.name}`);
    assert.ok(n.atNow, `the timeline shows ${n.name} now, in the legend's ${n.legend}`);
  }
});

test('a bad playbook upload shows its error at the right line of the editor', { timeout: STEP_TIMEOUT }, async () => {
  // Signing in loaded the running playbook into the editor; load it again explicitly.
  await page.selectOption('#editor-team', 'home');
  await page.click('#editor-load');
  await page.waitForFunction(() => document.getElementById('editor-text').value.includes('PLAY'));
  const source = await page.inputValue('#editor-text');
  const lines = source.split('\n');
  const bad = lines.findIndex((l) => /^\s*ROLES 1 /.test(l));
  assert.ok(bad >= 0, 'the running playbook has a ROLES 1 line');
  lines[bad] = lines[bad].replace(/ROLES 1 \w+/, 'ROLES 1 Golie');
  await page.fill('#editor-text', lines.join('\n'));
  await page.click('#upload-button');

  const line = bad + 1;
  const item = page.locator('#diagnostics li[data-code="PB202"]');
  await item.waitFor();
  assert.equal(await item.getAttribute('data-line'), String(line));
  assert.match(await item.textContent(), /Golie/);
  assert.equal(await page.getAttribute('#editor-status', 'data-ok'), 'false');
  // The gutter marks that line as an error, and no other line.
  assert.equal(await page.getAttribute(`#editor-gutter .ln[data-line="${line}"]`, 'data-level'), 'error');
  assert.equal(await page.locator('#editor-gutter .ln[data-level="error"]').count(), 1);
  // Clicking the message puts the cursor on that line, with the gutter scrolled alongside.
  await page.evaluate(() => { document.getElementById('editor-text').selectionStart = 0; });
  await item.locator('button').click();
  const at = await page.evaluate(() => {
    const ta = document.getElementById('editor-text');
    return {
      line: ta.value.slice(0, ta.selectionStart).split('\n').length,
      selected: ta.value.slice(ta.selectionStart, ta.selectionEnd),
      scroll: ta.scrollTop,
      gutter: document.getElementById('editor-gutter').scrollTop,
    };
  });
  assert.equal(at.line, line);
  assert.equal(at.selected, 'Golie');
  assert.equal(at.gutter, at.scroll);
  await page.locator('.coach').screenshot({ path: screenshotPath('02-editor-diagnostics') });
});

test("a valid upload reaches the page: the coach is offered the new playbook's plays", { timeout: STEP_TIMEOUT }, async () => {
  await page.click('#editor-load');
  await page.waitForFunction(() => !document.getElementById('editor-text').value.includes('Golie'));
  const plays = await page.evaluate(async () => (await (await fetch('/api/match')).json()).teams[0].plays);
  let source = await page.inputValue('#editor-text');
  for (const p of plays) source = source.replace(new RegExp(`\\b${p}\\b`, 'g'), `${p}Two`);
  await page.fill('#editor-text', source);
  await page.click('#upload-button');
  await page.waitForSelector('#editor-status[data-ok="true"]');
  // The server announces the new playbook (a `match` message); the page asks for nothing.
  await page.waitForFunction((n) => {
    const options = [...document.querySelectorAll('#force-play-select option')].map((o) => o.value);
    return options.length === n && options.every((o) => o.endsWith('Two'));
  }, plays.length);
});

test('forcing a play during the timeout and resuming changes the play shown', { timeout: STEP_TIMEOUT }, async () => {
  const before = await homePlay();
  const plays = await page.$$eval('#force-play-select option', (os) => os.map((o) => o.value));
  const forced = plays.find((p) => p !== before);
  assert.ok(forced, `another play than ${before} to force among ${plays}`);
  await page.selectOption('#force-play-select', forced);
  await page.click('#force-play-button');
  await page.waitForSelector(`#coach-log li[data-ok="true"]:has-text("play forced: ${forced}")`);
  await page.click('#resume-button');
  await page.waitForFunction(() => document.getElementById('score-phase').dataset.phase !== 'timeout');
  await page.waitForFunction((p) => document.querySelector('.team-card[data-team="0"] .team-play')?.dataset.play === p,
    forced, { timeout: 30000 });
  assert.notEqual(await homePlay(), before);
  // The timeline's band and the tables catch up with it as well.
  await page.waitForSelector(`.time-per-play[data-team="0"] tr[data-play="${forced}"]`, { timeout: 30000 });
  await page.screenshot({ path: screenshotPath('03-forced-play'), fullPage: true });
});

test('the viewer reconnects after the server is restarted', { timeout: STEP_TIMEOUT }, async () => {
  serverDown = true;
  await server.stop();
  await page.waitForSelector('#connection[data-state="disconnected"]');
  await page.locator('.topbar').screenshot({ path: screenshotPath('04-disconnected') });
  const framesBefore = received.states.length;
  await server.start(); // on the same port: the page's address
  await page.waitForSelector('#connection[data-state="connected"]', { timeout: 30000 });
  serverDown = false;
  // Live again: the page shows the new match's frames, and the coach is signed in again by itself.
  const { seen, frame } = await shownFrame(framesBefore);
  assert.ok(frame.t < received.states[framesBefore - 1].t, `a new match: ${frame.t} s`);
  assertFieldDrawn(seen, frame);
  await page.waitForSelector('#coach-identity[data-role="coach"]');
});

test('replaying a recorded log moves the ball when the slider moves', { timeout: STEP_TIMEOUT }, async () => {
  await page.click('#replay-refresh');
  await page.waitForFunction(() => document.querySelectorAll('#replay-logs option').length >= 2);
  // The first server's log is complete (it was stopped cleanly) and the longer of the two.
  const logs = await page.evaluate(async () => (await (await fetch('/api/logs')).json()).logs);
  const longest = logs.slice().sort((a, b) => b.bytes - a.bytes)[0];
  await page.selectOption('#replay-logs', longest.name);
  await page.click('#replay-load');
  await page.waitForSelector('#replay-status[data-ok="true"]');
  await page.waitForSelector('#mode-banner:not([hidden])');

  // Click the slider where a user would; measured before each click, as the page may reflow.
  const ballAt = async (fraction) => {
    const slider = page.locator('#replay-slider');
    await slider.scrollIntoViewIfNeeded();
    const box = await slider.boundingBox();
    const before = await page.textContent('#replay-time');
    await page.mouse.click(box.x + box.width * fraction, box.y + box.height / 2);
    await page.waitForFunction((t) => document.getElementById('replay-time').textContent !== t, before);
    return {
      time: await page.textContent('#replay-time'),
      x: Number(await page.textContent('#ball-row .bx')),
      y: Number(await page.textContent('#ball-row .by')),
    };
  };
  const early = await ballAt(0.3);
  const late = await ballAt(0.7);
  assert.notEqual(early.time, late.time);
  assert.ok(Math.hypot(early.x - late.x, early.y - late.y) > 0.01,
    `the ball moved between ${early.time} and ${late.time}: ${JSON.stringify(early)} ${JSON.stringify(late)}`);
  // The page shows the log's state record at the slider's time, its robots drawn where it puts them.
  const lines = fs.readFileSync(path.join(ARTIFACTS, 'logs', longest.name), 'utf8').split('\n')
    .filter((l) => l).map((l) => JSON.parse(l));
  const header = lines.find((r) => r.type === 'header');
  const records = lines.filter((r) => r.type === 'state');
  const seen = await readPage(page, match.field, match.robot_radius);
  const lateT = Number(late.time.split(' ')[0]);
  const record = records.filter((r) => shows(seen, r))
    .sort((a, b) => Math.abs(a.t - lateT) - Math.abs(b.t - lateT))[0];
  assert.ok(record, `the replay shows a record of ${longest.name} at ${late.time}`);
  // Both shown to 0.1 s: the slider's time, and the last record at or before it.
  assert.ok(record.t <= lateT + 0.05 && lateT - record.t <= 0.1 + 1 / header.state_rate,
    `the record shown is the slider's: ${record.t} s at ${late.time}`);
  assertFieldDrawn(seen, record);
  // The log's state records are the live ones (docs/log.md version 2, docs/protocol.md version
  // 3): they carry the team summary and the radio counters, so the teams panel shows the radio
  // in a replay as it does live, and the event feed shows the log's events up to the slider.
  for (const team of [0, 1]) {
    const card = `.team-card[data-team="${team}"]`;
    const health = await page.getAttribute(`${card} .health`, 'data-health');
    assert.notEqual(health, 'unknown', `team ${team}'s radio figures in the replay`);
  }
  assert.equal(await page.textContent('#events-scope'), 'replayed, up to the slider');
  const replayTime = Number(late.time.split(' ')[0]);
  const eventTimes = await page.$$eval('#events li .t',
    (ts) => ts.map((t) => parseFloat(t.textContent)));
  // Both times are shown to 0.1 s, so an event's may read up to that much later.
  assert.ok(eventTimes.length > 0 && eventTimes.every((t) => t <= replayTime + 0.1),
    `the replayed events up to ${replayTime} s: ${eventTimes.slice(0, 5)}`);

  // The log's header carries the roles' regions: a robot selected in the replay shows its
  // role's region as it does live. Away's keeper (FIXED 1 Goalkeeper, REGION -1 -0.5 -0.7 0.5)
  // has it at the positive-x end.
  await selectRobot(1, 1);
  await page.waitForFunction(() => document.getElementById('field').dataset.regionRole === 'Goalkeeper');
  const keeper = await selectedAndRegion(1, 1);
  assert.equal(keeper.role, 'Goalkeeper');
  assert.equal(keeper.regionTeam, '1');
  const field = await page.evaluate(async () => (await (await fetch('/api/match')).json()).field);
  const near = (a, b) => Math.abs(a - b) < 1e-3;
  const r = keeper.region;
  assert.ok(r && near(r.x0, 0.7 * field.length / 2) && near(r.x1, field.length / 2) &&
    near(r.y0, -0.25 * field.width) && near(r.y1, 0.25 * field.width),
  `the replayed away goalkeeper's region at the away goal: ${JSON.stringify(r)}`);
  assert.match(await page.textContent('#selected-region'), /^REGION -1 -0.5 -0.7 0.5/);
  await page.screenshot({ path: screenshotPath('05-replay'), fullPage: true });

  // The home coach uploaded a playbook before that match ended; the log does not carry the new
  // playbook's regions, so after the upload the header's (the old playbook's) are not drawn.
  await ballAt(0.999);
  const home = await page.evaluate(() => [...document.querySelectorAll('#robots-table tbody tr[data-team="0"]')]
    .filter((row) => row.hasAttribute('data-active') && row.children[2].textContent)
    .sort((a, b) => Math.abs(Number(a.children[5].textContent)) - Math.abs(Number(b.children[5].textContent)))
    .map((row) => Number(row.dataset.number))); // the nearest the centre line first: easy to click
  assert.ok(home.length > 0, 'a home robot on the field with a role at the end of the log');
  await selectRobot(0, home[0]);
  assert.equal(await page.getAttribute('#field', 'data-region-role'), '');
  assert.equal(await page.textContent('#selected-region'), 'not in the log');

  // Play runs the slider forwards (from the middle: at the end there is nothing left to play);
  // back to live leaves the replay.
  await ballAt(0.5);
  await page.click('#replay-play');
  const t0 = Number((await page.textContent('#replay-time')).split(' ')[0]);
  await page.waitForFunction((t) => Number(document.getElementById('replay-time').textContent.split(' ')[0]) > t, t0);
  await page.click('#replay-play');
  await page.click('#back-to-live');
  await page.waitForSelector('#mode-banner[hidden]', { state: 'attached' });
});

/** Whether the page shows the live layout, the results view and the banner, read at once. */
const views = () => page.evaluate(() => ({
  live: !document.getElementById('live-view').hidden,
  results: !document.getElementById('results-view').hidden,
  banner: (({ hidden, textContent }) => (hidden ? null : textContent.replace(/\s+/g, ' ').trim()))(
    document.getElementById('mode-banner')),
}));

/**
 * Opens a file named `name` holding `text` as a user does: with the "Open results…" input, or
 * (`drop`) dropped on the field as from a file manager. Waits for the status line's answer.
 */
async function openResults(name, text, { drop = false } = {}) {
  const before = await page.textContent('#results-status');
  if (drop) {
    const dataTransfer = await page.evaluateHandle(([n, body]) => {
      const transfer = new DataTransfer();
      transfer.items.add(new File([body], n, { type: 'application/json' }));
      return transfer;
    }, [name, text]);
    await page.dispatchEvent('#field', 'drop', { dataTransfer });
  } else {
    await page.setInputFiles('#results-file', { name, mimeType: 'application/json', buffer: Buffer.from(text) });
  }
  await page.waitForFunction((t) => document.getElementById('results-status').textContent !== t, before);
  return {
    ok: await page.getAttribute('#results-status', 'data-ok'),
    text: await page.textContent('#results-status'),
  };
}

/** A cell the page shows holds `value` of the file, to the digits shown; "-" where it is null. */
function assertShows(text, value, what) {
  if (value === null) {
    assert.equal(text, '-', what);
    return;
  }
  if (text === '<0.0001') {
    assert.ok(value < 0.0001, `${what}: ${value} shown as ${text}`);
    return;
  }
  const decimals = (text.split('.')[1] || '').length;
  assert.ok(/^-?\d+(\.\d+)?$/.test(text) && Math.abs(Number(text) - value) <= 0.5 * 10 ** -decimals + 1e-12,
    `${what}: ${value} shown as ${text}`);
}

test("an experiment's results file shows its title, figures, tests and plots", { timeout: STEP_TIMEOUT }, async () => {
  const file = await resultsFile;
  const text = fs.readFileSync(file, 'utf8');
  const results = JSON.parse(text);
  assert.ok(results.plots.length > 0, 'the experiment has plots to show');

  // Files that are not results files: a message, and the live view stays as it was.
  const logs = path.join(ARTIFACTS, 'logs');
  const refusals = [
    ['broken.json', text.slice(0, text.length / 2), /^broken\.json is not JSON /],
    ['match.jsonl', fs.readFileSync(path.join(logs, fs.readdirSync(logs)[0]), 'utf8'),
      /^match\.jsonl is a match log, not a results file/],
    ['no-plots.json', JSON.stringify({ ...results, plots: undefined }),
      /^no-plots\.json is not a complete results file: the file has no "plots"$/],
  ];
  for (const [name, body, message] of refusals) {
    const answer = await openResults(name, body);
    assert.equal(answer.ok, 'false', `${name} is refused`);
    assert.match(answer.text, message);
    assert.deepEqual(await views(), { live: true, results: false, banner: null }, `${name} changes no view`);
  }

  // The good file dropped on the page.
  const answer = await openResults('results.json', text, { drop: true });
  assert.equal(answer.ok, 'true', answer.text);
  assert.deepEqual(await views(), { live: false, results: true, banner: 'Results: results.json Back to live' });
  assert.equal(await page.textContent('#results-title'), results.experiment.title || results.experiment.name);

  // Per Scalar and Samples measure a row per configuration: its name, n and mean as the file
  // has them; between every pair Student's and Welch's p.
  for (const measure of results.measures.filter((m) => m.kind !== 'breakdown')) {
    const table = await page.evaluate((name) => {
      const rows = (kind) => {
        const t = document.querySelector(`#results-tables table[data-kind="${kind}"][data-measure="${name}"]`);
        return t && [...t.querySelectorAll('tr')].map((tr) => [...tr.children].map((c) => c.textContent));
      };
      return { figures: rows('figures'), tests: rows('tests') };
    }, measure.name);
    assert.ok(table.figures, `a table of ${measure.name}`);
    const [header, ...rows] = table.figures;
    const column = (name) => header.indexOf(name);
    assert.deepEqual(rows.map((r) => r[0]), measure.configurations.map((c) => c.configuration));
    measure.configurations.forEach((c, i) => {
      assert.equal(rows[i][column(measure.kind === 'samples' ? 'samples' : 'n')], String(c.n));
      assertShows(rows[i][column('mean')], c.mean, `${measure.name} ${c.configuration} mean`);
    });
    const tests = measure.tests.slice(0, 45); // the first pairs, which the report lists too
    assert.equal((table.tests || [null]).length - 1, tests.length, `${measure.name}'s tests`);
    tests.forEach((t, i) => {
      const row = table.tests[i + 1];
      assert.equal(row[0], `${t.first} vs ${t.second}`);
      assertShows(row[3], t.student.p, `${measure.name} ${row[0]} Student's p`);
      assertShows(row[6], t.welch.p, `${measure.name} ${row[0]} Welch's p`);
    });
  }

  // Every plot, each drawn: its image decoded at a size and laid out at one.
  await page.waitForFunction(() => [...document.querySelectorAll('#results-plots img')].every((i) => i.complete));
  const plots = await page.$$eval('#results-plots figure', (figures) => figures.map((f) => {
    const img = f.querySelector('img');
    const box = img ? img.getBoundingClientRect() : null;
    return {
      id: f.dataset.plot, alt: img && img.alt, decoded: !!img && img.complete && img.naturalWidth > 0,
      width: box ? box.width : 0, height: box ? box.height : 0,
    };
  }));
  assert.deepEqual(plots.map((p) => [p.id, p.alt]), results.plots.map((p) => [p.id, p.title]));
  for (const p of plots) {
    assert.ok(p.decoded && p.width > 0 && p.height > 0, `plot ${p.id} drawn: ${JSON.stringify(p)}`);
  }
  await page.screenshot({ path: screenshotPath('06-results'), fullPage: true });

  // Back to live: the live match is on the field again.
  const framesBefore = received.states.length;
  await page.click('#back-to-live');
  assert.deepEqual(await views(), { live: true, results: false, banner: null });
  const { seen, frame } = await shownFrame(framesBefore);
  assertFieldDrawn(seen, frame);
});

test('the page raised no script error, console error or failed request', () => {
  assert.deepEqual(problems, []);
  assert.ok(fs.existsSync(screenshotPath('01-live')));
});
