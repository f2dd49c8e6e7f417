// The role timeline, after Fig. 1 of Spaan, Vlassis & Groen: x is match time (the last 60 s),
// and per team a band for the team's play above one lane per robot, in which each role held is a
// coloured segment; at the bottom a line shows which robot has the ball (model.js possessionOf:
// derived from which robot is within reach of the ball; no line where nobody or both teams are).
//
// The timeline draws Samples (one per state record, reduced to what it needs). The live view
// keeps the last WINDOW_S + a little in a History; a replay builds the samples of the whole log
// once and shows the window that ends at the slider's time.

import { colourFor, el, possessionOf, teamColour } from './model.js';

export const WINDOW_S = 60;
// A gap between two frames longer than this is a lost connection or a seek, not a segment.
const MAX_GAP_S = 1.5;

/** One state record as the timeline needs it; `t` is its match time. */
export function sample(frame, look) {
  return {
    t: frame.t,
    phase: frame.phase,
    plays: [0, 1].map((team) => {
      const t = (frame.teams || []).find((x) => x.team === team);
      return t ? t.play : null;
    }),
    robots: (frame.robots || []).map((r) => ({
      team: r.team, number: r.number, active: r.active, role: r.active ? r.role : null,
    })),
    possession: possessionOf(frame, look),
  };
}

/** The live samples: time ordered, trimmed to the window. */
export class History {
  constructor() {
    this.samples = [];
  }

  push(s) {
    const last = this.samples[this.samples.length - 1];
    // Match time going backwards means a new match (the server was restarted): start afresh.
    if (last && s.t < last.t) this.samples = [];
    this.samples.push(s);
    const cutoff = s.t - WINDOW_S - 5;
    let drop = 0;
    while (drop < this.samples.length && this.samples[drop].t < cutoff) drop++;
    if (drop > 0) this.samples.splice(0, drop);
  }
}

/**
 * The samples the window that ends at `now` shows: from the last one at or before the window's
 * start, so the first segment reaches the left edge, to the last at or before `now`.
 */
export function visibleSamples(samples, now) {
  const t0 = now - WINDOW_S;
  let first = 0;
  while (first + 1 < samples.length && samples[first + 1].t <= t0) first++;
  let end = samples.length;
  while (end > 0 && samples[end - 1].t > now) end--;
  return samples.slice(first, end);
}

/**
 * The segments a lane draws: runs of equal `value(sample)` over the visible samples `vis`, each
 * {v, start, stop} from a sample's time to the next one's (the last to `now`). Nothing is drawn
 * over a gap of more than MAX_GAP_S between two samples.
 */
export function runsOf(vis, now, value) {
  const out = [];
  for (let i = 0; i < vis.length; i++) {
    const v = value(vis[i]);
    const start = vis[i].t;
    const stop = i + 1 < vis.length ? vis[i + 1].t : now;
    if (stop - start > MAX_GAP_S && i + 1 < vis.length) continue;
    const prev = out[out.length - 1];
    if (prev && prev.v === v && Math.abs(prev.stop - start) < 1e-9) prev.stop = stop;
    else out.push({ v, start, stop });
  }
  return out;
}

const LABEL_W = 118; // CSS px for the lane names at the left
const BAND_H = 18;
const LANE_H = 15;
const GAP_H = 8;
const AXIS_H = 18;

export class TimelineView {
  constructor(canvas, legend) {
    this.canvas = canvas;
    this.legend = legend;
    this.legendKey = '';
    new ResizeObserver(() => this.redraw()).observe(canvas.parentElement);
  }

  /** Draws the window of `samples` that ends at `now` (match seconds). */
  draw(samples, now) {
    this.samples = samples;
    this.now = now;
    this.redraw();
  }

  redraw() {
    const samples = this.samples || [];
    const teamSize = samples.length
      ? Math.max(1, ...[0, 1].map((t) => samples[samples.length - 1].robots.filter((r) => r.team === t).length))
      : 4;
    const cssW = this.canvas.parentElement.clientWidth || 800;
    const cssH = 2 * (BAND_H + teamSize * LANE_H + GAP_H) + LANE_H + AXIS_H + 4;
    const dpr = window.devicePixelRatio || 1;
    if (this.canvas.width !== Math.round(cssW * dpr) || this.canvas.height !== Math.round(cssH * dpr)) {
      this.canvas.width = Math.round(cssW * dpr);
      this.canvas.height = Math.round(cssH * dpr);
      this.canvas.style.height = `${cssH}px`;
    }
    const ctx = this.canvas.getContext('2d');
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, cssW, cssH);
    ctx.font = '11px system-ui, sans-serif';
    ctx.textBaseline = 'middle';

    const now = this.now ?? (samples.length ? samples[samples.length - 1].t : 0);
    const t0 = now - WINDOW_S;
    const plotW = cssW - LABEL_W - 6;
    const tx = (t) => LABEL_W + ((t - t0) / WINDOW_S) * plotW;

    const vis = visibleSamples(samples, now);
    const seen = { play: new Set(), role: new Set() }; // for the legend
    const runs = (value) => runsOf(vis, now, value);
    const segment = (y, h, run, colour, label) => {
      const x0 = Math.max(LABEL_W, tx(run.start));
      const x1 = Math.min(LABEL_W + plotW, tx(run.stop));
      if (x1 <= x0) return;
      ctx.fillStyle = colour;
      ctx.fillRect(x0, y, x1 - x0, h);
      if (label && ctx.measureText(label).width + 6 < x1 - x0) {
        ctx.fillStyle = '#fff';
        ctx.textAlign = 'left';
        ctx.fillText(label, x0 + 3, y + h / 2);
      }
    };
    const laneName = (y, h, text, colour) => {
      ctx.fillStyle = colour;
      ctx.textAlign = 'right';
      ctx.fillText(text, LABEL_W - 6, y + h / 2);
    };

    let y = 2;
    for (const team of [0, 1]) {
      const name = team === 0 ? 'home' : 'away';
      laneName(y, BAND_H, `${name} play`, teamColour(team));
      ctx.fillStyle = '#f1f2f4';
      ctx.fillRect(LABEL_W, y, plotW, BAND_H);
      for (const run of runs((s) => s.plays[team])) {
        if (!run.v) continue;
        seen.play.add(run.v);
        segment(y, BAND_H, run, colourFor('play', run.v), run.v);
      }
      y += BAND_H + 2;
      const numbers = vis.length ? vis[vis.length - 1].robots.filter((r) => r.team === team).map((r) => r.number) : [];
      for (const number of numbers) {
        laneName(y, LANE_H, `#${number}`, '#444');
        ctx.fillStyle = '#f7f8f9';
        ctx.fillRect(LABEL_W, y + 1, plotW, LANE_H - 2);
        const robotValue = (s) => {
          const r = s.robots.find((x) => x.team === team && x.number === number);
          if (!r) return null;
          return r.active ? (r.role || '') : '\u0000off';
        };
        for (const run of runs(robotValue)) {
          if (run.v === null) continue;
          if (run.v === '\u0000off') segment(y + 4, LANE_H - 8, run, '#c4c8cd', null);
          else if (run.v === '') segment(y + 1, LANE_H - 2, run, '#9aa0a6', '(no role)');
          else {
            seen.role.add(run.v);
            segment(y + 1, LANE_H - 2, run, colourFor('role', run.v), run.v);
          }
        }
        y += LANE_H;
      }
      y += GAP_H;
    }

    // Ball possession: a thick line in the team's colour, labelled with the robot's number.
    laneName(y, LANE_H, 'ball possession', '#444');
    ctx.strokeStyle = '#e2e4e8';
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.moveTo(LABEL_W, y + LANE_H / 2);
    ctx.lineTo(LABEL_W + plotW, y + LANE_H / 2);
    ctx.stroke();
    const key = (s) => (s.possession ? `${s.possession.team}:${s.possession.number}` : null);
    for (const run of runs(key)) {
      if (!run.v) continue;
      const [team, number] = run.v.split(':').map(Number);
      segment(y + 3, LANE_H - 6, run, teamColour(team), null);
      const x0 = Math.max(LABEL_W, tx(run.start));
      const x1 = Math.min(LABEL_W + plotW, tx(run.stop));
      if (x1 - x0 > 22) {
        ctx.fillStyle = teamColour(team);
        ctx.textAlign = 'left';
        ctx.fillText(`#${number}`, x0 + 2, y - 3);
      }
    }
    y += LANE_H;

    // The time axis: a tick every 10 s of match time.
    ctx.strokeStyle = '#888';
    ctx.fillStyle = '#555';
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    for (let t = Math.ceil(t0 / 10) * 10; t <= now + 1e-9; t += 10) {
      if (t < 0) continue;
      const x = tx(t);
      ctx.beginPath();
      ctx.moveTo(x, 2);
      ctx.lineTo(x, y + 3);
      ctx.globalAlpha = 0.25;
      ctx.stroke();
      ctx.globalAlpha = 1;
      ctx.fillText(`${t} s`, x, y + 4);
    }
    this.updateLegend(seen);
  }

  /** The legend: the plays and roles in the window, each in its colour. */
  updateLegend(seen) {
    const plays = [...seen.play].sort();
    const roles = [...seen.role].sort();
    const key = `${plays.join(',')}/${roles.join(',')}`;
    if (key === this.legendKey) return;
    this.legendKey = key;
    const item = (kind) => (name) => el('span', {},
      el('span', { class: 'swatch', style: `background:${colourFor(kind, name)}` }), name);
    this.legend.replaceChildren(
      el('strong', { text: 'Plays:' }), ...plays.map(item('play')),
      el('strong', { text: 'Roles:' }), ...roles.map(item('role')),
      el('span', {}, el('span', { class: 'swatch', style: 'background:#c4c8cd' }), 'off the field'));
  }
}
