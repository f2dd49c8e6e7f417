// The teams panel's radio figures (web/teams.js radio), from a state record's `teams[].network`
// (docs/log.md): every copy lost, the share lost, the time since the last delivery, the health.

import assert from 'node:assert/strict';
import test from 'node:test';

import { radio } from '../../teams.js';
import { stateRecord } from './figures.mjs';

const close = (actual, expected, what) =>
  assert.ok(Math.abs(actual - expected) < 1e-9, `${what}: ${actual}, expected ${expected}`);

test('lost copies are those lost at random, to an outage and to a full radio', () => {
  const rec = stateRecord();
  const home = radio(rec.teams[0].network, rec.t);
  assert.equal(home.lost, 5 + 3 + 1);
  assert.equal(home.copies, 812 + 9);
  close(home.loss, 9 / 821, 'the share lost');
  close(home.latency, 0.05, 'the mean latency');
  close(home.since, 61.25 - 61.21, 's since the last delivery');
  assert.equal(home.level, 'good');
});

test('a team whose radio delivered nothing yet has been silent since the kickoff', () => {
  const rec = stateRecord();
  const away = radio(rec.teams[1].network, rec.t);
  assert.equal(away.copies, 0);
  assert.equal(away.loss, 0);
  assert.equal(away.since, 61.25, 'all of the match time');
  assert.equal(away.level, 'bad');
  assert.equal(radio(rec.teams[1].network, 0).level, 'good', 'at the kickoff nothing is late');
});

test('loss, latency and silence degrade the health as a coach must notice', () => {
  const net = (extra) => ({
    sent: 10, rate_capped: 0, delivered: 100, lost: 0, blacked_out: 0, overflowed: 0,
    mean_latency: 0.05, last_delivery: 10, ...extra,
  });
  assert.equal(radio(net({}), 10.1).level, 'good');
  assert.equal(radio(net({ blacked_out: 20 }), 10.1).level, 'degraded', '17 % lost to an outage');
  assert.equal(radio(net({ overflowed: 100 }), 10.1).level, 'bad', 'half lost to a full radio');
  assert.equal(radio(net({ mean_latency: 0.3 }), 10.1).level, 'degraded');
  assert.equal(radio(net({}), 10.7).level, 'degraded', '0.7 s without a delivery');
  assert.equal(radio(net({}), 11.2).level, 'bad', 'past COMM_TIMEOUT');
  assert.equal(radio(null, 10).level, 'unknown');
});
