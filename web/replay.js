// Replay of a recorded match: lists the server's logs (/api/logs), loads one (JSON Lines,
// docs/log.md) and plays its state records back on the same field, with a time slider, play and
// pause, and a speed. The log's state and event records are the very objects the server sends
// live (its `state` message is the record with `seq` and `sent_at` added, and its `events`
// message carries the event records: docs/protocol.md), so they go to the views as they were
// read, with no conversion. The slider shows the last state record at or before its time
// (records come 10 times a second by default, close enough to scrub by) and the events up to it.

import { el } from './model.js';

// The log version whose records are the protocol's (docs/log.md, "Versions").
const LOG_VERSION = 3;

/**
 * The match object of a log's header, shaped as the protocol's (hello's `match`) so the views
 * take it as they take the live one: per team its playbook, scheme, plays, roles and, when the
 * header carries them (docs/log.md; older logs do not), the roles' regions. Those are the
 * regions of the playbooks the match started with: see Replay.matchAt.
 */
export function matchFromHeader(header) {
  return {
    profile: header.profile,
    teams: (header.teams || []).map((t) => ({
      team: t.team, playbook: t.name, scheme: t.scheme, plays: t.plays, roles: t.roles,
      ...(Array.isArray(t.regions) ? { regions: t.regions } : {}),
    })),
  };
}

export class Replay extends EventTarget {
  constructor(doc = document) {
    super();
    this.$ = (id) => doc.getElementById(id);
    this.header = null;
    this.match = null; // matchFromHeader(header)
    this.replaced = []; // {team, t} of each accepted playbook upload, in time order
    this.matches = []; // matchAt's objects, one per number of uploads before the time
    this.frames = []; // the log's state records, in time order
    this.events = []; // its event records, in time order
    this.name = null;
    this.t = 0;
    this.playing = false;
    this.lastTick = null;
    this.$('replay-refresh').addEventListener('click', () => this.refresh());
    this.$('replay-load').addEventListener('click', () => {
      const name = this.$('replay-logs').value;
      if (name) this.load(name);
    });
    this.$('replay-play').addEventListener('click', () => (this.playing ? this.pause() : this.play()));
    this.$('replay-slider').addEventListener('input', (e) => {
      this.pause();
      this.seek(Number(e.target.value));
    });
  }

  get loaded() {
    return this.frames.length > 0;
  }

  status(text, ok) {
    const s = this.$('replay-status');
    s.textContent = text;
    if (ok === undefined) delete s.dataset.ok;
    else s.dataset.ok = String(ok);
  }

  async refresh() {
    try {
      const res = await fetch('/api/logs');
      if (!res.ok) throw new Error(`HTTP ${res.status}`);
      const body = await res.json();
      const logs = (body.logs || []).slice().sort((a, b) => (a.name < b.name ? 1 : -1));
      const select = this.$('replay-logs');
      const keep = select.value;
      select.replaceChildren(...logs.map((l) => el('option', {
        value: l.name, text: `${l.name} (${formatBytes(l.bytes)})`,
      })));
      if (logs.some((l) => l.name === keep)) select.value = keep;
      this.status(logs.length ? `${logs.length} recorded match(es)` : 'no recorded matches yet');
    } catch (err) {
      this.status(`could not list the logs: ${err.message}`, false);
    }
  }

  async load(name) {
    this.pause();
    this.status(`loading ${name}…`);
    let text;
    try {
      const res = await fetch(`/api/logs/${encodeURIComponent(name)}`);
      if (!res.ok) throw new Error(`HTTP ${res.status}`);
      text = await res.text();
    } catch (err) {
      this.status(`could not load ${name}: ${err.message}`, false);
      return;
    }
    let header = null;
    const frames = [];
    const events = [];
    let end = null;
    const lines = text.split('\n');
    for (let i = 0; i < lines.length; i++) {
      const line = lines[i].trim();
      if (!line) continue;
      let rec;
      try {
        rec = JSON.parse(line);
      } catch {
        // A log cut off mid-line (a match still being written) still reads up to there.
        if (i >= lines.length - 2) break;
        this.status(`${name}: line ${i + 1} is not JSON`, false);
        return;
      }
      if (rec.type === 'header') header = rec;
      else if (rec.type === 'state') frames.push(rec);
      else if (rec.type === 'event') events.push(rec);
      else if (rec.type === 'end') end = rec;
    }
    if (!header || header.log_version !== LOG_VERSION) {
      this.status(`${name}: not a version ${LOG_VERSION} match log`, false);
      return;
    }
    if (frames.length === 0) {
      this.status(`${name}: no state records`, false);
      return;
    }
    this.header = header;
    this.match = matchFromHeader(header);
    this.replaced = events
      .filter((e) => e.event === 'coach' && e.action === 'replace_playbook' && e.accepted)
      .map((e) => ({ team: e.team, t: e.t }));
    this.matches = [this.match];
    this.frames = frames;
    this.events = events;
    this.name = name;
    const last = frames[frames.length - 1].t;
    const slider = this.$('replay-slider');
    slider.min = String(frames[0].t);
    slider.max = String(last);
    slider.step = String(1 / (header.state_rate || 10));
    slider.disabled = false;
    this.$('replay-play').disabled = false;
    const ending = end ? `, final score ${end.score.join(':')}` : ' (no end record: cut off)';
    this.status(`${name}: ${frames.length} states, ${events.length} events, ` +
      `${last.toFixed(1)} s${ending}`, true);
    this.dispatchEvent(new CustomEvent('loaded', { detail: { header, name, match: this.match } }));
    this.seek(frames[0].t);
  }

  /**
   * The match as the field should take it at match time `t`: the header's, but without the
   * regions of a team whose coach uploaded a playbook at or before `t`. The log names and hashes
   * the new playbook (a `coach` event) but does not carry its roles' regions, and the header's
   * would be the old playbook's. The same object for the same uploads, so a caller can compare.
   */
  matchAt(t) {
    let k = 0;
    while (k < this.replaced.length && this.replaced[k].t <= t) k++;
    if (!this.matches[k]) {
      const gone = new Set(this.replaced.slice(0, k).map((r) => r.team));
      this.matches[k] = {
        ...this.match,
        teams: this.match.teams.map((team) => {
          if (!gone.has(team.team)) return team;
          const without = { ...team };
          delete without.regions;
          return without;
        }),
      };
    }
    return this.matches[k];
  }

  /** The index of the last frame at or before `t` (binary search; frames are time ordered). */
  indexAt(t) {
    let lo = 0;
    let hi = this.frames.length - 1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (this.frames[mid].t <= t) lo = mid;
      else hi = mid - 1;
    }
    return lo;
  }

  /** How many of the log's events happened at or before `t` (binary search, as indexAt). */
  eventCountAt(t) {
    let lo = 0;
    let hi = this.events.length;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (this.events[mid].t <= t) lo = mid + 1;
      else hi = mid;
    }
    return lo;
  }

  seek(t) {
    if (!this.loaded) return;
    const last = this.frames[this.frames.length - 1].t;
    this.t = Math.min(Math.max(t, this.frames[0].t), last);
    const slider = this.$('replay-slider');
    if (Number(slider.value) !== this.t) slider.value = String(this.t);
    this.$('replay-time').textContent = `${this.t.toFixed(1)} / ${last.toFixed(1)} s`;
    const index = this.indexAt(this.t);
    const frame = this.frames[index];
    this.dispatchEvent(new CustomEvent('frame', { detail: { frame, index, t: this.t } }));
  }

  play() {
    if (!this.loaded) return;
    if (this.t >= this.frames[this.frames.length - 1].t) this.seek(this.frames[0].t);
    this.playing = true;
    this.$('replay-play').textContent = 'Pause';
    this.lastTick = performance.now();
    const step = (now) => {
      if (!this.playing) return;
      const speed = Number(this.$('replay-speed').value) || 1;
      this.seek(this.t + ((now - this.lastTick) / 1000) * speed);
      this.lastTick = now;
      if (this.t >= this.frames[this.frames.length - 1].t) this.pause();
      else requestAnimationFrame(step);
    };
    requestAnimationFrame(step);
  }

  pause() {
    this.playing = false;
    this.$('replay-play').textContent = 'Play';
  }

  /** Leaves the replay (the views go back to live); the loaded log stays for another look. */
  close() {
    this.pause();
  }
}

function formatBytes(n) {
  if (typeof n !== 'number') return '?';
  if (n < 1024) return `${n} B`;
  if (n < 1024 * 1024) return `${(n / 1024).toFixed(0)} KiB`;
  return `${(n / 1024 / 1024).toFixed(1)} MiB`;
}
