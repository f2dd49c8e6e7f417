// The live tables' figures (web/tables.js Stats), from state records (docs/log.md, the server's
// `state` messages and a replayed log's lines alike): what the viewer shows as time per play,
// time per role per robot, off the field and the role changes with the time between them.

import assert from 'node:assert/strict';
import test from 'node:test';

import { Stats } from '../../tables.js';

/** A state record at match time `t`: robots as [team, number, role, play, active = true]. */
function frame(t, robots, phase = 'playing') {
  return {
    type: 'state', t, phase,
    robots: robots.map(([team, number, role, play, active = true]) =>
      ({ team, number, role, play, active })),
  };
}

const close = (actual, expected, what) =>
  assert.ok(Math.abs(actual - expected) < 1e-9, `${what}: ${actual}, expected ${expected}`);

test('a team that disagrees splits each frame\'s time between its plays by robots', () => {
  const stats = new Stats();
  const robots = [[0, 1, 'Goalkeeper', 'Defend'], [0, 2, 'Defender', 'Defend'],
    [0, 3, 'Striker', 'Defend'], [0, 4, 'Striker', 'Attack'], [1, 1, 'Goalkeeper', 'Hold']];
  for (let i = 0; i <= 10; i++) stats.add(frame(i * 0.1, robots));
  close(stats.played, 1.0, 'seconds of play');
  close(stats.playSeconds[0].get('Defend'), 0.75, 'home in Defend');
  close(stats.playSeconds[0].get('Attack'), 0.25, 'home in Attack');
  close(stats.playSeconds[1].get('Hold'), 1.0, 'away in Hold');
});

test('only time in play counts, and a gap of a lost connection counts for nothing', () => {
  const stats = new Stats();
  const robots = [[0, 1, 'Striker', 'Attack']];
  stats.add(frame(0, robots, 'kickoff'));
  stats.add(frame(1, robots)); // the kickoff's second is not play
  stats.add(frame(1.5, robots));
  stats.add(frame(5, robots)); // 3.5 s without a frame: the connection was lost
  stats.add(frame(5.5, robots));
  close(stats.played, 1.0, 'seconds of play');
  close(stats.roleSeconds.get('0:1').get('Striker'), 1.0, 'time as Striker');
});

test('a robot off the field counts as off, not in its last role', () => {
  const stats = new Stats();
  stats.add(frame(0, [[1, 2, 'Defender', 'Hold']]));
  stats.add(frame(0.5, [[1, 2, null, null, false]]));
  stats.add(frame(1.5, [[1, 2, null, null, false]]));
  close(stats.roleSeconds.get('1:2').get('Defender'), 0.5, 'time as Defender');
  close(stats.offSeconds.get('1:2'), 1.0, 'time off the field');
});

test('role changes are counted with the time between a robot\'s consecutive changes', () => {
  const stats = new Stats();
  const roles = [[0, 'A'], [1, 'A'], [2, 'B'], [3, null], [4, 'B'], [6.5, 'A'], [7, 'C']];
  for (const [t, role] of roles) stats.add(frame(t, [[0, 3, role, 'P']]));
  // A -> B at 2, B -> A at 6.5 (taking no role at 3 is not a change), A -> C at 7.
  assert.equal(stats.changes.get('0:3'), 3);
  assert.deepEqual(stats.between.get('0:3'), [4.5, 0.5]);
  assert.deepEqual(stats.robots(0), [3]);
  close(stats.seconds(), 7, 'seconds seen');
});

test('match time going back is a new match: the figures start afresh', () => {
  const stats = new Stats();
  stats.add(frame(100, [[0, 1, 'A', 'P']]));
  stats.add(frame(101, [[0, 1, 'B', 'P']]));
  stats.add(frame(0, [[0, 1, 'A', 'Q']]));
  stats.add(frame(0.5, [[0, 1, 'A', 'Q']]));
  assert.equal(stats.changes.size, 0);
  assert.equal(stats.playSeconds[0].has('P'), false);
  close(stats.played, 0.5, 'seconds of play');
});
