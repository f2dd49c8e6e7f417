// One record shape for live and replayed matches (docs/protocol.md, docs/log.md): the server's
// `state` message is the log's state record with `seq` and `sent_at` added, so what the views
// make of a message and of the log's line is the same, with no conversion in between.

import assert from 'node:assert/strict';
import test from 'node:test';

import { possessionOf, profileLook } from '../../model.js';
import { Scoreboard } from '../../scoreboard.js';
import { Stats } from '../../tables.js';
import { radio } from '../../teams.js';
import { sample } from '../../timeline.js';
import { LEGGED, stateMessage, stateRecord } from './figures.mjs';

const look = profileLook('legged', LEGGED);

/** The scoreboard's texts after showing `frame`, on stand-in elements. */
function scoreboardText(frame) {
  const elements = new Map();
  const root = {
    querySelector: (selector) => {
      if (!elements.has(selector)) elements.set(selector, { textContent: '', dataset: {} });
      return elements.get(selector);
    },
  };
  new Scoreboard(root).update(frame);
  return Object.fromEntries([...elements].map(([id, e]) => [id, e.textContent]));
}

/** The tables' figures after two records 0.1 s apart, the robots' roles swapped in the second. */
function tableFigures(make) {
  const stats = new Stats();
  const first = make(stateRecord());
  const next = stateRecord();
  next.t += 0.1;
  next.robots[0].role = 'Striker';
  next.robots[1].role = 'Goalkeeper';
  // The role changes come as event records, the log's line and the live message's element alike.
  const roleChange = (t, from, to) =>
    ({ type: 'event', t, event: 'role_change', team: 0, number: 1, from, to, reason: 'broadcast' });
  stats.add(first);
  stats.add(roleChange(61.25, null, 'Goalkeeper'));
  stats.add(roleChange(61.3, 'Goalkeeper', 'Striker'));
  stats.add(make(next));
  return {
    played: stats.played, playSeconds: stats.playSeconds, roleSeconds: stats.roleSeconds,
    offSeconds: stats.offSeconds, changes: stats.changes, seconds: stats.seconds(),
  };
}

test('a live state message is the log record with seq and sent_at, and nothing else', () => {
  const message = stateMessage();
  const { seq, sent_at: sentAt, ...rest } = message;
  assert.equal(typeof seq, 'number');
  assert.equal(typeof sentAt, 'number');
  assert.deepEqual(rest, stateRecord());
});

test('the scoreboard shows a log record as it shows the live message', () => {
  const live = scoreboardText(stateMessage());
  assert.deepEqual(scoreboardText(stateRecord()), live);
  assert.equal(live['#score-value'], '1 : 0');
  assert.equal(live['#score-clock'], '08:59');
  assert.equal(live['#score-phase'], 'playing');
});

test('the timeline and possession take a log record as they take the live message', () => {
  assert.deepEqual(sample(stateRecord(), look), sample(stateMessage(), look));
  const s = sample(stateRecord(), look);
  assert.equal(s.t, 61.25);
  assert.deepEqual(s.plays, ['Balanced', 'Hold']);
  assert.deepEqual(s.robots.map((r) => r.role), ['Goalkeeper', 'Striker', 'Keeper', null]);
  assert.deepEqual(possessionOf(stateRecord(), look), { team: 0, number: 2 });
  assert.deepEqual(possessionOf(stateMessage(), look), { team: 0, number: 2 });
});

test('the tables count log records as they count live messages', () => {
  const replayed = tableFigures((rec) => rec);
  const live = tableFigures(stateMessage);
  assert.deepEqual(replayed, live);
  assert.ok(Math.abs(live.played - 0.1) < 1e-9, `seconds of play: ${live.played}`);
  assert.equal(live.changes.get('0:1'), 1);
  assert.ok(live.offSeconds.get('1:2') > 0, 'the penalised away robot is off the field');
});

test('the teams panel\'s radio figures are the same in a replay as live', () => {
  const rec = stateRecord();
  const message = stateMessage();
  for (const team of [0, 1]) {
    assert.deepEqual(radio(rec.teams[team].network, rec.t),
      radio(message.teams[team].network, message.t));
  }
  assert.equal(radio(rec.teams[0].network, rec.t).lost, 9, 'a replay has the radio figures');
});
