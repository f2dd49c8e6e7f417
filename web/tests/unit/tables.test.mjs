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

/** A `role_change` event record at match time `t`. */
const roleChange = (t, team, number, from, to) =>
  ({ type: 'event', t, event: 'role_change', team, number, from, to, reason: 'broadcast' });

test('role changes are counted with the play clock between a robot\'s consecutive changes', () => {
  const stats = new Stats();
  const robots = [[0, 3, 'A', 'P']];
  stats.add(frame(0, robots));
  stats.add(roleChange(0, 0, 3, null, 'A'));
  stats.add(frame(1, robots));
  stats.add(roleChange(2, 0, 3, 'A', 'B'));
  stats.add(frame(2.5, robots));
  stats.add(roleChange(3, 0, 3, 'B', null)); // taking no role is not a change
  stats.add(roleChange(3.2, 0, 3, null, 'B')); // nor is B -> none -> B
  stats.add(roleChange(3.3, 0, 3, 'B', null));
  stats.add(frame(3.5, robots, 'goal_scored'));
  stats.add(frame(5.5, robots)); // the two seconds of the goal pause are not play
  stats.add(roleChange(6, 0, 3, null, 'A'));
  stats.add(roleChange(6.5, 0, 3, 'A', 'C'));
  // A -> B at 2 s of play, B -> A at 4, A -> C at 4.5.
  assert.equal(stats.changes.get('0:3'), 3);
  assert.deepEqual(stats.between.get('0:3'), [2, 0.5]);
  assert.deepEqual(stats.robots(0), [3]);
  close(stats.seconds(), 5.5, 'seconds seen');
});

test('the first role change of the second half starts the intervals afresh', () => {
  const stats = new Stats();
  const robots = [[1, 2, 'A', 'P']];
  stats.add({ ...frame(0, robots), half: 1 });
  stats.add(roleChange(0, 1, 2, null, 'A'));
  stats.add(roleChange(1, 1, 2, 'A', 'B'));
  stats.add({ ...frame(2, robots, 'half_time'), half: 1 });
  stats.add({ ...frame(3, robots), half: 2 });
  stats.add(roleChange(4, 1, 2, 'B', 'A'));
  stats.add({ ...frame(4.5, robots), half: 2 });
  stats.add(roleChange(5, 1, 2, 'A', 'B'));
  assert.equal(stats.changes.get('1:2'), 3);
  assert.deepEqual(stats.between.get('1:2'), [1]);
});

test('match time going back is a new match: the figures start afresh', () => {
  const stats = new Stats();
  stats.add(frame(100, [[0, 1, 'A', 'P']]));
  stats.add(roleChange(100.5, 0, 1, null, 'B'));
  stats.add(roleChange(100.7, 0, 1, 'B', 'A'));
  stats.add(frame(101, [[0, 1, 'B', 'P']]));
  stats.add(frame(0, [[0, 1, 'A', 'Q']]));
  stats.add(frame(0.5, [[0, 1, 'A', 'Q']]));
  assert.equal(stats.changes.size, 0);
  assert.equal(stats.playSeconds[0].has('P'), false);
  close(stats.played, 0.5, 'seconds of play');
});
