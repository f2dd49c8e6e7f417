// The viewer's tables against the match's own metrics: `huddle run --log FILE --json` plays a
// short match, and web/tables.js's Stats, given that log's records as a replay gives them, must
// find what `run --json` printed (docs/log.md, "Metrics"): the time of play, per play, per role
// and off the field, the role changes, the time between them and the switches per minute.
//
// HUDDLE_BIN names the huddle executable (default: build/dev/huddle in the repository).

import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { before, test } from 'node:test';
import { fileURLToPath } from 'node:url';

import { Stats } from '../../tables.js';

const REPO_ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..', '..');
const HUDDLE_BIN = process.env.HUDDLE_BIN
  ? path.resolve(process.env.HUDDLE_BIN) : path.join(REPO_ROOT, 'build/dev/huddle');

/** Plays one match with `flags`; its metrics as `run --json` prints them, and its log's records. */
function playMatch(flags) {
  assert.ok(fs.existsSync(HUDDLE_BIN), `no huddle executable at ${HUDDLE_BIN} (set HUDDLE_BIN)`);
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'huddle-metrics-'));
  try {
    const log = path.join(dir, 'match.jsonl');
    const json = execFileSync(HUDDLE_BIN, ['run', ...flags, '--log', log, '--json'],
      { cwd: REPO_ROOT, encoding: 'utf8' });
    const records = fs.readFileSync(log, 'utf8').split('\n').filter((l) => l).map((l) => JSON.parse(l));
    return {
      metrics: JSON.parse(json),
      states: records.filter((r) => r.type === 'state'),
      events: records.filter((r) => r.type === 'event'),
    };
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
}

// `run --json` rounds seconds to the millisecond.
const close = (actual, expected, what) =>
  assert.ok(Math.abs(actual - expected) <= 1.5e-3, `${what}: the viewer has ${actual}, run --json ${expected}`);

/** The named times the viewer found, and those `run --json` printed that are not zero, alike. */
function sameTimes(viewer, printed, what) {
  const nonZero = Object.entries(printed).filter(([, s]) => s > 0);
  assert.deepEqual([...viewer.keys()].sort(), nonZero.map(([name]) => name).sort(), `${what}: names`);
  for (const [name, s] of nonZero) close(viewer.get(name), s, `${what} ${name}`);
}

/** Mean and sample deviation as run --json prints them: 0 where the viewer shows none. */
function sameSummary(intervals, printed, what) {
  assert.equal(intervals.length, printed.count, `${what}: intervals`);
  const mean = intervals.length ? intervals.reduce((a, b) => a + b, 0) / intervals.length : 0;
  const std = intervals.length > 1
    ? Math.sqrt(intervals.reduce((a, b) => a + (b - mean) ** 2, 0) / (intervals.length - 1)) : 0;
  close(mean, printed.mean, `${what}: mean`);
  close(std, printed.stddev, `${what}: standard deviation`);
}

// Two short halves with a halftime between, so role changes fall in both halves and the play
// clock stops at halftime and in the kickoff set-ups; a penalty takes a robot off the field for
// a while, a crash for good.
let metrics;
let states;
let events;
before(() => {
  ({ metrics, states, events } = playMatch(['--seed', '7', '--half-seconds', '25', '--halftime-seconds', '3',
    '--penalise', 'home:2@10+8', '--crash', 'away:3@35']));
});

test('a replayed log gives the tables the figures of huddle run', () => {
  const stats = new Stats();
  stats.addLog(states, events, states.length - 1);
  close(stats.played, metrics.played_seconds, 'seconds of play');
  for (const team of metrics.teams) {
    const t = team.team;
    sameTimes(stats.playSeconds[t], team.time_per_play, `team ${t} time per play`);
    const pooled = [];
    let changes = 0;
    for (const robot of team.robots) {
      const key = `${t}:${robot.number}`;
      const what = `team ${t} robot ${robot.number}`;
      sameTimes(stats.roleSeconds.get(key) || new Map(), robot.time_per_role, `${what} time per role`);
      close(stats.offSeconds.get(key) || 0, robot.off_seconds, `${what} off the field`);
      assert.equal(stats.changes.get(key) || 0, robot.role_changes, `${what} role changes`);
      const intervals = stats.between.get(key) || [];
      sameSummary(intervals, robot.between_role_changes, `${what} between role changes`);
      pooled.push(...intervals);
      changes += stats.changes.get(key) || 0;
    }
    sameSummary(pooled, team.between_role_changes, `team ${t} between role changes`);
    close(changes / (stats.seconds() / 60), team.role_switches_per_minute, `team ${t} switches per minute`);
  }
});

test('the match compared changes roles in both halves, after stoppages, with robots off', () => {
  // Else the comparison above would not hold the play clock, the halves or the time off the
  // field to the rules.
  const halves = new Set(events.filter((e) => e.event === 'role_change' && e.to).map(
    (e) => states.filter((s) => s.t <= e.t).at(-1).half));
  assert.deepEqual([...halves].sort(), [1, 2]);
  assert.ok(metrics.played_seconds < metrics.match_seconds - 3, 'stoppages took match time');
  const pooled = metrics.teams.reduce((n, team) => n + team.between_role_changes.count, 0);
  assert.ok(pooled > 10, `intervals between role changes to compare: ${pooled}`);
  const off = metrics.teams.map((team) => team.robots.filter((r) => r.off_seconds > 0).length);
  assert.deepEqual(off, [1, 1], 'a robot of each team spent time off the field');
});
