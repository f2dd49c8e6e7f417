// The coach panel: the token, the coach commands and the playbook editor (editor.js).
//
// Every command button is enabled exactly when the server's latest `allowed` list (sent in
// `hello` and in `allowed` messages, docs/protocol.md) names its command, and while the socket
// is down nothing is allowed. The server stays the judge: a refused command's `error` message is
// shown as it came.
//
// For a playbook with ADAPT the weights inputs show the weights the team selects with now (the
// state frames' `adaptation`), each until the coach types in it; "Freeze"/"Thaw" and "Reset"
// send freeze_weights and reset_weights.
//
// The token stays in this page's memory only. After a reconnect the panel signs in again with
// it, so a coach whose server was restarted does not have to type it again.

import { el } from './model.js';
import { PlaybookEditor } from './editor.js';

// The server closes the socket on a frame beyond 65 536 bytes (docs/protocol.md); a playbook
// that would make one is refused here, with a message, instead.
const FRAME_LIMIT = 65536;
// A sign-in the server asks to repeat later is repeated by itself up to this wait; past it the
// refusal is shown, and the coach decides.
const MAX_RETRY_AFTER_S = 5;

export class CoachPanel {
  constructor(conn, doc = document) {
    this.conn = conn;
    this.$ = (id) => doc.getElementById(id);
    this.allowed = [];
    this.role = 'spectator';
    this.team = null;
    this.match = null;
    this.filledKey = null; // controlsKey() of what the controls show
    this.adaptation = null; // the control team's `adaptation` in the newest state frame
    this.learntShown = null; // the `version` of the learnt weights the inputs show
    this.token = null; // the last token the server accepted
    this.authId = null;
    this.retryTimer = null; // a sign-in repeated after the server's backoff
    this.reauthed = false;
    this.editor = new PlaybookEditor({
      textarea: this.$('editor-text'), gutter: this.$('editor-gutter'), marks: this.$('editor-marks'),
      list: this.$('diagnostics'), status: this.$('editor-status'),
    });
    this.buttons = [...doc.querySelectorAll('.coach [data-command]')];

    this.$('auth-form').addEventListener('submit', (e) => {
      e.preventDefault();
      const token = this.$('token').value.trim();
      if (token) this.auth(token);
    });
    this.$('timeout-button').addEventListener('click', () => this.command({ type: 'timeout' }, 'timeout called'));
    this.$('resume-button').addEventListener('click', () => this.command({ type: 'resume' }, 'play resumed'));
    this.$('force-play-button').addEventListener('click', () => {
      const play = this.$('force-play-select').value;
      if (play) this.command({ type: 'force_play', play }, `play forced: ${play}`);
    });
    this.$('weights-button').addEventListener('click', () => this.sendWeights());
    this.$('freeze-button').addEventListener('click', () => {
      const frozen = !(this.adaptation && this.adaptation.frozen);
      const done = frozen ? 'weights frozen' : 'weights thawed';
      this.command({ type: 'freeze_weights', frozen }, done);
    });
    this.$('reset-weights-button').addEventListener('click', () => {
      this.command({ type: 'reset_weights' }, "weights reset to the playbook's");
    });
    this.$('upload-button').addEventListener('click', () => this.upload());
    this.$('editor-load').addEventListener('click', () => this.loadPlaybook(this.$('editor-team').value));

    conn.addEventListener('message', (e) => this.onMessage(e.detail));
    conn.addEventListener('open', () => { this.reauthed = false; });
    conn.addEventListener('close', () => this.setAllowed([]));
    this.setAllowed([]);
  }

  /**
   * The match from `hello` or a `match` message: fills the play choice and the weights. A
   * `match` message about the other team leaves the controls (and weights being typed) alone.
   */
  setMatch(match) {
    this.match = match;
    if (this.controlsKey() !== this.filledKey) this.fillTeamControls();
  }

  /**
   * A live state frame: under ADAPT the inputs the coach has not typed in show the team's
   * current weights, and the freeze button says what it would do.
   */
  update(frame) {
    const t = this.controlTeam();
    const team = t && (frame.teams || []).find((x) => x.team === t.team);
    const a = (team && team.adaptation) || null;
    this.adaptation = a;
    this.$('freeze-button').textContent = a && a.frozen ? 'Thaw' : 'Freeze';
    this.$('weights-source').textContent = a
      ? `learnt weights (version ${a.version}${a.frozen ? ', frozen' : ''})` : '';
    if (!a || a.version === this.learntShown) return;
    this.learntShown = a.version;
    this.$('weights-inputs').querySelectorAll('input').forEach((input, i) => {
      if (input.dataset.edited || typeof a.weights[i] !== 'number') return;
      // Six significant digits: what the coach reads, and sends back with "Set weights".
      input.value = String(Number(a.weights[i].toPrecision(6)));
    });
  }

  controlsKey() {
    const t = this.controlTeam();
    return t ? JSON.stringify([t.team, t.plays, t.weights]) : '';
  }

  onMessage(msg) {
    if (msg.type === 'hello') {
      this.role = msg.role;
      this.team = msg.team;
      if (msg.match) this.setMatch(msg.match);
      this.setAllowed(msg.allowed || []);
      this.showIdentity();
      if (msg.role === 'coach') {
        if (this.authId !== null) {
          this.token = this.pendingToken;
          this.log(`signed in as the ${teamName(msg.team)} coach`, true);
          this.authId = null;
          this.$('editor-team').value = teamName(msg.team);
          if (!this.editor.text.trim()) this.loadPlaybook(teamName(msg.team));
        }
      } else if (this.token && !this.reauthed) {
        // A new connection starts as a spectator: sign in again with the accepted token.
        this.reauthed = true;
        this.auth(this.token, true);
      }
    } else if (msg.type === 'allowed') {
      this.setAllowed(msg.allowed || []);
    } else if (msg.type === 'error' && msg.id !== undefined && msg.id === this.authId) {
      this.authId = null;
      if (typeof msg.retry_after === 'number' && msg.retry_after <= MAX_RETRY_AFTER_S) {
        // The token was not checked (the backoff after a failed login): check it when the
        // server will. Only this refusal is retried, so a wrong token is never resent.
        const token = this.pendingToken;
        this.log(`sign-in waits ${msg.retry_after} s: ${msg.message}`, null);
        clearTimeout(this.retryTimer);
        this.retryTimer = setTimeout(() => this.auth(token), msg.retry_after * 1000);
        return;
      }
      this.log(`sign-in refused: ${msg.message || msg.code}`, false);
    }
  }

  auth(token, quiet = false) {
    if (!this.conn.connected) {
      this.log('not connected to the server', false);
      return;
    }
    clearTimeout(this.retryTimer); // a sign-in sent now replaces one waiting for the backoff
    this.pendingToken = token;
    // The answer to `auth` is a new `hello` (or an `error`), matched in onMessage; a late or
    // absent ack is of no interest, so the promise's outcome is ignored here.
    const sent = this.conn.send({ type: 'auth', token });
    this.authId = this.conn.lastSentId;
    sent.catch(() => {});
    if (!quiet) this.log('signing in…', null);
  }

  setAllowed(allowed) {
    this.allowed = allowed;
    for (const b of this.buttons) b.disabled = !allowed.includes(b.dataset.command);
    this.$('allowed-list').textContent = allowed.length ? allowed.join(', ') : 'nothing';
  }

  showIdentity() {
    this.$('coach-identity').textContent = this.role === 'coach'
      ? `Coach of ${teamName(this.team)}.` : 'Spectator: watching only.';
    this.$('coach-identity').dataset.role = this.role;
  }

  /** The team whose plays the controls offer: the coach's, or home for a spectator. */
  controlTeam() {
    if (!this.match) return null;
    const team = this.team === null || this.team === undefined ? 0 : this.team;
    return (this.match.teams || []).find((t) => t.team === team) || null;
  }

  fillTeamControls() {
    this.filledKey = this.controlsKey();
    const t = this.controlTeam();
    const plays = t ? t.plays || [] : [];
    const select = this.$('force-play-select');
    const chosen = select.value;
    select.replaceChildren(...plays.map((p) => el('option', { value: p, text: p })));
    if (plays.includes(chosen)) select.value = chosen;
    const grid = this.$('weights-inputs');
    grid.replaceChildren(...plays.flatMap((p, i) => {
      const id = `weight-${i}`;
      const w = t && Array.isArray(t.weights) ? t.weights[i] : undefined;
      const input = el('input', { id, type: 'number', step: 'any', 'data-play': p, value: w ?? '',
        oninput: () => { input.dataset.edited = 'true'; } });
      return [el('label', { for: id, text: p }), input];
    }));
    this.learntShown = null; // new inputs: the next state frame fills in the learnt weights
  }

  /** Sends `cmd`; whether the server carried it out. */
  async command(cmd, success) {
    try {
      await this.conn.send(cmd);
      this.log(success, true);
      return true;
    } catch (err) {
      this.log(`${cmd.type} refused: ${err.message}`, false);
      return false;
    }
  }

  async sendWeights() {
    const weights = {};
    const inputs = [...this.$('weights-inputs').querySelectorAll('input')];
    for (const input of inputs) {
      const w = Number(input.value);
      if (input.value.trim() === '' || !Number.isFinite(w)) {
        this.log(`the weight of ${input.dataset.play} is not a number`, false);
        return;
      }
      weights[input.dataset.play] = w;
    }
    if (await this.command({ type: 'set_weights', weights }, 'weights set')) {
      // What was typed is now the team's: the inputs follow its weights again.
      for (const input of inputs) delete input.dataset.edited;
    }
  }

  async loadPlaybook(team) {
    const status = this.$('editor-status');
    try {
      const res = await fetch(`/api/playbooks/${team}`);
      if (!res.ok) throw new Error(`HTTP ${res.status}`);
      const body = await res.json();
      this.editor.setText(body.source || '');
      status.textContent = `loaded the running ${team} playbook${body.path ? ` (${body.path})` : ''}`;
      delete status.dataset.ok;
    } catch (err) {
      status.textContent = `could not load the ${team} playbook: ${err.message}`;
      status.dataset.ok = 'false';
    }
  }

  async upload() {
    const status = this.$('editor-status');
    const cmd = { type: 'upload_playbook', source: this.editor.text };
    if (new TextEncoder().encode(JSON.stringify({ ...cmd, id: Number.MAX_SAFE_INTEGER })).length > FRAME_LIMIT) {
      status.textContent = 'the playbook is too large to upload (the limit is 64 KiB)';
      status.dataset.ok = 'false';
      return;
    }
    status.textContent = 'compiling on the server…';
    delete status.dataset.ok;
    try {
      const result = await this.conn.send(cmd);
      const d = result.diagnostics || {};
      this.editor.setDiagnostics(d);
      const counts = `${d.errors ?? 0} error(s), ${d.warnings ?? 0} warning(s)`;
      if (result.ok) {
        status.textContent = `accepted (${counts}): installed; the robots play it when play resumes`;
        status.dataset.ok = 'true';
      } else {
        // A playbook without errors can still be refused (another TEAM than the match's): the
        // server says why in `message`.
        status.textContent = `refused (${counts}): ${result.message || 'the running playbook stays'}`;
        status.dataset.ok = 'false';
      }
    } catch (err) {
      status.textContent = `upload refused: ${err.message}`;
      status.dataset.ok = 'false';
    }
  }

  /** One line in the command results list, newest first; ok null is neutral. */
  log(text, ok) {
    const list = this.$('coach-log');
    list.prepend(el('li', { 'data-ok': ok === null ? null : String(ok), text }));
    while (list.children.length > 8) list.lastChild.remove();
  }
}

function teamName(team) {
  return team === 1 ? 'away' : 'home';
}
