// The adaptive weights' history (web/weights.js): what the teams panel plots per play, from the
// state records' `teams[].adaptation` and the `outcome` events (docs/log.md), live or replayed.

import assert from 'node:assert/strict';
import test from 'node:test';

import {
  PLOT_HEIGHT, PLOT_WIDTH, WeightsHistory, stepLine, timeExtent, weightText,
} from '../../weights.js';

const state = (t, weights, frozen = false, version = 0) => ({
  t, teams: [{ team: 0, adaptation: { weights, version, frozen } }, { team: 1, adaptation: null }],
});

test('a point is kept only when the weights or the freeze change', () => {
  const h = new WeightsHistory();
  h.addState(state(0, [1, 2]));
  h.addState(state(0.1, [1, 2]));
  h.addState(state(0.2, [1.2, 2], false, 1));
  h.addState(state(0.3, [1.2, 2], true, 1));
  h.addState(state(0.4, [1.2, 2], true, 1));
  assert.deepEqual(h.points[0].map((p) => p.t), [0, 0.2, 0.3]);
  assert.deepEqual(h.points[1], [], 'a team without ADAPT has no points');
  assert.deepEqual(h.upTo(0, 0.25).points.map((p) => p.weights[0]), [1, 1.2]);
});

test('outcomes of an adapting team are kept; a match that starts again starts a new history', () => {
  const h = new WeightsHistory();
  h.addState(state(5, [1, 2]));
  h.addEvent({ event: 'outcome', t: 5, team: 0, play: 'A', outcome: 'theirHalf', reward: 0.3,
    weights: [1.1, 2] });
  h.addEvent({ event: 'outcome', t: 6, team: 1, play: 'B', outcome: 'goalFor', reward: 1,
    weights: [] });
  h.addEvent({ event: 'goal', t: 6, team: 0 });
  assert.equal(h.outcomes[0].length, 1);
  assert.equal(h.outcomes[1].length, 0, 'without ADAPT the weights are [] and nothing is marked');
  h.addState(state(1, [1, 2]));
  assert.deepEqual(h.points[0].map((p) => p.t), [1]);
  assert.equal(h.outcomes[0].length, 0);
});

test('a replayed log gives the same history as its records one by one', () => {
  const frames = [state(0, [1, 2]), state(1, [0.5, 2], false, 1), state(2, [0.5, 2], false, 1)];
  const events = [{ event: 'outcome', t: 1, team: 0, play: 'A', outcome: 'goalAgainst',
    reward: -1, weights: [0.5, 2] }];
  const live = new WeightsHistory();
  frames.forEach((f) => live.addState(f));
  events.forEach((e) => live.addEvent(e));
  assert.deepEqual(WeightsHistory.fromLog(frames, events), live);
});

test('the step line holds each weight until it changes and reaches the current time', () => {
  const points = [{ t: 0, weights: [1] }, { t: 30, weights: [2] }];
  const { line } = stepLine(points, 0, 60, 2);
  const xy = line.split(' ').map((p) => p.split(',').map(Number));
  const mid = PLOT_WIDTH / 2;
  assert.deepEqual(xy.map(([x]) => x), [0, mid, mid, PLOT_WIDTH]);
  assert.ok(xy[0][1] > xy[2][1], 'a heavier weight is drawn higher');
  assert.equal(xy[2][1], 1, 'the largest weight touches the top');
  assert.ok(xy.every(([, y]) => y >= 0 && y <= PLOT_HEIGHT));
});

test('the time axis grows by whole minutes and weights read short', () => {
  assert.equal(timeExtent(0), 60);
  assert.equal(timeExtent(60), 60);
  assert.equal(timeExtent(61), 120);
  assert.equal(weightText(1.5), '1.5');
  assert.equal(weightText(0.123456), '0.123');
  assert.equal(weightText(20), '20');
  assert.equal(weightText(undefined), '–');
});
