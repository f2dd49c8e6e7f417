// Per team: the play it runs now, its leader, the robots in fallback (running the default play
// because they heard no broadcast within COMM_TIMEOUT), the health of its radio and, for a
// playbook with ADAPT, its weights over match time (weights.js), from the state record's `teams`
// objects (docs/log.md; live and replayed alike).

import { colourFor, el } from './model.js';
import { weightsPlot } from './weights.js';

/**
 * A team's radio as the panel shows it, from a state record's `teams[].network` and its match
 * time `t`. `lost` is every per-receiver copy lost: at random (`lost`), to an outage
 * (`blacked_out`) or to a full radio (`overflowed`); `copies` adds the delivered ones; `since`
 * is the match time since the team's last delivery (`last_delivery`; all of `t` when nothing
 * has been delivered yet).
 *
 * The level: a robot falls back after COMM_TIMEOUT without a broadcast (1 s in the example
 * playbooks), so silence approaching that is what a coach must notice; loss above 10 % or
 * latency beyond a quarter second already makes the team's world model lag.
 */
export function radio(net, t) {
  if (!net) return { level: 'unknown' };
  const lost = net.lost + net.blacked_out + net.overflowed;
  const copies = net.delivered + lost;
  const loss = copies > 0 ? lost / copies : 0;
  const since = net.last_delivery === null ? t : t - net.last_delivery;
  let level = 'good';
  if (loss > 0.1 || net.mean_latency > 0.25 || since > 0.5) level = 'degraded';
  if (loss > 0.4 || since > 1.0) level = 'bad';
  return { level, lost, copies, loss, latency: net.mean_latency, since };
}

export class TeamsView {
  constructor(root) {
    this.root = root;
    this.match = null;
  }

  setMatch(match) {
    this.match = match;
  }

  /** Shows `frame`; `weights` (a WeightsHistory) gives the adapting teams' weights so far. */
  update(frame, weights = null) {
    if (!frame) return;
    const cards = [0, 1].map((team) => {
      const t = (frame.teams || []).find((x) => x.team === team) || { team };
      const info = this.match && (this.match.teams || []).find((x) => x.team === team);
      const robots = (frame.robots || []).filter((r) => r.team === team);
      const active = robots.filter((r) => r.active).length;
      const h = radio(t.network, frame.t);
      const name = team === 0 ? 'home' : 'away';
      // The record names the playbook running now (a coach may have uploaded another).
      const playbook = t.playbook || (info && info.playbook);
      const timeout = t.timeout_used === undefined ? '–'
        : (t.timeout_used ? 'used' : 'available');
      return el('div', { class: `team-card ${name}`, 'data-team': team },
        el('h3', {}, name,
          playbook ? el('small', { class: 'playbook', text: ` ${playbook}` }) : null),
        el('dl', {},
          el('dt', { text: 'play' }),
          el('dd', { class: 'team-play', 'data-play': t.play || '' },
            t.play
              ? el('span', { class: 'pill', style: `background:${colourFor('play', t.play)}`,
                text: t.play })
              : 'none'),
          el('dt', { text: 'leader' }),
          el('dd', { class: 'team-leader',
            text: t.leader !== null && t.leader !== undefined ? `#${t.leader}` : 'none' }),
          el('dt', { text: 'fallback' }),
          el('dd', { class: 'team-fallback',
            text: t.fallback && t.fallback.length
              ? t.fallback.map((n) => `#${n}`).join(', ') : 'none' }),
          el('dt', { text: 'on field' }),
          el('dd', { text: `${active} of ${robots.length}` }),
          el('dt', { text: 'scheme' }),
          el('dd', { text: info ? info.scheme : '–' }),
          el('dt', { text: 'timeout' }),
          el('dd', { text: timeout }),
          el('dt', { text: 'network' }),
          el('dd', {},
            el('span', { class: 'health', 'data-health': h.level, text: h.level }),
            t.network ? [
              el('div', { class: 'net',
                text: `loss ${(100 * h.loss).toFixed(1)} % of ${h.copies}` }),
              el('div', { class: 'net', text: `latency ${(1000 * h.latency).toFixed(0)} ms` }),
              el('div', { class: 'net', text: `last heard ${h.since.toFixed(2)} s ago` }),
            ] : null)),
        t.adaptation && weights
          ? weightsPlot(t.adaptation, (info && info.plays) || [], weights.upTo(team, frame.t),
            frame.t, el)
          : null);
    });
    // Rebuild the DOM only when something shown changed: at 20-60 frames a second a constant
    // rebuild would keep the text from being selected or read by a screen reader.
    const html = cards.map((c) => c.outerHTML).join('');
    if (html === this.lastHtml) return;
    this.lastHtml = html;
    this.root.replaceChildren(...cards);
  }
}
