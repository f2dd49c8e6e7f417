// The field: a canvas drawn to scale from the match's field size, with goals, the robots (team
// colour, number, role label), the ball and, for the selected robot, its role's region, its
// camera's view cone and what it believes (its own position and the ball's) against the truth.
//
// World coordinates are metres with the origin at the centre spot and home defending negative x
// (docs/log.md): the ball is [x, y], a robot's true `pose` and believed `belief` [x, y, heading],
// its `ball_belief` [x, y]. The canvas shows x to the right and y up, as a plan of the field.
// Every frame also fills the accessible robots table, and for the selected robot's region the
// canvas's data-region-role and data-region (the world rectangle drawn, "x0 y0 x1 y1" in
// metres).

import { colourFor, el, leads, regionOf, teamColour } from './model.js';

export class FieldView extends EventTarget {
  constructor(canvas, table) {
    super();
    this.canvas = canvas;
    this.table = table;
    this.look = null;
    this.match = null; // hello's match: the teams' roles and regions
    this.frame = null;
    this.selected = null; // {team, number}
    canvas.addEventListener('click', (e) => this.onClick(e));
    // Redraw at the new size when the layout changes (window resized, panels reflowed).
    new ResizeObserver(() => this.resize()).observe(canvas.parentElement);
  }

  /** Sets the profile's look (model.js profileLook); the canvas takes the field's proportions. */
  setLook(look) {
    this.look = look;
    this.resize();
  }

  /** The match whose roles' regions are drawn (null: none). */
  setMatch(match) {
    this.match = match;
    this.draw();
  }

  /** The selected robot's region as drawn: model.js regionOf, or null. */
  selectedRegion() {
    const r = this.selectedRobot();
    if (!r || !r.active || !this.look) return null;
    return regionOf(this.match, r.team, r.role, this.look.field);
  }

  resize() {
    if (!this.look) return;
    const { length, width } = this.look.field;
    const m = this.look.margin; // the margin around the lines, deeper than the goals
    this.extentX = length / 2 + m;
    this.extentY = width / 2 + m;
    const cssWidth = this.canvas.parentElement.clientWidth || 800;
    const cssHeight = Math.round(cssWidth * this.extentY / this.extentX);
    const dpr = window.devicePixelRatio || 1;
    this.canvas.style.height = `${cssHeight}px`;
    this.canvas.width = Math.round(cssWidth * dpr);
    this.canvas.height = Math.round(cssHeight * dpr);
    this.scale = (cssWidth * dpr) / (2 * this.extentX); // device pixels per metre
    this.dpr = dpr;
    this.draw();
  }

  // World metres -> canvas device pixels.
  px(x) { return (x + this.extentX) * this.scale; }
  py(y) { return (this.extentY - y) * this.scale; }

  select(robot) {
    this.selected = robot ? { team: robot.team, number: robot.number } : null;
    this.draw();
    this.dispatchEvent(new CustomEvent('select', { detail: this.selectedRobot() }));
  }

  selectedRobot() {
    if (!this.selected || !this.frame) return null;
    return (this.frame.robots || []).find(
      (r) => r.team === this.selected.team && r.number === this.selected.number) || null;
  }

  onClick(e) {
    if (!this.frame || !this.look) return;
    const rect = this.canvas.getBoundingClientRect();
    const x = ((e.clientX - rect.left) * this.dpr) / this.scale - this.extentX;
    const y = this.extentY - ((e.clientY - rect.top) * this.dpr) / this.scale;
    // The nearest robot within a generous radius (a legged robot is only a few pixels wide).
    const reach = Math.max(this.look.robotRadius * 1.6, 12 * this.dpr / this.scale);
    let best = null;
    for (const r of this.frame.robots || []) {
      const d = Math.hypot(r.pose[0] - x, r.pose[1] - y);
      if (d <= reach && (!best || d < best.d)) best = { r, d };
    }
    this.select(best ? best.r : null);
  }

  /** Draws a state frame (or redraws the last one when called without). */
  draw(frame) {
    if (frame) this.frame = frame;
    if (!this.look) return;
    const ctx = this.canvas.getContext('2d');
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    this.drawPitch(ctx);
    const f = this.frame;
    const sel = this.selectedRobot();
    const region = this.selectedRegion();
    if (f) {
      if (region) this.drawRegion(ctx, sel, region);
      if (sel) this.drawSelection(ctx, sel, f);
      for (const r of f.robots || []) this.drawRobot(ctx, r, sel === r);
      if (f.ball) this.drawBall(ctx, f.ball, f.ball_velocity);
    }
    this.canvas.dataset.regionRole = region ? sel.role : '';
    this.canvas.dataset.regionTeam = region ? String(sel.team) : '';
    this.canvas.dataset.region = region
      ? [region.x0, region.y0, region.x1, region.y1].map((v) => v.toFixed(3)).join(' ') : '';
    this.fillTable(f);
  }

  drawPitch(ctx) {
    const L = this.look;
    const { length, width, goal_width: goalWidth } = L.field;
    const s = this.scale;
    ctx.fillStyle = '#2e7d3a';
    ctx.fillRect(0, 0, this.canvas.width, this.canvas.height);
    // Mown stripes every metre make distances readable at a glance.
    ctx.fillStyle = '#2a7335';
    for (let x = -length / 2, i = 0; x < length / 2; x += 1, i++) {
      if (i % 2) ctx.fillRect(this.px(x), this.py(width / 2), s * Math.min(1, length / 2 - x), s * width);
    }
    ctx.strokeStyle = '#f4f4f4';
    ctx.lineWidth = Math.max(1.5, 0.025 * s);
    ctx.strokeRect(this.px(-length / 2), this.py(width / 2), s * length, s * width);
    ctx.beginPath();
    ctx.moveTo(this.px(0), this.py(width / 2));
    ctx.lineTo(this.px(0), this.py(-width / 2));
    ctx.stroke();
    ctx.beginPath();
    ctx.arc(this.px(0), this.py(0), L.centreCircle * s, 0, 2 * Math.PI);
    ctx.stroke();
    for (const side of [-1, 1]) {
      // Goal area, then the goal itself behind the line, in the colour of the team defending it.
      const lineX = side * length / 2;
      const ax = side < 0 ? lineX : lineX - L.goalAreaDepth;
      ctx.strokeRect(this.px(ax), this.py(L.goalAreaWidth / 2), L.goalAreaDepth * s, L.goalAreaWidth * s);
      const gx = side < 0 ? lineX - L.goalDepth : lineX;
      ctx.fillStyle = side < 0 ? teamColour(0) : teamColour(1);
      ctx.globalAlpha = 0.55;
      ctx.fillRect(this.px(gx), this.py(goalWidth / 2), L.goalDepth * s, goalWidth * s);
      ctx.globalAlpha = 1;
      ctx.strokeRect(this.px(gx), this.py(goalWidth / 2), L.goalDepth * s, goalWidth * s);
    }
    // Which way each team plays: labels in the margin behind each goal line.
    ctx.fillStyle = 'rgba(255,255,255,0.8)';
    ctx.font = `${Math.round(11 * this.dpr)}px system-ui, sans-serif`;
    ctx.textBaseline = 'top';
    ctx.textAlign = 'left';
    ctx.fillText('home goal', this.px(-length / 2) + 4 * this.dpr, this.py(width / 2) + 4 * this.dpr);
    ctx.textAlign = 'right';
    ctx.fillText('away goal', this.px(length / 2) - 4 * this.dpr, this.py(width / 2) + 4 * this.dpr);
  }

  drawRobot(ctx, r, isSelected) {
    const s = this.scale;
    const radius = this.look.robotRadius * s;
    const [wx, wy, heading] = r.pose;
    const x = this.px(wx);
    const y = this.py(wy);
    ctx.save();
    // An inactive robot (penalised or crashed) is drawn faded with a dashed outline.
    ctx.globalAlpha = r.active ? 1 : 0.35;
    ctx.fillStyle = teamColour(r.team);
    ctx.beginPath();
    ctx.arc(x, y, radius, 0, 2 * Math.PI);
    ctx.fill();
    ctx.lineWidth = isSelected ? 3 * this.dpr : 1.2 * this.dpr;
    ctx.strokeStyle = isSelected ? '#ffe14d' : '#0b0f14';
    if (!r.active) ctx.setLineDash([4 * this.dpr, 3 * this.dpr]);
    ctx.stroke();
    ctx.setLineDash([]);
    // Heading: a tick from the centre to the rim.
    ctx.strokeStyle = '#ffffff';
    ctx.lineWidth = Math.max(1.5 * this.dpr, radius * 0.18);
    ctx.beginPath();
    ctx.moveTo(x, y);
    ctx.lineTo(x + Math.cos(heading) * radius, y - Math.sin(heading) * radius);
    ctx.stroke();
    // Number on the robot, the leader marked with a star.
    ctx.fillStyle = '#ffffff';
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    ctx.font = `bold ${Math.round(Math.max(10 * this.dpr, radius * 0.95))}px system-ui, sans-serif`;
    ctx.fillText(String(r.number) + (leads(r) ? '★' : ''), x, y);
    // Role label under the robot, on a chip of the role's colour.
    const label = r.active ? (r.role || '(no role)') : (r.crashed ? 'crashed' : r.penalised ? 'penalised' : 'off');
    ctx.font = `${Math.round(11 * this.dpr)}px system-ui, sans-serif`;
    const w = ctx.measureText(label).width + 8 * this.dpr;
    const h = 15 * this.dpr;
    const ly = y + radius + 3 * this.dpr;
    ctx.fillStyle = r.active && r.role ? colourFor('role', r.role) : '#555';
    ctx.globalAlpha = r.active ? 0.92 : 0.6;
    ctx.fillRect(x - w / 2, ly, w, h);
    ctx.fillStyle = '#fff';
    ctx.textBaseline = 'top';
    ctx.fillText(label, x, ly + 2 * this.dpr);
    ctx.restore();
  }

  /** The ball, and where it is heading: a line to where it will be in half a second. */
  drawBall(ctx, ball, velocity) {
    const radius = Math.max(this.look.ballRadius * this.scale, 4 * this.dpr);
    if (velocity && Math.hypot(velocity[0], velocity[1]) > 0.05) {
      ctx.strokeStyle = '#ff8a1c';
      ctx.lineWidth = 2 * this.dpr;
      ctx.beginPath();
      ctx.moveTo(this.px(ball[0]), this.py(ball[1]));
      ctx.lineTo(this.px(ball[0] + 0.5 * velocity[0]), this.py(ball[1] + 0.5 * velocity[1]));
      ctx.stroke();
    }
    ctx.fillStyle = '#ff8a1c';
    ctx.strokeStyle = '#5a2a00';
    ctx.lineWidth = 1.2 * this.dpr;
    ctx.beginPath();
    ctx.arc(this.px(ball[0]), this.py(ball[1]), radius, 0, 2 * Math.PI);
    ctx.fill();
    ctx.stroke();
  }

  /** The selected robot's role's region: a tinted rectangle in its team's colour, named. */
  drawRegion(ctx, r, region) {
    const x = this.px(region.x0);
    const y = this.py(region.y1);
    const w = (region.x1 - region.x0) * this.scale;
    const h = (region.y1 - region.y0) * this.scale;
    ctx.save();
    ctx.globalAlpha = 0.18;
    ctx.fillStyle = teamColour(r.team);
    ctx.fillRect(x, y, w, h);
    ctx.globalAlpha = 1;
    ctx.setLineDash([8 * this.dpr, 5 * this.dpr]);
    ctx.lineWidth = 2 * this.dpr;
    ctx.strokeStyle = teamColour(r.team);
    ctx.strokeRect(x, y, w, h);
    ctx.setLineDash([]);
    // Named in its bottom corner: the top corners share the touchline with the goal labels.
    ctx.fillStyle = 'rgba(255,255,255,0.9)';
    ctx.font = `${Math.round(11 * this.dpr)}px system-ui, sans-serif`;
    ctx.textBaseline = 'bottom';
    ctx.textAlign = 'left';
    ctx.fillText(`${r.role} region`, x + 4 * this.dpr, y + h - 4 * this.dpr);
    ctx.restore();
  }

  /** The selected robot's camera cone, and its beliefs joined to the truth by thin lines. */
  drawSelection(ctx, r, f) {
    const s = this.scale;
    const [wx, wy, heading] = r.pose;
    const x = this.px(wx);
    const y = this.py(wy);
    const half = this.look.cameraFov / 2;
    ctx.save();
    if (r.active) {
      // Canvas angles run clockwise (y down): negate the world heading.
      ctx.fillStyle = 'rgba(255, 236, 120, 0.22)';
      ctx.strokeStyle = 'rgba(255, 236, 120, 0.85)';
      ctx.lineWidth = 1.2 * this.dpr;
      ctx.beginPath();
      ctx.moveTo(x, y);
      ctx.arc(x, y, this.look.cameraRange * s, -heading - half, -heading + half);
      ctx.closePath();
      ctx.fill();
      ctx.stroke();
    }
    const dash = [5 * this.dpr, 4 * this.dpr];
    if (r.belief) {
      const bx = this.px(r.belief[0]);
      const by = this.py(r.belief[1]);
      ctx.strokeStyle = '#ffffff';
      ctx.lineWidth = 1 * this.dpr;
      ctx.beginPath();
      ctx.moveTo(x, y);
      ctx.lineTo(bx, by);
      ctx.stroke();
      ctx.setLineDash(dash);
      ctx.strokeStyle = teamColour(r.team);
      ctx.lineWidth = 2.5 * this.dpr;
      ctx.beginPath();
      ctx.arc(bx, by, this.look.robotRadius * s, 0, 2 * Math.PI);
      ctx.stroke();
      ctx.setLineDash([]);
    }
    if (r.ball_belief && f.ball) {
      const bx = this.px(r.ball_belief[0]);
      const by = this.py(r.ball_belief[1]);
      ctx.strokeStyle = '#ffffff';
      ctx.lineWidth = 1 * this.dpr;
      ctx.beginPath();
      ctx.moveTo(this.px(f.ball[0]), this.py(f.ball[1]));
      ctx.lineTo(bx, by);
      ctx.stroke();
      ctx.strokeStyle = '#ff8a1c';
      ctx.lineWidth = 2.5 * this.dpr;
      ctx.beginPath();
      ctx.arc(bx, by, Math.max(this.look.ballRadius * s * 1.6, 7 * this.dpr), 0, 2 * Math.PI);
      ctx.stroke();
    }
    ctx.restore();
  }

  /** The accessible table: one row per drawn robot, then the ball. */
  fillTable(f) {
    const body = this.table.tBodies[0];
    const rows = (f ? f.robots || [] : []).map((r) => el('tr',
      { 'data-team': r.team, 'data-number': r.number, 'data-active': r.active },
      el('td', { text: r.team === 0 ? 'home' : 'away' }),
      el('td', { text: r.number }),
      el('td', { text: r.role || '' }),
      el('td', { text: r.play || '' }),
      el('td', { text: r.action || '' }),
      el('td', { text: r.pose[0].toFixed(2) }),
      el('td', { text: r.pose[1].toFixed(2) }),
      el('td', { text: r.active ? 'yes' : 'no' })));
    body.replaceChildren(...rows);
    const ballRow = this.table.querySelector('#ball-row');
    const ball = f && f.ball;
    ballRow.dataset.x = ball ? String(ball[0]) : '';
    ballRow.dataset.y = ball ? String(ball[1]) : '';
    ballRow.querySelector('.bx').textContent = ball ? ball[0].toFixed(2) : '';
    ballRow.querySelector('.by').textContent = ball ? ball[1].toFixed(2) : '';
  }
}
