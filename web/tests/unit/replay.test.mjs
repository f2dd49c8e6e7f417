// A replay's match (web/replay.js): the log header read as the live `hello` match, the regions
// dropped for a team once its coach uploaded a playbook, and the frame shown at a slider time.

import assert from 'node:assert/strict';
import test from 'node:test';

import { Replay, matchFromHeader } from '../../replay.js';

const header = {
  type: 'header', log_version: 1, profile: 'midsize', state_rate: 10,
  teams: [
    { team: 0, name: 'cmpack_legged.play', scheme: 'play_based', plays: ['Attack'],
      roles: ['Striker'], regions: [{ x0: 0, y0: -1, x1: 1, y1: 1 }] },
    { team: 1, name: 'old.play', scheme: 'utility', plays: ['Hold'], roles: ['Keeper'] },
  ],
};

/** A Replay on a page of stand-in elements (it only looks them up and listens to them). */
function replay() {
  const elements = new Map();
  const doc = {
    getElementById: (id) => {
      if (!elements.has(id)) elements.set(id, { addEventListener() {}, dataset: {} });
      return elements.get(id);
    },
  };
  return new Replay(doc);
}

test('a log header reads as the live match: playbook names, schemes, plays, roles, regions', () => {
  const match = matchFromHeader(header);
  assert.equal(match.profile, 'midsize');
  assert.deepEqual(match.teams[0], {
    team: 0, playbook: 'cmpack_legged.play', scheme: 'play_based', plays: ['Attack'],
    roles: ['Striker'], regions: [{ x0: 0, y0: -1, x1: 1, y1: 1 }],
  });
  assert.equal('regions' in match.teams[1], false, 'an older log has no regions to draw');
});

test('after a team\'s upload its old regions are no longer drawn; before it they are', () => {
  const r = replay();
  r.match = matchFromHeader(header);
  r.matches = [r.match];
  r.replaced = [{ team: 0, t: 30 }];
  assert.equal(r.matchAt(29.9), r.match);
  const after = r.matchAt(30);
  assert.equal('regions' in after.teams[0], false);
  assert.equal(after.teams[1], r.match.teams[1], 'the other team is untouched');
  assert.equal(r.matchAt(100), after, 'the same object for the same uploads');
  assert.ok(r.match.teams[0].regions, 'the header\'s match keeps its regions');
});

test('the slider shows the last frame at or before its time', () => {
  const r = replay();
  r.frames = [0, 0.1, 0.2, 0.3, 5].map((time) => ({ time }));
  assert.equal(r.indexAt(0), 0);
  assert.equal(r.indexAt(0.25), 2);
  assert.equal(r.indexAt(0.3), 3, 'a frame at the slider\'s time is shown');
  assert.equal(r.indexAt(4.9), 3);
  assert.equal(r.indexAt(99), 4);
});
