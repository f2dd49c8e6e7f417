// The scoreboard's text (web/scoreboard.js): team names from the playbooks, and from a state
// record (docs/log.md) the score, half, the half's clock, and the phase with how long a stoppage
// lasts.

import assert from 'node:assert/strict';
import test from 'node:test';

import { Scoreboard } from '../../scoreboard.js';

/** A Scoreboard on stand-in elements that keep only their text and data attributes. */
function board() {
  const elements = new Map();
  const root = {
    querySelector: (selector) => {
      if (!elements.has(selector)) elements.set(selector, { textContent: '', dataset: {} });
      return elements.get(selector);
    },
  };
  const text = (id) => root.querySelector(`#score-${id}`).textContent;
  return { scoreboard: new Scoreboard(root), text, root };
}

test('the teams are named after their playbooks', () => {
  const { scoreboard, text } = board();
  scoreboard.setTeams([{ team: 1, playbook: 'clockwork_orange_2002.play' }]);
  assert.equal(text('home-name'), 'home');
  assert.equal(text('away-name'), 'away · clockwork_orange_2002');
});

test('a frame shows its score, half, the half\'s clock and its phase', () => {
  const { scoreboard, text, root } = board();
  scoreboard.update({ score: [2, 1], half: 2, half_left: 61.5, phase: 'goal_scored' });
  assert.equal(text('value'), '2 : 1');
  assert.equal(text('half'), '2nd half');
  assert.equal(text('clock'), '01:02');
  assert.equal(text('phase'), 'goal!');
  assert.equal(root.querySelector('#score-phase').dataset.phase, 'goal_scored');
  scoreboard.update({ score: [0, 0], half: 1, half_left: 600, phase: 'playing' });
  assert.equal(text('half'), '1st half');
  assert.equal(text('phase'), 'playing');
});

test('a stoppage says how long it lasts, and play says nothing of it', () => {
  const { scoreboard, text } = board();
  scoreboard.update({ half: 1, phase: 'timeout', pause_left: 29.2 });
  assert.equal(text('phase'), 'timeout 00:30');
  scoreboard.update({ half: 1, phase: 'playing', pause_left: 3 });
  assert.equal(text('phase'), 'playing');
});
