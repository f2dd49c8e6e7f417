// A team's adaptive play weights over match time (ADAPT, docs/language.md): the history the
// teams panel plots, one sparkline per play, from the state records' `teams[].adaptation` and
// the `outcome` events (docs/log.md; live and replayed alike).
//
// A history keeps a point only when a team's weights or its frozen flag change, so a whole
// match costs one point per outcome and coach call, not one per state record.

const SVG = 'http://www.w3.org/2000/svg';

// The sparkline's coordinates; the page stretches its width to the card's (style.css), so its
// strokes do not scale and an outcome is a vertical tick, which stays one when stretched.
export const PLOT_WIDTH = 120;
export const PLOT_HEIGHT = 22;

export class WeightsHistory {
  constructor() {
    this.reset();
  }

  reset() {
    // Per team: points {t, weights, frozen} in time order, and the outcomes {t, play, outcome,
    // reward, weights} of its ADAPT playbook's leader.
    this.points = [[], []];
    this.outcomes = [[], []];
    this.lastT = -Infinity;
  }

  /** A state record: a point for each team whose adaptation changed since its last point. */
  addState(frame) {
    if (!frame || typeof frame.t !== 'number') return;
    // A match that starts again (a restarted server) starts a new history.
    if (frame.t < this.lastT) this.reset();
    this.lastT = frame.t;
    for (const team of frame.teams || []) {
      const a = team.adaptation;
      const points = this.points[team.team];
      if (!a || !Array.isArray(a.weights) || !points) continue;
      const last = points[points.length - 1];
      if (last && last.frozen === a.frozen && sameWeights(last.weights, a.weights)) continue;
      points.push({ t: frame.t, weights: a.weights.slice(), frozen: a.frozen });
    }
  }

  /** An event record: an `outcome` of an adapting team is kept, to be marked on its play's line. */
  addEvent(e) {
    if (!e || e.event !== 'outcome' || !Array.isArray(e.weights) || !e.weights.length) return;
    const outcomes = this.outcomes[e.team];
    if (outcomes) outcomes.push({ t: e.t, play: e.play, outcome: e.outcome, reward: e.reward });
  }

  /** A replayed log's records, all at once: views then take what lies up to the slider. */
  static fromLog(frames, events) {
    const history = new WeightsHistory();
    for (const f of frames) history.addState(f);
    for (const e of events) history.addEvent(e);
    return history;
  }

  /** Team `team`'s points and outcomes at or before match time `t`. */
  upTo(team, t) {
    const before = (x) => x.t <= t;
    return {
      points: (this.points[team] || []).filter(before),
      outcomes: (this.outcomes[team] || []).filter(before),
    };
  }
}

function sameWeights(a, b) {
  return a.length === b.length && a.every((w, i) => w === b[i]);
}

/** A weight as the panel writes it: at most 3 decimals, no trailing zeros ("1.5", "0.05"). */
export function weightText(w) {
  return typeof w === 'number' && Number.isFinite(w) ? String(Number(w.toFixed(3))) : '–';
}

/**
 * The x-axis's extent at match time `t`: whole minutes, so that the lines stand still between
 * outcomes (the panel is rebuilt only when what it shows changes) and grow a pixel at a time.
 */
export function timeExtent(t) {
  return Math.max(60, Math.ceil(t / 60) * 60);
}

function svg(tag, attrs) {
  const node = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, String(v));
  return node;
}

const round = (v) => Math.round(v * 10) / 10;

/**
 * The step line of play `index`'s weight from `points` (WeightsHistory.upTo) to match time `t`,
 * x over [0, timeExtent(t)], y over [0, `top`] (the team's largest weight, shared by its plays
 * so that their lines compare), as the `points` attribute of an SVG polyline.
 */
export function stepLine(points, index, t, top) {
  const extent = timeExtent(t);
  const x = (time) => round((Math.min(time, extent) / extent) * PLOT_WIDTH);
  const y = (w) => round(PLOT_HEIGHT - 1 - (top > 0 ? w / top : 0) * (PLOT_HEIGHT - 2));
  const out = [];
  points.forEach((p, i) => {
    const w = p.weights[index];
    if (i > 0) out.push(`${x(p.t)},${y(points[i - 1].weights[index])}`);
    out.push(`${x(p.t)},${y(w)}`);
  });
  if (points.length) out.push(`${x(t)},${y(points[points.length - 1].weights[index])}`);
  return { line: out.join(' '), x, y };
}

/**
 * The plot of one team: a row per play (its name, a sparkline of its weight over match time
 * with a tick at each of its outcomes, green for a reward above 0 and red below, and its current
 * weight), and "frozen" while the coach froze the weights. `adaptation` is the frame's
 * `teams[].adaptation`, `plays` the match's names, `history` WeightsHistory.upTo's.
 */
export function weightsPlot(adaptation, plays, history, t, el) {
  const { points, outcomes } = history;
  const shown = points.length ? points : [{ t, weights: adaptation.weights }];
  const top = Math.max(...shown.flatMap((p) => p.weights), 0);
  const rows = adaptation.weights.map((w, i) => {
    const play = plays[i] ?? `play ${i + 1}`;
    const { line, x, y } = stepLine(shown, i, t, top);
    const plot = svg('svg', {
      class: 'spark', viewBox: `0 0 ${PLOT_WIDTH} ${PLOT_HEIGHT}`, preserveAspectRatio: 'none',
      role: 'img',
      'aria-label': `weight of ${play} over match time`,
    });
    plot.append(svg('polyline', { points: line, class: 'weight-line' }));
    for (const o of outcomes) {
      if (o.play !== play) continue;
      // At the weight after the outcome: the line's step at that time.
      const after = shown.findLast((p) => p.t <= o.t) || shown[0];
      const at = y(after.weights[i]);
      plot.append(svg('line', {
        class: 'outcome-mark', x1: x(o.t), x2: x(o.t), y1: Math.max(0, at - 4),
        y2: Math.min(PLOT_HEIGHT, at + 4),
        'data-reward': o.reward > 0 ? 'positive' : o.reward < 0 ? 'negative' : 'zero',
        'data-outcome': o.outcome,
      }));
    }
    return el('li', { class: 'weight-row', 'data-play': play },
      el('span', { class: 'weight-play', text: play }),
      plot,
      el('span', { class: 'weight-now mono', 'data-weight': String(w), text: weightText(w) }));
  });
  return el('div', { class: 'adaptation', 'data-frozen': String(Boolean(adaptation.frozen)) },
    el('div', { class: 'adaptation-head' }, `weights (v${adaptation.version})`,
      adaptation.frozen ? el('span', { class: 'frozen-mark', text: 'frozen' }) : null),
    el('ul', { class: 'weights-plot' }, ...rows));
}
