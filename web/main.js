// The viewer's entry point: wires the connection to the views, and switches the page between
// the live match, a replayed log and an experiment's results (results.js, which take the live
// layout's place until "Back to live").
//
// Live and replayed records are one shape (docs/protocol.md: the server's `state` message is the
// log's state record with `seq` and `sent_at` added, its `events` carry the log's event records),
// so the same views, samples, statistics and event lines take both, as they come.
//
// Live frames always feed the live history (timeline), the live statistics and the live events,
// even while a replay is on screen, so going back to live loses nothing. Drawing is coalesced to
// one requestAnimationFrame per screen refresh whatever the state rate; the tables are rebuilt
// at most twice a second.

import { Connection } from './connection.js';
import { FieldView } from './field.js';
import { Scoreboard } from './scoreboard.js';
import { TeamsView } from './teams.js';
import { History, TimelineView, sample } from './timeline.js';
import { Stats, TablesView } from './tables.js';
import { CoachPanel } from './coach.js';
import { Replay } from './replay.js';
import { ResultsView } from './results.js';
import { WeightsHistory } from './weights.js';
import { el, leads, profileLook, registerNames, teamColour } from './model.js';

const $ = (id) => document.getElementById(id);
const TABLES_EVERY_MS = 500;
const EVENTS_KEPT = 60;

const conn = new Connection($('connection'), $('connection-text'));
const field = new FieldView($('field'), $('robots-table'));
const scoreboard = new Scoreboard($('scoreboard'));
const teams = new TeamsView($('teams'));
const timeline = new TimelineView($('timeline'), $('timeline-legend'));
const tables = new TablesView($('tables'), $('tables-scope'));
const coach = new CoachPanel(conn);
const replay = new Replay();
const results = new ResultsView();

// `profiles`: hello's figures of every profile, for drawing a replayed log of any of them.
// `events`: the newest EVENTS_KEPT event records, oldest first.
const live = {
  match: null, look: null, profiles: null, frame: null, history: new History(), stats: new Stats(),
  events: [], weights: new WeightsHistory(),
};
// `eventsShown`: how many of the log's events the feed shows (replay.js eventCountAt).
const rep = {
  look: null, match: null, samples: [], stats: new Stats(), frame: null, eventsShown: -1,
  weights: new WeightsHistory(),
};
let mode = 'live'; // 'live', 'replay' or 'results'
let drawPending = false;
let tablesDrawnAt = 0;

field.setLook(live.look);

function setLiveMatch(match) {
  live.match = match;
  registerNames(match);
  live.look = profileLook(match.profile, match); // the match object carries its figures
  coach.setMatch(match);
  if (mode === 'live') showLiveMatch();
}

function showLiveMatch() {
  field.setLook(live.look);
  field.setMatch(live.match);
  scoreboard.setTeams(live.match ? live.match.teams : []);
  teams.setMatch(live.match);
}

function requestDraw() {
  if (drawPending) return;
  drawPending = true;
  requestAnimationFrame(() => {
    drawPending = false;
    draw();
  });
}

function draw() {
  if (mode === 'results') return; // the field and the panels are hidden
  const frame = mode === 'live' ? live.frame : rep.frame;
  if (!frame) return;
  field.draw(frame);
  scoreboard.update(frame);
  teams.update(frame, mode === 'live' ? live.weights : rep.weights);
  showSelected(field.selectedRobot(), frame);
  if (mode === 'live') timeline.draw(live.history.samples, frame.t);
  else timeline.draw(rep.samples, frame.t);
  const now = performance.now();
  if (now - tablesDrawnAt >= TABLES_EVERY_MS) {
    tablesDrawnAt = now;
    if (mode === 'live') tables.render(live.stats, 'since connecting');
    else tables.render(rep.stats, `replay of ${replay.name} up to ${frame.t.toFixed(1)} s`);
  }
}

// ---- live ----------------------------------------------------------------------------------

conn.addEventListener('message', (e) => {
  const msg = e.detail;
  switch (msg.type) {
    case 'hello':
      live.profiles = msg.profiles || null;
      if (msg.match) setLiveMatch(msg.match);
      break;
    case 'match': // a coach changed weights or the playbook: new plays, roles and regions
      if (msg.match) setLiveMatch(msg.match);
      break;
    case 'state': // a log state record, with seq and sent_at
      live.frame = msg;
      live.history.push(sample(msg, live.look));
      live.stats.add(msg);
      live.weights.addState(msg);
      coach.update(msg);
      if (mode === 'live') requestDraw();
      break;
    case 'events': // one tick's event records, in log order
      for (const e of msg.events) {
        live.stats.add(e);
        live.weights.addEvent(e);
        addLiveEvent(e);
      }
      break;
    default:
      break;
  }
});
conn.start();

// ---- replay --------------------------------------------------------------------------------

replay.addEventListener('loaded', (e) => {
  const { header, name, match } = e.detail;
  // The log header names its profile but has no figures: hello's `profiles` give them.
  rep.look = profileLook(header.profile, live.profiles && live.profiles[header.profile]);
  rep.match = match; // replay.js matchFromHeader: the header's teams, their regions included
  registerNames(rep.match);
  rep.samples = replay.frames.map((f) => sample(f, rep.look));
  rep.weights = WeightsHistory.fromLog(replay.frames, replay.events);
  rep.stats.reset();
  rep.eventsShown = -1;
  showMode('replay', 'Replay', name);
  field.setLook(rep.look);
  // As live: the roles' regions, from the header (none from an older log; replay.js matchAt).
  field.setMatch(replay.matchAt(replay.frames[0].t));
  scoreboard.setTeams(rep.match.teams);
  teams.setMatch(rep.match);
  tablesDrawnAt = 0;
});

replay.addEventListener('frame', (e) => {
  const { frame, index, t } = e.detail;
  rep.frame = frame;
  // After a coach's upload the header's regions are no longer the team's (replay.js matchAt).
  const match = replay.matchAt(frame.t);
  if (mode === 'replay' && field.match !== match) field.setMatch(match);
  // The statistics up to the slider: added forwards; a seek backwards starts them again.
  if (index < rep.stats.logState) rep.stats.reset();
  rep.stats.addLog(replay.frames, replay.events, index);
  // The feed shows the log's events up to the slider, as the live feed shows the match's.
  const shown = replay.eventCountAt(t);
  if (mode === 'replay' && shown !== rep.eventsShown) {
    rep.eventsShown = shown;
    const events = replay.events.slice(Math.max(0, shown - EVENTS_KEPT), shown);
    showEvents(events, 'replayed, up to the slider');
  }
  if (!replay.playing) tablesDrawnAt = 0; // a seek: show its tables at once
  requestDraw();
});

// ---- an experiment's results ---------------------------------------------------------------

results.addEventListener('opened', (e) => {
  replay.close();
  showMode('results', 'Results', e.detail.name);
  window.scrollTo(0, 0);
});

/** Puts the page in `next` mode, the banner saying `kind: name`, or in none for live. */
function showMode(next, kind, name) {
  mode = next;
  $('mode-banner').hidden = next === 'live';
  $('mode-banner-kind').textContent = kind;
  $('mode-banner-name').textContent = name;
  $('live-view').hidden = next === 'results';
  $('results-view').hidden = next !== 'results';
}

$('back-to-live').addEventListener('click', () => {
  replay.close();
  showMode('live', '', '');
  showLiveMatch();
  showEvents(live.events, 'live');
  tablesDrawnAt = 0;
  requestDraw();
});

replay.refresh();

// ---- the selected robot and the event feed ------------------------------------------------

field.addEventListener('select', () => requestDraw());

function showSelected(r, frame) {
  const box = $('selected');
  if (!r) {
    box.textContent = 'None: click a robot on the field.';
    return;
  }
  // Positions are [x, y] or [x, y, heading] arrays; a belief may be null (unknown).
  const p = (v) => (v ? `(${v[0].toFixed(2)}, ${v[1].toFixed(2)})` : 'unknown');
  const err = (a, b) => (a && b ? `${Math.hypot(a[0] - b[0], a[1] - b[1]).toFixed(2)} m off` : '');
  const look = mode === 'live' ? live.look : rep.look;
  const region = field.selectedRegion();
  const rel = region && region.relative;
  const regionText = region
    ? `REGION ${rel.x0} ${rel.y0} ${rel.x1} ${rel.y1}: x ${region.x0.toFixed(2)}..` +
      `${region.x1.toFixed(2)} m, y ${region.y0.toFixed(2)}..${region.y1.toFixed(2)} m`
    : (mode === 'live' ? 'none' : 'not in the log');
  // `leader`: the number of the robot whose assignment it runs (itself when it leads), or null.
  const following = leads(r) ? ' (leader)' : r.leader !== null ? ` (follows #${r.leader})` : '';
  box.replaceChildren(el('dl', {},
    el('dt', { text: 'robot' }),
    el('dd', { style: `color:${teamColour(r.team)};font-weight:600`,
      text: `${r.team === 0 ? 'home' : 'away'} #${r.number}${following}` }),
    el('dt', { text: 'role / play' }),
    el('dd', { text: `${r.role || 'none'} / ${r.play || 'none'}` }),
    el('dt', { text: 'region' }),
    el('dd', { class: 'mono', id: 'selected-region', text: regionText }),
    el('dt', { text: 'action' }),
    el('dd', { text: r.active ? r.action || '–' : 'off the field' }),
    el('dt', { text: 'fallback' }),
    el('dd', { text: r.fallback ? 'yes: default play, no broadcast heard' : 'no' }),
    el('dt', { text: 'true position' }), el('dd', { class: 'mono', text: p(r.pose) }),
    el('dt', { text: 'believes itself' }),
    el('dd', { class: 'mono', text: `${p(r.belief)} ${err(r.belief, r.pose)}` }),
    el('dt', { text: 'true ball' }), el('dd', { class: 'mono', text: p(frame.ball) }),
    el('dt', { text: 'believes ball' }),
    el('dd', { class: 'mono', text: `${p(r.ball_belief)} ${err(r.ball_belief, frame.ball)}` }),
    el('dt', { text: 'camera' }),
    el('dd', { id: 'selected-camera', text: cameraText(look) })));
}

/** The camera's figures as the selected-robot panel shows them ("56.7° wide, 3.5 m (legged)"). */
function cameraText(look) {
  if (!look) return 'unknown';
  const degrees = (look.cameraFov * 180 / Math.PI).toFixed(1);
  return `${degrees}° wide, ${look.cameraRange} m (${look.name})`;
}

// One line per event record (docs/log.md, "Events": its kind in `event`, its match time in `t`),
// live or replayed.
function describe(e) {
  const team = e.team === 0 ? 'home' : e.team === 1 ? 'away' : '';
  const who = e.number !== undefined ? `${team} #${e.number}` : team;
  const arrow = (a, b) => `${a ?? 'none'} → ${b ?? 'none'}`;
  const robot = (n) => (n === null || n === undefined ? null : `#${n}`);
  const why = e.reason ? ` (${e.reason})` : '';
  switch (e.event) {
    case 'goal': return `GOAL ${team}: ${(e.score || []).join(':')}`;
    case 'play_change': return `${who} play ${arrow(e.from, e.to)}${why}`;
    case 'role_change': return `${who} role ${arrow(e.from, e.to)}${why}`;
    case 'leader_change': return `${who} follows ${arrow(robot(e.from), robot(e.to))}`;
    case 'team_leader_change': return `${team} leader ${arrow(robot(e.from), robot(e.to))}`;
    case 'leaders_split': return `${team} split: leaders ${(e.leaders || []).join(', ')}`;
    case 'leaders_merged': return `${team} one leader again: ${robot(e.leader) ?? 'none'}`;
    case 'fallback_entered': return `${who} falls back to ${e.to}`;
    case 'fallback_left': return `${who} hears the leader again: ${e.to}`;
    case 'penalty': return `${who} penalised (${e.reason})`;
    case 'return': return `${who} back on the field`;
    case 'crash': return `${who} crashed (${e.reason})`;
    case 'timeout': return `${team} timeout`;
    case 'resume': return `${team} resumes play`;
    case 'half_time': return 'half time';
    case 'second_half': return 'second half';
    case 'full_time': return 'full time';
    case 'trial_end': return `trial over: ${(e.ending || '').replace('_', ' ')}`;
    case 'outcome': {
      const reward = `${e.reward > 0 ? '+' : ''}${e.reward}`;
      return `${team} ${e.play}: ${e.outcome} (${reward})`;
    }
    case 'coach':
      return `${team} coach: ${e.action}${e.accepted === false ? ` refused: ${e.reason}` : ''}`;
    default: return `${e.event}${who ? ` ${who}` : ''}`;
  }
}

function eventItem(e) {
  return el('li', { 'data-kind': e.event },
    el('span', { class: 't', text: typeof e.t === 'number' ? `${e.t.toFixed(1)} s` : '' }),
    describe(e));
}

/** Fills the feed with `events` (oldest first), newest at the top; `scope` says whose they are. */
function showEvents(events, scope) {
  $('events').replaceChildren(...events.slice(-EVENTS_KEPT).reverse().map(eventItem));
  $('events-scope').textContent = scope;
}

/** A live event record: kept, and shown at the top of the feed unless a replay is on screen. */
function addLiveEvent(e) {
  live.events.push(e);
  if (live.events.length > EVENTS_KEPT) live.events.shift();
  if (mode !== 'live') return;
  const list = $('events');
  list.prepend(eventItem(e));
  while (list.children.length > EVENTS_KEPT) list.lastChild.remove();
}
