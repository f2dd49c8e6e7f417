// The scoreboard in the top bar: team names, score, half, the clock of the half (mm:ss from a
// state record's `half_left`) and the game phase.

import { clock } from './model.js';

const PHASES = {
  kickoff: 'kickoff', playing: 'playing', goal_scored: 'goal!', half_time: 'halftime',
  timeout: 'timeout', full_time: 'full time',
};

export class Scoreboard {
  constructor(root) {
    this.home = root.querySelector('#score-home-name');
    this.away = root.querySelector('#score-away-name');
    this.score = root.querySelector('#score-value');
    this.half = root.querySelector('#score-half');
    this.clock = root.querySelector('#score-clock');
    this.phase = root.querySelector('#score-phase');
  }

  /** Team names from the match (hello.match.teams or the log header's teams). */
  setTeams(teams) {
    const name = (i, fallback) => {
      const t = (teams || []).find((x) => x.team === i);
      return t && t.playbook ? `${fallback} · ${t.playbook.replace(/\.play$/, '')}` : fallback;
    };
    this.home.textContent = name(0, 'home');
    this.away.textContent = name(1, 'away');
  }

  update(frame) {
    if (!frame) return;
    const [h, a] = frame.score || [0, 0];
    this.score.textContent = `${h} : ${a}`;
    this.half.textContent = frame.half === 2 ? '2nd half' : '1st half';
    this.clock.textContent = clock(frame.half_left);
    // During a stoppage the record says how long it lasts (`pause_left`, s).
    const pause = typeof frame.pause_left === 'number' && frame.pause_left > 0 &&
      frame.phase !== 'playing' ? ` ${clock(frame.pause_left)}` : '';
    this.phase.textContent = (PHASES[frame.phase] || frame.phase || '–') + pause;
    this.phase.dataset.phase = frame.phase || '';
  }
}
