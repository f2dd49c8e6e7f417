// Per team: the play it runs now, its leader, the robots in fallback (running the default play
// because they heard no broadcast within COMM_TIMEOUT) and the health of its radio, from the
// state frame's `teams` objects (docs/protocol.md).

import { colourFor, el } from './model.js';

// Network health thresholds. A robot falls back after COMM_TIMEOUT without a broadcast (1 s in
// the example playbooks), so silence approaching that is what a coach must notice; loss above
// 10 % or latency beyond a quarter second already makes the team's world model lag.
function health(net) {
  if (!net) return { level: 'unknown', text: 'no figures' };
  const total = net.delivered + net.lost;
  const loss = total > 0 ? net.lost / total : 0;
  let level = 'good';
  if (loss > 0.1 || net.mean_latency > 0.25 || net.since_last_delivery > 0.5) level = 'degraded';
  if (loss > 0.4 || net.since_last_delivery > 1.0) level = 'bad';
  return { level, loss };
}

export class TeamsView {
  constructor(root) {
    this.root = root;
    this.match = null;
  }

  setMatch(match) {
    this.match = match;
  }

  update(frame) {
    if (!frame) return;
    const cards = [0, 1].map((team) => {
      const t = (frame.teams || []).find((x) => x.team === team) || { team };
      const info = this.match && (this.match.teams || []).find((x) => x.team === team);
      const robots = (frame.robots || []).filter((r) => r.team === team);
      const active = robots.filter((r) => r.active).length;
      const net = t.network;
      const h = health(net);
      const name = team === 0 ? 'home' : 'away';
      return el('div', { class: `team-card ${name}`, 'data-team': team },
        el('h3', {}, name, info && info.playbook ? el('small', { class: 'playbook', text: ` ${info.playbook}` }) : null),
        el('dl', {},
          el('dt', { text: 'play' }),
          el('dd', { class: 'team-play', 'data-play': t.play || '' },
            t.play ? el('span', { class: 'pill', style: `background:${colourFor('play', t.play)}`, text: t.play }) : 'none'),
          el('dt', { text: 'leader' }),
          el('dd', { class: 'team-leader', text: t.leader !== null && t.leader !== undefined ? `#${t.leader}` : 'none' }),
          el('dt', { text: 'fallback' }),
          el('dd', { class: 'team-fallback',
            text: t.fallback && t.fallback.length ? t.fallback.map((n) => `#${n}`).join(', ') : 'none' }),
          el('dt', { text: 'on field' }),
          el('dd', { text: `${active} of ${robots.length}` }),
          el('dt', { text: 'scheme' }),
          el('dd', { text: info ? info.scheme : '–' }),
          el('dt', { text: 'timeout' }),
          el('dd', { text: t.timeout_used === undefined ? '–' : (t.timeout_used ? 'used' : 'available') }),
          el('dt', { text: 'network' }),
          el('dd', {},
            el('span', { class: 'health', 'data-health': h.level, text: h.level }),
            net ? el('div', { class: 'net', text: `loss ${(100 * h.loss).toFixed(1)} % of ${net.delivered + net.lost}` }) : null,
            net ? el('div', { class: 'net', text: `latency ${(1000 * net.mean_latency).toFixed(0)} ms` }) : null,
            net ? el('div', { class: 'net', text: `last heard ${net.since_last_delivery.toFixed(2)} s ago` }) : null)));
    });
    // Rebuild the DOM only when something shown changed: at 20-60 frames a second a constant
    // rebuild would keep the text from being selected or read by a screen reader.
    const html = cards.map((c) => c.outerHTML).join('');
    if (html === this.lastHtml) return;
    this.lastHtml = html;
    this.root.replaceChildren(...cards);
  }
}
