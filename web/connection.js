// The WebSocket to the server (docs/protocol.md), with a visible state and automatic reconnect.
//
// One Connection per page. It dials the same origin's /ws, hands every server message to the
// `message` listeners, and when the socket closes for any reason it dials again after a delay
// that doubles from 0.25 s up to 5 s (with a little random jitter, so many viewers restarted
// together do not all knock at once), and resets to 0.25 s once a `hello` has arrived: a server
// that accepts the socket and then drops it at once is not hammered.
//
// Commands carry an `id`; send() returns a promise that settles with the server's answer to
// that id (`ack` or `upload_result` resolve it, `error` rejects it), or rejects when the
// connection drops first.

const MIN_DELAY_MS = 250;
const MAX_DELAY_MS = 5000;
// A command the server never answers (it always answers) would otherwise wait forever.
const COMMAND_TIMEOUT_MS = 15000;

export class Connection extends EventTarget {
  /** @param {HTMLElement} indicator the element whose data-state and text show the connection */
  constructor(indicator, indicatorText) {
    super();
    this.indicator = indicator;
    this.indicatorText = indicatorText;
    this.socket = null;
    this.delay = MIN_DELAY_MS;
    this.nextId = 1;
    this.pending = new Map(); // id -> {resolve, reject, timer}
    this.retryTimer = null;
    this.countdownTimer = null;
  }

  /** The WebSocket address: same host and port as the page, ws or wss to match http(s). */
  static url() {
    const scheme = location.protocol === 'https:' ? 'wss:' : 'ws:';
    return `${scheme}//${location.host}/ws`;
  }

  start() {
    this.dial();
  }

  get connected() {
    return this.socket !== null && this.socket.readyState === WebSocket.OPEN;
  }

  dial() {
    this.setState('connecting', 'connecting…');
    let socket;
    try {
      socket = new WebSocket(Connection.url());
    } catch (err) {
      this.scheduleRetry();
      return;
    }
    this.socket = socket;
    socket.addEventListener('open', () => {
      if (this.socket !== socket) return;
      this.setState('connected', 'connected');
      this.dispatchEvent(new Event('open'));
    });
    socket.addEventListener('message', (e) => {
      if (this.socket !== socket) return;
      if (typeof e.data !== 'string') return; // the protocol sends text frames only
      let msg;
      try {
        msg = JSON.parse(e.data);
      } catch {
        return;
      }
      if (msg === null || typeof msg !== 'object') return;
      if (msg.type === 'hello') this.delay = MIN_DELAY_MS;
      this.settle(msg);
      this.dispatchEvent(new CustomEvent('message', { detail: msg }));
    });
    // `error` is always followed by `close`; the retry is scheduled there, once.
    socket.addEventListener('close', () => {
      if (this.socket !== socket) return;
      this.socket = null;
      this.failPending('the connection closed');
      this.dispatchEvent(new Event('close'));
      this.scheduleRetry();
    });
  }

  scheduleRetry() {
    const wait = Math.min(this.delay, MAX_DELAY_MS) * (0.85 + 0.3 * Math.random());
    this.delay = Math.min(this.delay * 2, MAX_DELAY_MS);
    const due = performance.now() + wait;
    const tick = () => {
      const left = Math.max(0, due - performance.now()) / 1000;
      this.setState('disconnected', `disconnected: retrying in ${left.toFixed(1)} s`);
    };
    tick();
    clearInterval(this.countdownTimer);
    this.countdownTimer = setInterval(tick, 100);
    clearTimeout(this.retryTimer);
    this.retryTimer = setTimeout(() => {
      clearInterval(this.countdownTimer);
      this.dial();
    }, wait);
  }

  setState(state, text) {
    this.indicator.dataset.state = state;
    this.indicatorText.textContent = text;
  }

  /**
   * Sends a command. Resolves with the server's ack or upload_result for it; rejects with an
   * Error whose `code` is the server's error code (or `disconnected`).
   */
  send(command) {
    if (!this.connected) {
      const err = new Error('not connected to the server');
      err.code = 'disconnected';
      return Promise.reject(err);
    }
    const id = this.nextId++;
    this.lastSentId = id;
    const msg = { ...command, id };
    return new Promise((resolve, reject) => {
      const timer = setTimeout(() => {
        this.pending.delete(id);
        const err = new Error('the server did not answer');
        err.code = 'timeout';
        reject(err);
      }, COMMAND_TIMEOUT_MS);
      this.pending.set(id, { resolve, reject, timer });
      this.socket.send(JSON.stringify(msg));
    });
  }

  /** Settles the promise of the command a reply names by its id. */
  settle(msg) {
    if (typeof msg.id !== 'number' || !this.pending.has(msg.id)) return;
    if (msg.type !== 'ack' && msg.type !== 'upload_result' && msg.type !== 'error') return;
    const { resolve, reject, timer } = this.pending.get(msg.id);
    clearTimeout(timer);
    this.pending.delete(msg.id);
    if (msg.type === 'error') {
      const err = new Error(msg.message || msg.code);
      err.code = msg.code;
      reject(err);
    } else {
      resolve(msg);
    }
  }

  failPending(why) {
    for (const { reject, timer } of this.pending.values()) {
      clearTimeout(timer);
      const err = new Error(why);
      err.code = 'disconnected';
      reject(err);
    }
    this.pending.clear();
  }
}
