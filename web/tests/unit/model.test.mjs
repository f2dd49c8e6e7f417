// What the viewer's views share (web/model.js): who leads, who has the ball, where a role's
// region lies on the field, the clock, the colours.

import assert from 'node:assert/strict';
import test from 'node:test';

import {
  clock, colourFor, leads, possessionOf, profileLook, regionOf, registerNames,
} from '../../model.js';

import { LEGGED, MIDSIZE, stateRecord } from './figures.mjs';

const legged = profileLook('legged', LEGGED);

test('a robot leads when its leader is its own number, follows another\'s, or has none', () => {
  const robots = stateRecord().robots;
  assert.deepEqual(robots.map((r) => [r.number, r.leader]), [[1, 1], [2, 1], [1, null], [2, null]]);
  assert.deepEqual(robots.map(leads), [true, false, false, false]);
  assert.equal(leads({ number: 3, leader: 3 }), true);
  assert.equal(leads({ number: 3, leader: 2 }), false);
});

test('the ball is the nearest robot\'s within reach, nobody\'s when both teams are close', () => {
  const reach = legged.robotRadius + legged.ballRadius + 0.1;
  const at = (team, number, x, active = true) => ({ team, number, pose: [x, 0, 0], active });
  const ball = [0, 0];
  assert.deepEqual(possessionOf({ ball, robots: [at(0, 1, reach - 0.01), at(0, 2, 0.2)] }, legged),
    { team: 0, number: 2 });
  assert.equal(possessionOf({ ball, robots: [at(0, 1, reach + 0.01)] }, legged), null);
  assert.equal(possessionOf({ ball, robots: [at(0, 1, 0.2), at(1, 3, -0.25)] }, legged), null);
  assert.deepEqual(possessionOf({ ball, robots: [at(0, 1, 0.2), at(1, 3, -0.2, false)] }, legged),
    { team: 0, number: 1 }, 'a robot off the field does not contest the ball');
  assert.equal(possessionOf({ ball: null, robots: [at(0, 1, 0)] }, legged), null);
});

test('a role\'s region is drawn in world metres, turned half a circle for the away team', () => {
  const match = {
    teams: [0, 1].map((team) => ({
      team, roles: ['Goalkeeper'], regions: [{ x0: -1, y0: -0.5, x1: -0.7, y1: 0.5 }],
    })),
  };
  const field = { length: 6, width: 4 };
  const home = regionOf(match, 0, 'Goalkeeper', field);
  const away = regionOf(match, 1, 'Goalkeeper', field);
  for (const [r, x0, x1] of [[home, -3, -2.1], [away, 2.1, 3]]) {
    assert.ok(Math.abs(r.x0 - x0) < 1e-9 && Math.abs(r.x1 - x1) < 1e-9, JSON.stringify(r));
    assert.deepEqual([r.y0, r.y1], [-1, 1]);
  }
  assert.equal(regionOf(match, 0, 'Striker', field), null);
  assert.equal(regionOf({ teams: [{ team: 0, roles: ['Goalkeeper'] }] }, 0, 'Goalkeeper', field),
    null, 'a replayed log without regions draws none');
});

test('the clock counts whole seconds up, so 00:01 shows until the last second is gone', () => {
  assert.equal(clock(600), '10:00');
  assert.equal(clock(61.2), '01:02');
  assert.equal(clock(0.3), '00:01');
  assert.equal(clock(0), '00:00');
  assert.equal(clock(-4), '00:00');
  assert.equal(clock(undefined), '--:--');
  assert.equal(clock(NaN), '--:--');
});

test('a profile looks as the server\'s figures give it, and is not drawn without them', () => {
  const mid = profileLook('midsize', MIDSIZE);
  assert.equal(mid.name, 'midsize');
  assert.deepEqual(mid.field, { length: 12, width: 8, goal_width: 2.0 });
  assert.equal(mid.robotRadius, 0.25);
  assert.equal(mid.ballRadius, 0.11);
  assert.equal(mid.goalAreaDepth, 0.75);
  assert.equal(mid.centreCircle, 1.0);
  assert.equal(mid.cameraFov, Math.PI / 2);
  assert.equal(mid.cameraRange, 6.0);
  assert.equal(profileLook('unknown'), null, 'a profile the server sent no figures for');
  assert.equal(profileLook('legged', { field: LEGGED.field }), null, 'figures without a camera');
});

test('a name keeps its colour, and a playbook\'s names get theirs in playbook order', () => {
  registerNames({ teams: [{ roles: ['UnitRoleA', 'UnitRoleB'], plays: ['UnitPlayA'] }] });
  const a = colourFor('role', 'UnitRoleA');
  const b = colourFor('role', 'UnitRoleB');
  assert.notEqual(a, b);
  assert.equal(colourFor('role', 'UnitRoleA'), a);
  assert.notEqual(colourFor('play', 'UnitPlayA'), a, 'the first play and the first role differ');
  assert.match(a, /^#[0-9a-f]{6}$/);
});
