// The role timeline's data (web/timeline.js): what a frame leaves of itself, how much the live
// history keeps, which samples the window shows, and the segments each lane draws.

import assert from 'node:assert/strict';
import test from 'node:test';

import { profileLook } from '../../model.js';
import { History, WINDOW_S, runsOf, sample, visibleSamples } from '../../timeline.js';
import { LEGGED } from './figures.mjs';

const look = profileLook('legged', LEGGED);

/** A sample at match time `t` with robot 0:1 in `role` (null: no role; 'off': off the field). */
const at = (t, role) => sample({
  t, phase: 'playing', ball: [5, 5],
  teams: [{ team: 0, play: 'Attack' }],
  robots: [{
    team: 0, number: 1, pose: [0, 0, 0], active: role !== 'off', role: role === 'off' ? 'R' : role,
  }],
}, look);
const roleOf = (s) => (s.robots[0].active ? s.robots[0].role : 'off');

test('a sample keeps each team\'s play, the roles of the robots on the field and the ball', () => {
  const s = sample({
    t: 3, phase: 'playing', ball: [0, 0],
    teams: [{ team: 1, play: 'Defend' }],
    robots: [{ team: 0, number: 1, pose: [0.2, 0, 0], active: true, role: 'Striker' },
      { team: 1, number: 2, pose: [2, 1, 0], active: false, role: 'Defender' }],
  }, look);
  assert.equal(s.t, 3);
  assert.deepEqual(s.plays, [null, 'Defend']);
  assert.deepEqual(s.robots.map((r) => r.role), ['Striker', null]);
  assert.deepEqual(s.possession, { team: 0, number: 1 });
});

test('the live history keeps a little more than the window, and starts anew with a match', () => {
  const history = new History();
  for (let t = 0; t <= 100; t += 0.5) history.push(at(t, 'A'));
  const first = history.samples[0].t;
  assert.ok(first >= 100 - WINDOW_S - 5 && first < 100 - WINDOW_S, `oldest kept: ${first}`);
  history.push(at(1, 'A'));
  assert.deepEqual(history.samples.map((s) => s.t), [1]);
});

test('the window shows from the last sample before its start to the last one at its end', () => {
  const samples = [0, 10, 20, 30, 40, 50, 60, 70, 80].map((t) => at(t, 'A'));
  assert.deepEqual(visibleSamples(samples, 75).map((s) => s.t), [10, 20, 30, 40, 50, 60, 70]);
  assert.deepEqual(visibleSamples(samples, 30).map((s) => s.t), [0, 10, 20, 30]);
});

test('a lane draws one segment per role held, the last up to now', () => {
  const vis = [[0, 'A'], [1, 'A'], [2, 'B'], [3, 'B'], [4, null], [5, 'off']]
    .map(([t, r]) => at(t, r));
  assert.deepEqual(runsOf(vis, 5.5, roleOf), [
    { v: 'A', start: 0, stop: 2 },
    { v: 'B', start: 2, stop: 4 },
    { v: null, start: 4, stop: 5 },
    { v: 'off', start: 5, stop: 5.5 },
  ]);
});

test('nothing is drawn over a gap of a lost connection, even in the same role', () => {
  const vis = [[0, 'A'], [1, 'A'], [4, 'A'], [5, 'A']].map(([t, r]) => at(t, r));
  assert.deepEqual(runsOf(vis, 5, roleOf), [
    { v: 'A', start: 0, stop: 1 },
    { v: 'A', start: 4, stop: 5 },
  ]);
});
