// Live tables of the match so far, computed in the viewer from the records it has seen (the
// server's `state` and `events` messages since connecting, or in a replay the log's records up to
// the slider's time: the same records, docs/log.md), by the rules of the match log's metrics
// (docs/log.md, "Metrics"), so the figures read like `huddle run`'s (a unit test holds them to
// `huddle run --json` on the same log):
//
// - Time per play (Spaan et al.'s Table 3): each state record stands for the match time until
//   the next one and counts only in phase `playing`; every active robot of a team gives an equal
//   share of it to the play it runs. (The middle-size profile's fixed goalkeeper, which the
//   metrics leave out, is counted: the protocol does not say which robot it is.)
// - Time per role per robot (Table 4), while on the field; `off` is time of play off the field.
// - Role changes, from the `role_change` events: a robot taking a role other than the last role
//   it held (taking none is not a change); the time between a robot's consecutive changes in the
//   same half on the play clock (the time of play counted above, at the event's time), mean and
//   sample standard deviation, per robot and pooled over the team (as the paper pooled its
//   robots), and switches per minute of match time.
//
// A gap of more than MAX_GAP_S between two state records (a lost connection) counts for nothing.

import { el } from './model.js';

const MAX_GAP_S = 1.5;

export class Stats {
  constructor() {
    this.reset();
  }

  reset() {
    this.prev = null;
    this.firstTime = null;
    this.played = 0;
    this.playSeconds = [new Map(), new Map()]; // team -> play -> s
    this.roleSeconds = new Map(); // "team:number" -> Map role -> s
    this.offSeconds = new Map(); // "team:number" -> s
    this.lastRole = new Map(); // "team:number" -> role
    this.lastChange = new Map(); // "team:number" -> {played, half}: the play clock at the last change
    this.between = new Map(); // "team:number" -> [s between consecutive changes]
    this.changes = new Map(); // "team:number" -> count
    this.logState = -1; // addLog: the last of the log's state records added
    this.logEvents = 0; // addLog: how many of its events were added
  }

  /** Adds a record, live or from a log: a state record, or an event record (`type` "event"). */
  add(record) {
    if (record.type === 'event') this.event(record);
    else this.state(record);
  }

  /**
   * Adds a log's records up to its state record `index` (replay.js `frames` and `events`, both
   * in time order), carrying on from the last call: each event after the last state record at or
   * before its time, as the metrics place it on the play clock.
   */
  addLog(frames, events, index) {
    for (let i = this.logState + 1; i <= index; i++) {
      this.state(frames[i]);
      const until = i + 1 < frames.length ? frames[i + 1].t : Infinity;
      while (this.logEvents < events.length && events[this.logEvents].t < until) {
        this.event(events[this.logEvents++]);
      }
    }
    this.logState = Math.max(this.logState, index);
  }

  state(frame) {
    if (this.prev && frame.t < this.prev.t) this.reset(); // a new match
    if (this.firstTime === null) this.firstTime = frame.t;
    const p = this.prev;
    if (p) {
      const dt = frame.t - p.t;
      if (dt > 0 && dt <= MAX_GAP_S && p.phase === 'playing') this.credit(p, dt);
    }
    this.prev = frame;
  }

  /** The play clock at match time `t` (not before the last state record) and its half. */
  clockAt(t) {
    const p = this.prev;
    if (!p) return { played: this.played, half: 1 };
    const since = t - p.t;
    const running = p.phase === 'playing' && since > 0 && since <= MAX_GAP_S;
    return { played: this.played + (running ? since : 0), half: p.half };
  }

  /** A role change is a robot's `role_change` to a role other than the last one it held. */
  event(e) {
    if (e.event !== 'role_change' || !e.to) return;
    const key = `${e.team}:${e.number}`;
    const last = this.lastRole.get(key);
    this.lastRole.set(key, e.to);
    if (last === undefined || last === e.to) return;
    const now = this.clockAt(e.t);
    const previous = this.lastChange.get(key);
    if (previous && previous.half === now.half) {
      if (!this.between.has(key)) this.between.set(key, []);
      this.between.get(key).push(now.played - previous.played);
    }
    this.lastChange.set(key, now);
    this.changes.set(key, (this.changes.get(key) || 0) + 1);
  }

  /** Gives the `dt` seconds after frame `f` to what it shows. */
  credit(f, dt) {
    this.played += dt;
    for (const team of [0, 1]) {
      const active = (f.robots || []).filter((r) => r.team === team && r.active);
      for (const r of active) {
        const play = r.play || '(none)';
        const m = this.playSeconds[team];
        m.set(play, (m.get(play) || 0) + dt / active.length);
      }
    }
    for (const r of f.robots || []) {
      const key = `${r.team}:${r.number}`;
      if (!r.active) {
        this.offSeconds.set(key, (this.offSeconds.get(key) || 0) + dt);
        continue;
      }
      if (!this.roleSeconds.has(key)) this.roleSeconds.set(key, new Map());
      const m = this.roleSeconds.get(key);
      const role = r.role || '(none)';
      m.set(role, (m.get(role) || 0) + dt);
    }
  }

  /** The robots of `team` seen so far, by number. */
  robots(team) {
    const f = this.prev;
    return f ? (f.robots || []).filter((r) => r.team === team).map((r) => r.number).sort((a, b) => a - b) : [];
  }

  seconds() {
    return this.prev && this.firstTime !== null ? this.prev.t - this.firstTime : 0;
  }
}

function meanStd(xs) {
  if (xs.length === 0) return { mean: null, std: null };
  const mean = xs.reduce((a, b) => a + b, 0) / xs.length;
  if (xs.length < 2) return { mean, std: null };
  const v = xs.reduce((a, b) => a + (b - mean) ** 2, 0) / (xs.length - 1);
  return { mean, std: Math.sqrt(v) };
}

const fmt = (x, digits = 1) => (x === null || x === undefined ? '–' : x.toFixed(digits));

export class TablesView {
  constructor(root, scope) {
    this.root = root;
    this.scope = scope;
  }

  /** Renders `stats`; `scopeText` says what the figures cover. */
  render(stats, scopeText) {
    this.scope.textContent = `${scopeText}: ${fmt(stats.played)} s of play`;
    const columns = [0, 1].map((team) => this.team(stats, team));
    this.root.replaceChildren(...columns);
  }

  team(stats, team) {
    const name = team === 0 ? 'home' : 'away';
    const numbers = stats.robots(team);

    // Time per play, heaviest first.
    const plays = [...stats.playSeconds[team].entries()].sort((a, b) => b[1] - a[1]);
    const playTotal = plays.reduce((a, [, s]) => a + s, 0);
    const playTable = el('table', { class: 'time-per-play', 'data-team': team },
      el('caption', { class: 'sr-only', text: `${name}: time per play` }),
      el('thead', {}, el('tr', {}, el('th', { text: 'play' }), el('th', { text: 's' }), el('th', { text: '%' }))),
      el('tbody', {}, plays.length ? plays.map(([play, s]) => el('tr', { 'data-play': play },
        el('td', { text: play }), el('td', { text: fmt(s) }),
        el('td', { text: fmt(playTotal > 0 ? (100 * s) / playTotal : 0, 0) })))
        : el('tr', {}, el('td', { colspan: 3, text: 'no play seen yet' }))));

    // Time per role per robot: a row per role seen in the team, a column per robot (a team has
    // a handful of robots but a playbook may have a dozen roles, so this way it fits).
    const roles = new Set();
    for (const n of numbers) for (const role of (stats.roleSeconds.get(`${team}:${n}`) || new Map()).keys()) roles.add(role);
    const roleList = [...roles].sort();
    const perRobot = numbers.map((n) => stats.roleSeconds.get(`${team}:${n}`) || new Map());
    const roleTable = el('table', { class: 'time-per-role', 'data-team': team },
      el('caption', { class: 'sr-only', text: `${name}: time per role per robot (s)` }),
      el('thead', {}, el('tr', {}, el('th', { text: 'role' }), numbers.map((n) => el('th', { text: `#${n}` })))),
      el('tbody', {},
        roleList.map((role) => el('tr', { 'data-role': role }, el('td', { text: role }),
          perRobot.map((m) => el('td', { text: m.has(role) ? fmt(m.get(role)) : '' })))),
        el('tr', { class: 'off' }, el('td', { text: 'off the field' }),
          numbers.map((n) => el('td', { text: fmt(stats.offSeconds.get(`${team}:${n}`) || 0) })))));

    // Role changes and the time between them.
    const pooled = [];
    let totalChanges = 0;
    const changeRows = numbers.map((n) => {
      const key = `${team}:${n}`;
      const xs = stats.between.get(key) || [];
      pooled.push(...xs);
      const c = stats.changes.get(key) || 0;
      totalChanges += c;
      const { mean, std } = meanStd(xs);
      return el('tr', {}, el('td', { text: `#${n}` }), el('td', { text: c }),
        el('td', { text: fmt(mean, 2) }), el('td', { text: fmt(std, 2) }));
    });
    const all = meanStd(pooled);
    const minutes = stats.seconds() / 60;
    const changeTable = el('table', { class: 'role-changes', 'data-team': team },
      el('caption', { class: 'sr-only', text: `${name}: role changes` }),
      el('thead', {}, el('tr', {}, el('th', { text: 'robot' }), el('th', { text: 'changes' }),
        el('th', { text: 'mean between (s)' }), el('th', { text: 'std (s)' }))),
      el('tbody', {}, changeRows,
        el('tr', { class: 'pooled' }, el('td', { text: 'team' }), el('td', { text: totalChanges }),
          el('td', { text: fmt(all.mean, 2) }), el('td', { text: fmt(all.std, 2) }))));

    return el('div', { class: 'team-tables', 'data-team': team },
      el('h3', { class: name, text: `${name}: time per play` }), playTable,
      el('h3', { class: name, text: `${name}: time per role per robot (s)` }), roleTable,
      el('h3', { class: name,
        text: `${name}: role changes (${minutes > 0 ? fmt(totalChanges / minutes, 2) : '–'} per minute)` }),
      changeTable);
  }
}
