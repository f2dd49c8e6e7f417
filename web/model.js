// What the viewer's modules share: a profile's look (from the server's figures), colours for
// teams, roles and plays, who leads, and ball possession as the viewer derives it.
//
// Every view draws one record shape: the match log's state record (docs/log.md). The server's
// `state` message is that record with `seq` and `sent_at` added (docs/protocol.md), and a replay
// hands over the log's records as they were read, so the field, the scoreboard, the teams, the
// timeline and the tables never care whether a frame is live or replayed. Positions are arrays:
// the ball's `[x, y]`, a robot's `pose` and `belief` `[x, y, heading]`, its `ball_belief`
// `[x, y]` or null.

/**
 * What a profile looks like, in the names the views draw with: the figures the server sends
 * (docs/protocol.md: the match object's own, and hello's `profiles` for every profile a replayed
 * log may name), never a copy kept here. Null when `figures` gives none (a server too old to send
 * them, or a profile it does not know): the field is then not drawn.
 */
export function profileLook(name, figures) {
  if (!figures || !figures.field || !figures.camera) return null;
  const f = figures.field;
  return {
    name,
    field: { length: f.length, width: f.width, goal_width: f.goal_width },
    goalDepth: f.goal_depth, margin: f.margin, goalAreaDepth: f.goal_area_depth,
    goalAreaWidth: f.goal_area_width, centreCircle: f.centre_circle_radius,
    robotRadius: figures.robot_radius, ballRadius: figures.ball_radius,
    cameraFov: figures.camera.field_of_view, cameraRange: figures.camera.range,
  };
}

export const TEAM_NAMES = ['home', 'away'];

/**
 * Where a robot of `team` in role `role` plays: its role's REGION (the match's
 * `teams[].regions`, field-relative in the team's own frame, docs/protocol.md) as a world
 * rectangle in metres, {x0, y0, x1, y1} with x0 < x1 and y0 < y1. The simulator's robots think in
 * their team frame, which for the away team is the world turned half a circle (sim/agent/agent.h):
 * both x and y change sign, so an away robot's REGION -1 -0.5 -0.7 0.5 lies at positive x. Null
 * when the match names no such role or gives no regions (a replay after a coach's upload, or of
 * a log whose header has none: replay.js matchAt).
 */
export function regionOf(match, team, role, field) {
  if (!match || !role || !field) return null;
  const t = (match.teams || []).find((x) => x.team === team);
  if (!t || !Array.isArray(t.roles) || !Array.isArray(t.regions)) return null;
  const i = t.roles.indexOf(role);
  const r = i >= 0 ? t.regions[i] : null;
  if (!r) return null;
  const hx = field.length / 2;
  const hy = field.width / 2;
  const s = team === 1 ? -1 : 1;
  const xs = [s * r.x0 * hx, s * r.x1 * hx];
  const ys = [s * r.y0 * hy, s * r.y1 * hy];
  return {
    x0: Math.min(...xs), x1: Math.max(...xs), y0: Math.min(...ys), y1: Math.max(...ys),
    relative: { x0: r.x0, y0: r.y0, x1: r.x1, y1: r.y1 },
  };
}

/** The CSS team colours (style.css is the one place they are defined). */
export function teamColour(team) {
  const css = getComputedStyle(document.documentElement);
  return css.getPropertyValue(team === 0 ? '--home' : '--away').trim() || (team === 0 ? '#2f6fde' : '#d8412f');
}

// Categorical colours, readable with white text; a name keeps its colour for the whole session
// (first come, first served), so a role is the same colour in the timeline, the legend and the
// field's labels.
const PALETTE = ['#1b9e77', '#d95f02', '#7570b3', '#e7298a', '#66a61e', '#a6761d', '#1f78b4',
  '#b15928', '#6a3d9a', '#e31a1c', '#33a02c', '#ff7f00', '#8c564b', '#17becf', '#bcbd22', '#525252'];
const assigned = { role: new Map(), play: new Map() };

/** The colour of a role or play name (`kind` is 'role' or 'play'). */
export function colourFor(kind, name) {
  const map = assigned[kind];
  if (!map.has(name)) {
    // Plays start half-way through the palette so a play and a role rarely share a colour.
    const offset = kind === 'play' ? 8 : 0;
    map.set(name, PALETTE[(map.size + offset) % PALETTE.length]);
  }
  return map.get(name);
}

/** Gives the names of a match's playbooks their colours in playbook order (stable legends). */
export function registerNames(match) {
  for (const team of match.teams || []) {
    for (const role of team.roles || []) colourFor('role', role);
    for (const play of team.plays || []) colourFor('play', play);
  }
}

/**
 * Whether a robot of a state record leads: its `leader` is the number of the robot whose
 * assignment it runs (null: none), so it leads when that is its own number.
 */
export function leads(robot) {
  return robot.leader === robot.number;
}

/**
 * Who has the ball, as the viewer sees it: neither the protocol nor the log says, so it is the
 * robot whose edge is within 0.1 m of the ball's edge (0.29 m centre to centre on the legged
 * field, 0.46 m on the middle-size one: about the "0.3 m" a kick reaches). When robots of both
 * teams are that close the ball is contested and possession is unknown (null), as it is when
 * nobody is close. Only active robots count.
 * @returns {{team: number, number: number} | null}
 */
export function possessionOf(frame, look) {
  if (!frame || !frame.ball || !look) return null;
  const reach = look.robotRadius + look.ballRadius + 0.1;
  let best = null;
  const teams = new Set();
  const [bx, by] = frame.ball;
  for (const r of frame.robots || []) {
    if (!r.active) continue;
    const d = Math.hypot(r.pose[0] - bx, r.pose[1] - by);
    if (d > reach) continue;
    teams.add(r.team);
    if (!best || d < best.d) best = { team: r.team, number: r.number, d };
  }
  if (!best || teams.size > 1) return null;
  return { team: best.team, number: best.number };
}

/** mm:ss of a number of seconds (rounded up, so 0:01 shows until the last second is gone). */
export function clock(seconds) {
  if (typeof seconds !== 'number' || !Number.isFinite(seconds)) return '--:--';
  const s = Math.max(0, Math.ceil(seconds - 1e-6));
  return `${String(Math.floor(s / 60)).padStart(2, '0')}:${String(s % 60).padStart(2, '0')}`;
}

/** A DOM element with attributes and children, so modules build markup without innerHTML. */
export function el(tag, attrs = {}, ...children) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === undefined || v === null || v === false) continue;
    if (k === 'class') node.className = v;
    else if (k === 'text') node.textContent = v;
    else if (k === 'style') node.style.cssText = v;
    else if (k.startsWith('on')) node.addEventListener(k.slice(2), v);
    else node.setAttribute(k, v === true ? '' : String(v));
  }
  for (const c of children.flat()) {
    if (c === null || c === undefined || c === false) continue;
    node.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
  return node;
}
