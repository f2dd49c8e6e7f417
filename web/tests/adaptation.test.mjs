// The viewer of a team whose playbook adapts (ADAPT, docs/language.md), checked as a coach would
// use it: a real `huddle serve` whose home team plays the language's adaptive example (three
// plays of WEIGHT 1, 2 and 1.5) and the page in headless Chromium. The steps share one server
// and one page and run in order: the weights move in a plot per play, the coach freezes them in
// a timeout, resets them to the playbook's and thaws them, and a replay of the recorded match
// plots them too. What the page shows is compared with the WebSocket frames it received, and in
// the replay with the log's records. Script errors, console.error messages, failed requests and
// HTTP errors fail the run. Screenshots go to <artefacts>/screenshots (support.mjs).
//
// Run: node --test adaptation.test.mjs (from web/tests), or ctest -R WebAdaptation.

import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { after, before, test } from 'node:test';
import { isDeepStrictEqual as isDeepEqual } from 'node:util';

import {
  ARTIFACTS, HuddleServer, TOKENS, launchBrowser, prepareArtifacts, screenshotPath,
} from './support.mjs';

const STEP_TIMEOUT = 90000;
const ADAPTIVE = 'tests/compiler/testdata/valid/adaptive.play';
const PLAYS = ['Balanced', 'Attack', 'Defend'];
const DECLARED = [1, 2, 1.5]; // the playbook's WEIGHT lines, in play order

let server;
let context;
let page;
// What the page's WebSockets received: the state frames and the `outcome` events.
const received = { states: [], outcomes: [] };
const problems = [];
let serverDown = false;

before(async () => {
  prepareArtifacts();
  // Four times real time: outcomes come within seconds; the coach's steps in the timeout (120 s
  // of match time, half a minute of wall time) are a few clicks.
  server = new HuddleServer({ speed: 4, args: ['--home', ADAPTIVE] });
  await server.start();
  context = await launchBrowser();
  page = await context.newPage();
  page.on('websocket', (ws) => ws.on('framereceived', ({ payload }) => {
    const msg = JSON.parse(payload);
    if (msg.type === 'state') received.states.push(msg);
    if (msg.type === 'events') {
      received.outcomes.push(...msg.events.filter((e) => e.event === 'outcome'));
    }
  }));
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('console', (m) => {
    if (m.type() !== 'error') return;
    if (serverDown && /WebSocket connection to .* failed/.test(m.text())) return;
    problems.push(`console.error: ${m.text()}`);
  });
  page.on('requestfailed', (r) => {
    if (serverDown && r.url().endsWith('/ws')) return;
    problems.push(`request failed: ${r.method()} ${r.url()}: ${r.failure()?.errorText}`);
  });
  page.on('response', (r) => {
    if (r.status() >= 400) problems.push(`HTTP ${r.status()} for ${r.request().method()} ${r.url()}`);
  });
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

/** The adaptation plot of `team`'s card as the page shows it, or null when it shows none. */
const readPlot = (team) => page.evaluate((t) => {
  const box = document.querySelector(`.team-card[data-team="${t}"] .adaptation`);
  if (!box) return null;
  return {
    frozen: box.dataset.frozen,
    frozenMark: Boolean(box.querySelector('.frozen-mark')),
    rows: [...box.querySelectorAll('.weight-row')].map((row) => ({
      play: row.dataset.play,
      weight: Number(row.querySelector('.weight-now').dataset.weight),
      text: row.querySelector('.weight-now').textContent,
      // The distinct heights the line takes: more than one once the weight moved.
      heights: new Set(row.querySelector('polyline').getAttribute('points').split(' ')
        .filter(Boolean).map((p) => p.split(',')[1])).size,
      marks: row.querySelectorAll('.outcome-mark').length,
    })),
  };
}, team);

const weightsOf = (plot) => plot.rows.map((r) => r.weight);
const homeAdaptation = (state) => state.teams.find((t) => t.team === 0).adaptation;
/** Whether `weights` are those of one of the newest state frames the page received. */
const recentlyReceived = (weights) => received.states.slice(-40)
  .some((s) => isDeepEqual(homeAdaptation(s).weights, weights));

test('the adapting team shows a plot per play whose weights move as the frames say', { timeout: STEP_TIMEOUT }, async () => {
  const plot = await until(() => readPlot(0), (p) => p !== null
    && !isDeepEqual(weightsOf(p), DECLARED) && recentlyReceived(weightsOf(p))
    && p.rows.some((r) => r.heights > 1) && p.rows.some((r) => r.marks > 0));
  assert.ok(plot, 'the home card shows an adaptation plot');
  assert.deepEqual(plot.rows.map((r) => r.play), PLAYS, 'one row per play, in playbook order');
  assert.notDeepEqual(weightsOf(plot), DECLARED, 'the weights moved from the playbook\'s');
  assert.ok(recentlyReceived(weightsOf(plot)), `the weights shown ${weightsOf(plot)} are a recent frame's`);
  assert.ok(plot.rows.some((r) => r.heights > 1), 'a line moves up or down');
  assert.ok(plot.rows.some((r) => r.marks > 0), 'the outcomes are marked');
  assert.ok(received.outcomes.some((e) => e.team === 0 && e.weights.length === 3));
  assert.equal(plot.frozenMark, false);
  assert.equal(await readPlot(1), null, 'the away playbook does not adapt: no plot');
  await page.screenshot({ path: screenshotPath('adaptation-moving'), fullPage: true });
});

test('a coach freezes the weights in a timeout, resets them to the playbook\'s and thaws them', { timeout: STEP_TIMEOUT }, async () => {
  await page.fill('#token', TOKENS.home);
  await page.click('#auth-button');
  await page.waitForSelector('#coach-identity[data-role="coach"]');
  await page.waitForSelector('#timeout-button:enabled', { timeout: 60000 });
  assert.equal(await page.isDisabled('#freeze-button'), true, 'no freeze while playing');
  assert.equal(await page.isDisabled('#reset-weights-button'), true);
  await page.click('#timeout-button');
  await page.waitForSelector('#score-phase[data-phase="timeout"]');
  await page.waitForSelector('#freeze-button:enabled');
  assert.equal(await page.isDisabled('#reset-weights-button'), false);

  // The weights editor shows the learnt weights, those of the plot (which stand still now).
  const inputs = () => page.$$eval('#weights-inputs input', (xs) => xs.map((x) => Number(x.value)));
  const learnt = weightsOf(await readPlot(0));
  const close = (a, b) => a.length === b.length && a.every((x, i) => Math.abs(x - b[i]) < 1e-5 * b[i]);
  assert.ok(close(await until(inputs, (v) => close(v, learnt)), learnt),
    `the editor shows the learnt weights ${learnt}`);

  assert.equal(await page.textContent('#freeze-button'), 'Freeze');
  await page.click('#freeze-button');
  await page.waitForSelector('.team-card[data-team="0"] .adaptation[data-frozen="true"] .frozen-mark');
  assert.equal(await page.textContent('#freeze-button'), 'Thaw');
  assert.deepEqual(weightsOf(await readPlot(0)), learnt, 'frozen as learnt');
  await page.screenshot({ path: screenshotPath('adaptation-frozen'), fullPage: true });

  await page.click('#reset-weights-button');
  const reset = await until(() => readPlot(0), (p) => isDeepEqual(weightsOf(p), DECLARED));
  assert.deepEqual(weightsOf(reset), DECLARED, 'the playbook\'s weights again');
  assert.deepEqual(reset.rows.map((r) => r.text), ['1', '2', '1.5']);
  assert.equal(reset.frozenMark, true, 'a reset keeps the freeze');
  assert.deepEqual(await until(inputs, (v) => isDeepEqual(v, DECLARED)), DECLARED,
    'the editor follows the reset');

  await page.click('#freeze-button');
  await page.waitForSelector('.team-card[data-team="0"] .adaptation[data-frozen="false"]');
  assert.equal((await readPlot(0)).frozenMark, false);
  assert.equal(await page.textContent('#freeze-button'), 'Freeze');
  const log = await page.$$eval('#coach-log li[data-ok="true"]', (xs) => xs.map((x) => x.textContent));
  for (const line of ['weights frozen', "weights reset to the playbook's", 'weights thawed']) {
    assert.ok(log.includes(line), `the coach log says "${line}": ${log}`);
  }
  await page.click('#resume-button');
  await page.waitForSelector('#score-phase[data-phase="playing"]');
});

test('a replay of the match plots the weights as its log has them', { timeout: STEP_TIMEOUT }, async () => {
  serverDown = true;
  await server.stop(); // the clean stop completes the log
  await server.start();
  serverDown = false;
  await page.waitForSelector('#connection[data-state="connected"]', { timeout: 60000 });
  await page.click('#replay-refresh');
  await page.waitForFunction(() => document.querySelectorAll('#replay-logs option').length >= 2);
  const logs = await page.evaluate(async () => (await (await fetch('/api/logs')).json()).logs);
  const longest = logs.slice().sort((a, b) => b.bytes - a.bytes)[0];
  await page.selectOption('#replay-logs', longest.name);
  await page.click('#replay-load');
  await page.waitForSelector('#replay-status[data-ok="true"]');
  // The log's own records: every home adaptation its state records carry.
  const records = fs.readFileSync(path.join(ARTIFACTS, 'logs', longest.name), 'utf8')
    .split('\n').filter(Boolean).map((line) => JSON.parse(line));
  const logged = records.filter((r) => r.type === 'state').map(homeAdaptation);
  const slider = page.locator('#replay-slider');
  await slider.scrollIntoViewIfNeeded();
  const box = await slider.boundingBox();
  await page.mouse.click(box.x + box.width * 0.98, box.y + box.height / 2);
  const plot = await until(() => readPlot(0), (p) => p !== null && p.rows.some((r) => r.marks > 0));
  assert.ok(plot, 'the replayed home team shows its plot');
  assert.deepEqual(plot.rows.map((r) => r.play), PLAYS);
  assert.ok(logged.some((a) => isDeepEqual(a.weights, weightsOf(plot))),
    `the weights shown ${weightsOf(plot)} are a state record's of the log`);
  assert.ok(plot.rows.some((r) => r.marks > 0), "the log's outcomes are marked");
  await page.screenshot({ path: screenshotPath('adaptation-replay'), fullPage: true });
});

test('the page raised no script error, console error or failed request', () => {
  assert.deepEqual(problems, []);
});
