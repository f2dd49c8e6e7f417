// The viewer's entry point: wires the connection to the views, and switches the views between
// the live match and a replayed log.
//
// Live frames always feed the live history (timeline) and the live statistics, even while a
// replay is on screen, so going back to live loses nothing. Drawing is coalesced to one
// requestAnimationFrame per screen refresh whatever the state rate; the tables are rebuilt at
// most twice a second.

import { Connection } from './connection.js';
import { FieldView } from './field.js';
import { Scoreboard } from './scoreboard.js';
import { TeamsView } from './teams.js';
import { History, TimelineView, sample } from './timeline.js';
import { Stats, TablesView } from './tables.js';
import { CoachPanel } from './coach.js';
import { Replay } from './replay.js';
import { el, profileLook, registerNames, teamColour } from './model.js';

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

// `profiles`: hello's figures of every profile, for drawing a replayed log of any of them.
const live = {
  match: null, look: null, profiles: null, frame: null, history: new History(), stats: new Stats(),
};
const rep = { look: null, match: null, samples: [], stats: new Stats(), statsIndex: -1, frame: null };
let mode = 'live';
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
  const frame = mode === 'live' ? live.frame : rep.frame;
  if (!frame) return;
  field.draw(frame);
  scoreboard.update(frame);
  teams.update(frame);
  showSelected(field.selectedRobot(), frame);
  if (mode === 'live') timeline.draw(live.history.samples, frame.time);
  else timeline.draw(rep.samples, frame.time);
  const now = performance.now();
  if (now - tablesDrawnAt >= TABLES_EVERY_MS) {
    tablesDrawnAt = now;
    if (mode === 'live') tables.render(live.stats, 'since connecting');
    else tables.render(rep.stats, `replay of ${replay.name} up to ${frame.time.toFixed(1)} s`);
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
    case 'state':
      live.frame = msg;
      live.history.push(sample(msg, live.look));
      live.stats.add(msg);
      if (mode === 'live') requestDraw();
      break;
    case 'events': // one tick's, in order
      for (const e of msg.events) addEvent(e);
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
  rep.stats.reset();
  rep.statsIndex = -1;
  mode = 'replay';
  $('mode-banner').hidden = false;
  $('mode-banner-name').textContent = name;
  field.setLook(rep.look);
  // As live: the roles' regions, from the header (none from an older log; replay.js matchAt).
  field.setMatch(replay.matchAt(replay.frames[0].time));
  scoreboard.setTeams(rep.match.teams);
  teams.setMatch(rep.match);
  tablesDrawnAt = 0;
});

replay.addEventListener('frame', (e) => {
  const { frame, index } = e.detail;
  rep.frame = frame;
  // After a coach's upload the header's regions are no longer the team's (replay.js matchAt).
  const match = replay.matchAt(frame.time);
  if (mode === 'replay' && field.match !== match) field.setMatch(match);
  // The statistics up to the slider: added forwards; a seek backwards starts them again.
  if (index < rep.statsIndex) {
    rep.stats.reset();
    rep.statsIndex = -1;
  }
  for (let i = rep.statsIndex + 1; i <= index; i++) rep.stats.add(replay.frames[i]);
  rep.statsIndex = index;
  if (!replay.playing) tablesDrawnAt = 0; // a seek: show its tables at once
  requestDraw();
});

$('back-to-live').addEventListener('click', () => {
  replay.close();
  mode = 'live';
  $('mode-banner').hidden = true;
  showLiveMatch();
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
  const p = (v) => (v ? `(${v.x.toFixed(2)}, ${v.y.toFixed(2)})` : 'unknown');
  const err = (a, b) => (a && b ? `${Math.hypot(a.x - b.x, a.y - b.y).toFixed(2)} m off` : '');
  const look = mode === 'live' ? live.look : rep.look;
  const region = field.selectedRegion();
  const rel = region && region.relative;
  box.replaceChildren(el('dl', {},
    el('dt', { text: 'robot' }),
    el('dd', { style: `color:${teamColour(r.team)};font-weight:600`, text: `${r.team === 0 ? 'home' : 'away'} #${r.number}${r.leader ? ' (leader)' : ''}` }),
    el('dt', { text: 'role / play' }), el('dd', { text: `${r.role || 'none'} / ${r.play || 'none'}` }),
    el('dt', { text: 'region' }), el('dd', { class: 'mono', id: 'selected-region',
      text: region
        ? `REGION ${rel.x0} ${rel.y0} ${rel.x1} ${rel.y1}: x ${region.x0.toFixed(2)}..${region.x1.toFixed(2)} m, y ${region.y0.toFixed(2)}..${region.y1.toFixed(2)} m`
        : (mode === 'live' ? 'none' : 'not in the log') }),
    el('dt', { text: 'action' }), el('dd', { text: r.active ? r.action || '–' : 'off the field' }),
    el('dt', { text: 'fallback' }), el('dd', { text: r.fallback ? 'yes: default play, no broadcast heard' : 'no' }),
    el('dt', { text: 'true position' }), el('dd', { class: 'mono', text: p(r) }),
    el('dt', { text: 'believes itself' }), el('dd', { class: 'mono', text: `${p(r.believed)} ${err(r.believed, r)}` }),
    el('dt', { text: 'true ball' }), el('dd', { class: 'mono', text: p(frame.ball) }),
    el('dt', { text: 'believes ball' }), el('dd', { class: 'mono', text: `${p(r.believed_ball)} ${err(r.believed_ball, frame.ball)}` }),
    el('dt', { text: 'camera' }),
    el('dd', { id: 'selected-camera', text: cameraText(look) })));
}

/** The camera's figures as the selected-robot panel shows them ("56.7° wide, 3.5 m (legged)"). */
function cameraText(look) {
  if (!look) return 'unknown';
  const degrees = (look.cameraFov * 180 / Math.PI).toFixed(1);
  return `${degrees}° wide, ${look.cameraRange} m (${look.name})`;
}

// One line per event; the field names follow docs/log.md (the protocol's `kind` and `time`, or
// the log's `event` and `t`).
function describe(msg) {
  const kind = msg.kind || msg.event;
  const team = msg.team === 0 ? 'home' : msg.team === 1 ? 'away' : '';
  const who = msg.number !== undefined ? `${team} #${msg.number}` : team;
  const arrow = (a, b) => `${a ?? 'none'} → ${b ?? 'none'}`;
  switch (kind) {
    case 'goal': return `GOAL ${team}: ${(msg.score || []).join(':')}`;
    case 'play_change': return `${who} play ${arrow(msg.from, msg.to)}${msg.reason ? ` (${msg.reason})` : ''}`;
    case 'role_change': return `${who} role ${arrow(msg.from, msg.to)}${msg.reason ? ` (${msg.reason})` : ''}`;
    case 'leader_change': return `${who} follows ${arrow(msg.from, msg.to)}`;
    case 'team_leader_change': return `${team} leader ${arrow(msg.from, msg.to)}`;
    case 'leaders_split': return `${team} split: leaders ${(msg.leaders || []).join(', ')}`;
    case 'leaders_merged': return `${team} one leader again: ${msg.leader ?? 'none'}`;
    case 'fallback_entered': return `${who} falls back to ${msg.to}`;
    case 'fallback_left': return `${who} hears the leader again: ${msg.to}`;
    case 'penalty': return `${who} penalised (${msg.reason})`;
    case 'crash': return `${who} crashed (${msg.reason})`;
    case 'coach': return `${team} coach: ${msg.action || msg.command}${msg.accepted === false ? ` refused: ${msg.reason}` : ''}`;
    default: return `${kind}${who ? ` ${who}` : ''}`;
  }
}

function addEvent(msg) {
  const list = $('events');
  const t = msg.time ?? msg.t;
  list.prepend(el('li', { 'data-kind': msg.kind || msg.event },
    el('span', { class: 't', text: typeof t === 'number' ? `${t.toFixed(1)} s` : '' }), describe(msg)));
  while (list.children.length > EVENTS_KEPT) list.lastChild.remove();
}
