// What the browser tests need around the page: a real `huddle serve` on a free loopback port
// (stopped and started again on the same port for the reconnect test), and Debian's Chromium
// driven by playwright-core on a fresh profile, everything written under the build tree.
//
// Environment:
//   HUDDLE_BIN        the huddle executable (default: build/dev/huddle from the repository root)
//   HUDDLE_ARTIFACTS  where screenshots, server output, logs, the browser profile and TMPDIR go
//                     (default: web-test-artifacts beside the executable, i.e. in its build tree)

import { spawn } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

export const REPO_ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
export const HUDDLE_BIN = path.resolve(REPO_ROOT, process.env.HUDDLE_BIN || 'build/dev/huddle');
export const ARTIFACTS = path.resolve(
  process.env.HUDDLE_ARTIFACTS || path.join(path.dirname(HUDDLE_BIN), 'web-test-artifacts'));
export const CHROMIUM = '/usr/bin/chromium';

// Headless Debian Chromium as root, with no network beyond loopback: without the
// background-networking flags it keeps trying to reach Google's hosts and fails at every start.
const CHROMIUM_ARGS = ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];

export const TOKENS = { home: 'home-coach-token-for-tests', away: 'away-coach-token-for-tests' };

/** Starts from an empty artefacts folder and points TMPDIR into it (Playwright leaves temp files). */
export function prepareArtifacts() {
  fs.rmSync(ARTIFACTS, { recursive: true, force: true });
  for (const dir of ['tmp', 'logs', 'screenshots']) fs.mkdirSync(path.join(ARTIFACTS, dir), { recursive: true });
  process.env.TMPDIR = path.join(ARTIFACTS, 'tmp');
}

export function screenshotPath(name) {
  return path.join(ARTIFACTS, 'screenshots', `${name}.png`);
}

/** A port that was free a moment ago on 127.0.0.1. */
export function freePort() {
  return new Promise((resolve, reject) => {
    const s = net.createServer();
    s.once('error', reject);
    s.listen(0, '127.0.0.1', () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
  });
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/** One `huddle serve` process. */
export class HuddleServer {
  constructor(port, { speed = 4 } = {}) {
    this.port = port;
    this.speed = speed;
    this.child = null;
    this.runs = 0;
    this.url = `http://127.0.0.1:${port}/`;
  }

  /** Starts the server and waits until its API answers. */
  async start() {
    if (!fs.existsSync(HUDDLE_BIN)) throw new Error(`no huddle executable at ${HUDDLE_BIN} (set HUDDLE_BIN)`);
    this.runs++;
    const out = fs.openSync(path.join(ARTIFACTS, `server-${this.runs}.log`), 'w');
    this.child = spawn(HUDDLE_BIN, ['serve', '--port', String(this.port), '--speed', String(this.speed),
      '--seed', '1', '--home-token', TOKENS.home, '--away-token', TOKENS.away,
      '--log-dir', path.join(ARTIFACTS, 'logs'), '--web-root', path.join(REPO_ROOT, 'web')],
    { cwd: REPO_ROOT, stdio: ['ignore', out, out] });
    fs.closeSync(out);
    const child = this.child;
    let exited = null;
    child.once('exit', (code, signal) => { exited = { code, signal }; });
    const deadline = Date.now() + 30000;
    while (Date.now() < deadline) {
      if (exited) throw new Error(`huddle serve exited at start (${JSON.stringify(exited)}); see server-${this.runs}.log`);
      try {
        const res = await fetch(`${this.url}api/match`);
        if (res.ok) return;
      } catch {
        // not listening yet
      }
      await sleep(100);
    }
    throw new Error('huddle serve did not answer within 30 s');
  }

  /** Stops it with SIGTERM (the clean shutdown that completes the match log) and waits. */
  async stop() {
    const child = this.child;
    if (!child || child.exitCode !== null || child.signalCode !== null) return;
    const exited = new Promise((resolve) => child.once('exit', resolve));
    child.kill('SIGTERM');
    const timer = setTimeout(() => child.kill('SIGKILL'), 10000);
    await exited;
    clearTimeout(timer);
    this.child = null;
  }
}

/** Chromium on a fresh profile folder under the artefacts; resolves to the browser context. */
export async function launchBrowser() {
  let chromium;
  try {
    ({ chromium } = await import('playwright-core'));
  } catch {
    throw new Error('playwright-core is not installed: run scripts/install-deps.sh --browser');
  }
  if (!fs.existsSync(CHROMIUM)) throw new Error(`no ${CHROMIUM}: run scripts/install-deps.sh --browser`);
  const profile = path.join(ARTIFACTS, 'profile');
  fs.rmSync(profile, { recursive: true, force: true });
  return chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    headless: true,
    args: CHROMIUM_ARGS,
    viewport: { width: 1500, height: 1100 },
    env: { ...process.env, TMPDIR: process.env.TMPDIR },
  });
}
