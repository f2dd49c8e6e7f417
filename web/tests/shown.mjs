// What the page shows, read as a user reads it (the scoreboard's, the teams panel's and the robots
// table's text, the field's pixels), and what it should show for a state record, written out
// here from docs/protocol.md rather than taken from the viewer's modules.

import assert from 'node:assert/strict';
import { isDeepStrictEqual } from 'node:util';

/**
 * Everything the page shows of one state frame, read in one go so that it is one frame's: the
 * texts, the team colours (style.css), and the field canvas's pixels (RGBA) on a ring inside each
 * robot of the robots table and at spots of the field at least `clear` m from every robot and
 * the ball. `field` is the match's (docs/protocol.md), `robotRadius` its robots' radius (m).
 *
 * The field's geometry is the protocol's, not the page's code: metres from the centre spot, x to
 * the right and y up, the canvas showing `margin` beyond the lines; a robot's ring is at 0.78 of
 * its radius, clear of its number.
 */
export function readPage(page, field, robotRadius, clear = 0.6) {
  return page.evaluate(({ field, robotRadius, clear }) => {
    const text = (sel) => document.querySelector(sel).textContent;
    const canvas = document.getElementById('field');
    const ctx = canvas.getContext('2d');
    const extentX = field.length / 2 + field.margin;
    const extentY = field.width / 2 + field.margin;
    const scale = canvas.width / (2 * extentX); // device pixels per metre
    const at = (x, y) => [(x + extentX) * scale, (extentY - y) * scale];
    const pixel = ([x, y]) => [...ctx.getImageData(Math.round(x), Math.round(y), 1, 1).data];
    const robots = [...document.querySelectorAll('#robots-table tbody tr')].map(
      (tr) => [...tr.children].map((td) => td.textContent));
    const ball = [text('#ball-row .bx'), text('#ball-row .by')];
    const ringPixels = robots.map((row) => {
      const [cx, cy] = at(Number(row[5]), Number(row[6]));
      const r = 0.78 * robotRadius * scale;
      return Array.from({ length: 12 }, (_, i) => pixel(
        [cx + r * Math.cos((i * Math.PI) / 6), cy + r * Math.sin((i * Math.PI) / 6)]));
    });
    const busy = [...robots.map((row) => [Number(row[5]), Number(row[6])]), ball.map(Number)];
    const empty = [];
    for (let x = -field.length / 2 + 0.25; x < field.length / 2 - 0.2; x += 0.25) {
      for (let y = -field.width / 2 + 0.25; y < field.width / 2 - 0.2; y += 0.25) {
        if (busy.every(([bx, by]) => Math.hypot(bx - x, by - y) > clear)) {
          empty.push({ x, y, pixel: pixel(at(x, y)) });
        }
      }
    }
    const css = getComputedStyle(document.documentElement);
    return {
      scoreboard: {
        score: text('#score-value'), half: text('#score-half'), clock: text('#score-clock'),
        phase: text('#score-phase'),
      },
      robots,
      ball,
      teams: [...document.querySelectorAll('#teams .team-card')].map((card) => {
        const entries = {};
        for (const dt of card.querySelectorAll('dt')) {
          entries[dt.textContent] = dt.nextElementSibling.innerText.replace(/\s+/g, ' ').trim();
        }
        return entries;
      }),
      colours: [css.getPropertyValue('--home').trim(), css.getPropertyValue('--away').trim()],
      ringPixels,
      empty,
    };
  }, { field, robotRadius, clear });
}

const PHASES = {
  kickoff: 'kickoff', playing: 'playing', goal_scored: 'goal!', half_time: 'halftime',
  timeout: 'timeout', full_time: 'full time',
};

/** mm:ss of seconds, rounded up (docs: the clock shows 00:01 until the last second is gone). */
const mmss = (seconds) => {
  const s = Math.max(0, Math.ceil(seconds - 1e-6));
  return `${String(Math.floor(s / 60)).padStart(2, '0')}:${String(s % 60).padStart(2, '0')}`;
};

/** What the page should show for state record `f`: the texts readPage reads. */
export function expectedText(f) {
  const pause = f.phase !== 'playing' && f.pause_left > 0 ? ` ${mmss(f.pause_left)}` : '';
  return {
    scoreboard: {
      score: `${f.score[0]} : ${f.score[1]}`, half: f.half === 2 ? '2nd half' : '1st half',
      clock: mmss(f.half_left), phase: PHASES[f.phase] + pause,
    },
    robots: f.robots.map((r) => [r.team === 0 ? 'home' : 'away', String(r.number), r.role ?? '',
      r.play ?? '', r.action ?? '', r.pose[0].toFixed(2), r.pose[1].toFixed(2), r.active ? 'yes' : 'no']),
    ball: [f.ball[0].toFixed(2), f.ball[1].toFixed(2)],
    teams: [0, 1].map((team) => {
      const t = f.teams.find((x) => x.team === team);
      const robots = f.robots.filter((r) => r.team === team);
      const n = t.network;
      const lost = n.lost + n.blacked_out + n.overflowed;
      const copies = n.delivered + lost;
      const since = n.last_delivery === null ? f.t : f.t - n.last_delivery;
      return {
        play: t.play ?? 'none',
        leader: t.leader === null ? 'none' : `#${t.leader}`,
        fallback: t.fallback.length ? t.fallback.map((x) => `#${x}`).join(', ') : 'none',
        'on field': `${robots.filter((r) => r.active).length} of ${robots.length}`,
        timeout: t.timeout_used ? 'used' : 'available',
        // The level's thresholds are teams.js radio()'s, unit-tested there: only its figures here.
        network: `${(100 * (copies ? lost / copies : 0)).toFixed(1)} % of ${copies} ` +
          `latency ${(1000 * n.mean_latency).toFixed(0)} ms last heard ${since.toFixed(2)} s ago`,
      };
    }),
  };
}

/** The part of readPage's teams entries expectedText predicts (the scheme comes from `match`). */
export function comparable(seen) {
  return {
    scoreboard: seen.scoreboard, robots: seen.robots, ball: seen.ball,
    teams: seen.teams.map((t) => ({
      play: t.play, leader: t.leader, fallback: t.fallback, 'on field': t['on field'],
      timeout: t.timeout, network: (t.network || '').replace(/^(good|degraded|bad) loss /, ''),
    })),
  };
}

/** Whether the texts the page shows are those of state record `f`. */
export const shows = (seen, f) => isDeepStrictEqual(comparable(seen), expectedText(f));

/** Parses a CSS colour `#rrggbb` into [r, g, b]. */
function rgb(hex) {
  const m = /^#([0-9a-f]{2})([0-9a-f]{2})([0-9a-f]{2})$/i.exec(hex.trim());
  assert.ok(m, `a #rrggbb colour: ${hex}`);
  return [1, 2, 3].map((i) => parseInt(m[i], 16));
}

/** Whether pixel `p` (RGBA) is colour `c` ([r, g, b]), opaque, give or take antialiasing. */
export const isColour = (p, c) => p[3] === 255 && c.every((v, i) => Math.abs(p[i] - v) <= 12);

/**
 * Asserts that the field shows what frame `f` (the frame `seen` was matched to) puts on it: each
 * robot on the field drawn in its team's colour where its pose is, and no team's colour at the
 * spots clear of every robot.
 */
export function assertFieldDrawn(seen, f) {
  const colours = seen.colours.map(rgb);
  f.robots.forEach((r, i) => {
    if (!r.active) return; // drawn faded: its colour blends with the grass
    const hits = seen.ringPixels[i].filter((p) => isColour(p, colours[r.team])).length;
    assert.ok(hits >= 6, `${r.team === 0 ? 'home' : 'away'} #${r.number} at (${r.pose[0].toFixed(2)}, ` +
      `${r.pose[1].toFixed(2)}) is drawn in its team's colour: ${hits} of 12 pixels around it`);
  });
  assert.ok(seen.empty.length >= 10, `spots clear of every robot: ${seen.empty.length}`);
  for (const spot of seen.empty) {
    assert.ok(colours.every((c) => !isColour(spot.pixel, c)),
      `no robot is drawn at (${spot.x}, ${spot.y}), where none is: ${spot.pixel}`);
  }
}
