// What the browser tests need around the page: a real `huddle serve` on a loopback port it
// chooses itself (`--port 0`; stopped and started again on that port for the reconnect test),
// an experiment's results file made by a real `huddle experiment`, and Debian's Chromium driven
// by playwright-core on a fresh profile, everything written under the build tree.
//
// Environment:
//   HUDDLE_BIN        the huddle executable (default: build/dev/huddle from the repository root)
//   HUDDLE_ARTIFACTS  where screenshots, server output, logs, the browser profile and TMPDIR go
//                     (default: web-test-artifacts beside the executable, i.e. in its build tree)

import { spawn } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

export const REPO_ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
export const HUDDLE_BIN = process.env.HUDDLE_BIN
  ? path.resolve(process.env.HUDDLE_BIN) : path.join(REPO_ROOT, 'build/dev/huddle');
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

// What `huddle serve` prints once it listens (server/serve.cpp), naming the port it holds.
const SERVING = /^Huddle serving http:\/\/127\.0\.0\.1:(\d+)\/$/m;

/**
 * One `huddle serve` process: the first start takes any free port, a restart the same one. At
 * twice real time: the coach's steps in a timeout (an upload, a forced play, a resume) must end
 * before the timeout ends by itself, 120 s of match time later, and at 2x that is a minute of
 * wall time, room for a loaded machine.
 */
export class HuddleServer {
  /** `args`: more flags of `huddle serve` (another playbook: `--home FILE`, from the root). */
  constructor({ speed = 2, args = [] } = {}) {
    this.port = 0;
    this.speed = speed;
    this.args = args;
    this.child = null;
    this.runs = 0;
    this.url = null;
  }

  /** Starts the server and waits until it says it serves (it listens by then). */
  async start() {
    if (!fs.existsSync(HUDDLE_BIN)) throw new Error(`no huddle executable at ${HUDDLE_BIN} (set HUDDLE_BIN)`);
    this.runs++;
    const logName = `server-${this.runs}.log`;
    const out = fs.createWriteStream(path.join(ARTIFACTS, logName));
    this.child = spawn(HUDDLE_BIN, ['serve', '--bind', '127.0.0.1', '--port', String(this.port),
      '--speed', String(this.speed), '--seed', '1', '--home-token', TOKENS.home,
      '--away-token', TOKENS.away, '--log-dir', path.join(ARTIFACTS, 'logs'),
      '--web-root', path.join(REPO_ROOT, 'web'), ...this.args],
    { cwd: REPO_ROOT, stdio: ['ignore', 'pipe', 'pipe'] });
    const child = this.child;
    // Both streams go to the one file, closed once the process and its streams are done.
    child.stderr.pipe(out, { end: false });
    child.once('close', () => out.end());
    let printed = '';
    const port = await new Promise((resolve, reject) => {
      // Generous: only a hung server ends the wait.
      const timer = setTimeout(() => reject(new Error(`huddle serve did not say it serves within 60 s; see ${logName}`)), 60000);
      child.stdout.on('data', (chunk) => {
        out.write(chunk);
        printed += chunk;
        const m = SERVING.exec(printed);
        if (m) {
          clearTimeout(timer);
          resolve(Number(m[1]));
        }
      });
      child.once('exit', (code, signal) => {
        clearTimeout(timer);
        reject(new Error(`huddle serve exited at start (${JSON.stringify({ code, signal })}); see ${logName}`));
      });
    });
    if (this.port !== 0 && port !== this.port) throw new Error(`huddle serve took port ${port}, not ${this.port}`);
    this.port = port;
    this.url = `http://127.0.0.1:${port}/`;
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

// A small experiment of the experiment library's tests: a few short trials, seconds to run.
const SMALL_EXPERIMENT = 'tests/experiment/testdata/small_trials.toml';

/**
 * Runs `huddle experiment` on SMALL_EXPERIMENT into <artefacts>/results (its output beside it,
 * in experiment.log); resolves to the path of the results.json it wrote. Started once, at the
 * session's start, it runs while the match plays.
 */
export function makeResults() {
  const out = path.join(ARTIFACTS, 'results');
  const logName = 'experiment.log';
  const log = fs.openSync(path.join(ARTIFACTS, logName), 'w');
  // One trial at a time: the other core is the match's and the browser's.
  const child = spawn(HUDDLE_BIN, ['experiment', SMALL_EXPERIMENT, '--out', out, '-j', '1'],
    { cwd: REPO_ROOT, stdio: ['ignore', log, log] });
  return new Promise((resolve, reject) => {
    child.once('error', reject);
    child.once('exit', (code, signal) => {
      fs.closeSync(log);
      const how = JSON.stringify({ code, signal });
      if (code === 0) resolve(path.join(out, 'results.json'));
      else reject(new Error(`huddle experiment ${SMALL_EXPERIMENT} failed (${how}); see ${logName}`));
    });
  });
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
