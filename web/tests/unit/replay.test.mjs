// A replay (web/replay.js): the log header read as the live `hello` match, the regions dropped
// for a team once its coach uploaded a playbook, the frame and the events shown at a slider
// time, and a loaded log's records handed to the views as they were read.

import assert from 'node:assert/strict';
import test from 'node:test';

import { Replay, matchFromHeader } from '../../replay.js';
import { stateRecord } from './figures.mjs';

const header = {
  type: 'header', log_version: 3, profile: 'midsize', state_rate: 10,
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
  r.frames = [0, 0.1, 0.2, 0.3, 5].map((t) => ({ t }));
  assert.equal(r.indexAt(0), 0);
  assert.equal(r.indexAt(0.25), 2);
  assert.equal(r.indexAt(0.3), 3, 'a frame at the slider\'s time is shown');
  assert.equal(r.indexAt(4.9), 3);
  assert.equal(r.indexAt(99), 4);
});

test('the feed shows the events at or before the slider\'s time', () => {
  const r = replay();
  r.events = [0, 0, 1.5, 3, 3, 7].map((t) => ({ type: 'event', t, event: 'role_change' }));
  assert.equal(r.eventCountAt(-1), 0);
  assert.equal(r.eventCountAt(0), 2, 'the events of the first tick');
  assert.equal(r.eventCountAt(2.9), 3);
  assert.equal(r.eventCountAt(3), 5, 'an event at the slider\'s time is shown');
  assert.equal(r.eventCountAt(99), 6);
});

/** The text of a log: the header, two state records, an event record and the end record. */
function logText(version = 3) {
  const first = stateRecord();
  const second = { ...stateRecord(), t: 61.35, ball: [0.6, -0.3] };
  const event = { type: 'event', t: 61.3, event: 'half_time' };
  const end = { type: 'end', t: 61.35, score: [1, 0], finished: true };
  return [{ ...header, log_version: version }, first, event, second, end]
    .map((rec) => JSON.stringify(rec)).join('\n');
}

/** Loads `text` as the log `name` with fetch answering it; resolves to the frames dispatched. */
async function load(r, text, name = 'match-1.jsonl') {
  const fetched = globalThis.fetch;
  globalThis.fetch = async () => ({ ok: true, text: async () => text });
  const frames = [];
  r.addEventListener('frame', (e) => frames.push(e.detail));
  try {
    await r.load(name);
  } finally {
    globalThis.fetch = fetched;
  }
  return frames;
}

test('a loaded log\'s state and event records reach the views as they were read', async () => {
  const r = replay();
  const shown = await load(r, logText());
  assert.deepEqual(r.frames, [stateRecord(), { ...stateRecord(), t: 61.35, ball: [0.6, -0.3] }],
    'the state records, unconverted');
  assert.deepEqual(r.events, [{ type: 'event', t: 61.3, event: 'half_time' }]);
  assert.equal(shown.length, 1, 'the first record is shown once loaded');
  assert.equal(shown[0].frame, r.frames[0]);
  assert.equal(shown[0].t, 61.25);
  r.seek(61.3);
  assert.equal(shown[1].frame, r.frames[0], 'the last record at or before the slider');
  assert.equal(r.eventCountAt(shown[1].t), 1);
});

test('a log of another version is refused', async () => {
  const r = replay();
  const shown = await load(r, logText(2));
  assert.equal(r.loaded, false);
  assert.equal(shown.length, 0);
  assert.equal(r.$('replay-status').textContent, 'match-1.jsonl: not a version 3 match log');
  assert.equal(r.$('replay-status').dataset.ok, 'false');
});
