// An experiment's results in the page: the user opens the results.json that `huddle experiment
// FILE --out DIR` wrote (docs/experiments.md, "Results") and sees what the run's HTML report
// shows: the experiment's title, per measure its figures per configuration and the t-tests
// between every pair, each Breakdown's shares, how the trials ended, and every plot.
//
// The tables are built by pure functions (readResults, resultsTables: unit-tested under Node)
// with the HTML report's columns and number formats (experiment/report.cpp), so the two read
// alike. The file comes from the user's disk and is not trusted: its text only ever reaches the
// page as text nodes, and each plot's SVG as an <img> of a data: URL, an image, which runs no
// script and loads nothing (it is checked with DOMParser first, so a broken plot says so).

import { el } from './model.js';

// The shape this viewer reads (docs/experiments.md: `results_version` changes with it).
export const RESULTS_VERSION = 1;

// The pairs a tests table lists, as the HTML report (experiment/report.cpp, kMaxListedPairs):
// every pair of ten configurations; a sweep has far more.
const MAX_LISTED_PAIRS = 45;

const KINDS = ['scalar', 'samples', 'breakdown'];

// ---- reading the file ----------------------------------------------------------------------

/** A file that is not a results file of this version; the message says what and where. */
class NotResults extends Error {}

const typeName = (v) => (v === null ? 'null' : Array.isArray(v) ? 'an array'
  : typeof v === 'object' ? 'an object' : `a ${typeof v}`);

const TYPE_CHECKS = {
  string: (v) => typeof v === 'string',
  number: (v) => typeof v === 'number',
  'number or null': (v) => v === null || typeof v === 'number',
  array: Array.isArray,
  object: (v) => typeof v === 'object' && v !== null && !Array.isArray(v),
};

/** `obj[key]`, which must be of `type` (a TYPE_CHECKS key); `where` names `obj` in the file. */
function field(obj, key, type, where) {
  const value = obj[key];
  if (value === undefined) throw new NotResults(`${where || 'the file'} has no "${key}"`);
  if (!TYPE_CHECKS[type](value)) {
    const article = /^[aeiou]/.test(type) ? 'an' : 'a';
    const at = where ? `${where}.${key}` : key;
    throw new NotResults(`${at} is ${typeName(value)}, not ${article} ${type}`);
  }
  return value;
}

/** The objects of the array `obj[key]`, each with its place in the file ("measures[2]"). */
function entries(obj, key, where) {
  const list = field(obj, key, 'array', where);
  const prefix = where ? `${where}.${key}` : key;
  return list.map((item, i) => {
    const at = `${prefix}[${i}]`;
    if (!TYPE_CHECKS.object(item)) {
      throw new NotResults(`${at} is ${typeName(item)}, not an object`);
    }
    return [item, at];
  });
}

function checkTest(test, at) {
  field(test, 'first', 'string', at);
  field(test, 'second', 'string', at);
  for (const side of ['student', 'welch']) {
    const result = field(test, side, 'object', at);
    field(result, 'status', 'string', `${at}.${side}`);
    for (const key of ['t', 'df', 'p']) field(result, key, 'number', `${at}.${side}`);
  }
}

function checkMeasure(measure, at) {
  field(measure, 'name', 'string', at);
  const kind = field(measure, 'kind', 'string', at);
  if (!KINDS.includes(kind)) {
    throw new NotResults(`${at}.kind is "${kind}", not one of ${KINDS.join(', ')}`);
  }
  field(measure, 'unit', 'string', at);
  field(measure, 'description', 'string', at);
  for (const [row, rowAt] of entries(measure, 'configurations', at)) {
    field(row, 'configuration', 'string', rowAt);
    field(row, 'missing', 'number', rowAt);
    if (kind === 'breakdown') {
      field(row, 'total', 'number', rowAt);
      for (const [share, shareAt] of entries(row, 'shares', rowAt)) {
        field(share, 'name', 'string', shareAt);
        field(share, 'total', 'number', shareAt);
        field(share, 'share', 'number', shareAt);
      }
    } else {
      field(row, 'n', 'number', rowAt);
      for (const key of ['mean', 'stddev', 'ci_low', 'ci_high', 'min', 'max']) {
        field(row, key, 'number or null', rowAt);
      }
    }
  }
  if (kind === 'breakdown') return;
  for (const [test, testAt] of entries(measure, 'tests', at)) checkTest(test, testAt);
}

/** Throws NotResults unless `doc` has every part of a results file the view reads. */
function checkResults(doc) {
  const experiment = field(doc, 'experiment', 'object');
  field(experiment, 'name', 'string', 'experiment');
  field(experiment, 'title', 'string', 'experiment');
  field(experiment, 'seed', 'number', 'experiment');
  field(experiment, 'trials', 'number', 'experiment');
  field(experiment, 'confidence', 'number', 'experiment');
  for (const [configuration, at] of entries(experiment, 'configurations', 'experiment')) {
    field(configuration, 'name', 'string', at);
    const parameters = field(configuration, 'parameters', 'object', at);
    for (const key of Object.keys(parameters)) field(parameters, key, 'string', `${at}.parameters`);
  }
  for (const [ending, at] of entries(doc, 'endings')) {
    field(ending, 'configuration', 'string', at);
    field(ending, 'trials', 'number', at);
    const counts = field(ending, 'counts', 'object', at);
    for (const key of Object.keys(counts)) field(counts, key, 'number', `${at}.counts`);
  }
  for (const [measure, at] of entries(doc, 'measures')) checkMeasure(measure, at);
  for (const [plot, at] of entries(doc, 'plots')) {
    for (const key of ['id', 'title', 'svg']) field(plot, key, 'string', at);
  }
}

/**
 * Reads the text of a file the user opened: `{ results }`, the parsed results file, when it is
 * one of RESULTS_VERSION with every part the view shows; else `{ error }`, a sentence that
 * names the file and says what is wrong and where.
 */
export function readResults(text, name = 'the file') {
  let doc;
  try {
    doc = JSON.parse(text);
  } catch (err) {
    // A match log is JSON Lines: its first line alone is its header record (docs/log.md).
    let first = null;
    try {
      first = JSON.parse(text.slice(0, text.indexOf('\n')));
    } catch {
      // not a log either
    }
    if (first && first.type === 'header' && 'log_version' in first) {
      return { error: `${name} is a match log, not a results file: replay it instead` };
    }
    return { error: `${name} is not JSON (${err.message}), so not a results file` };
  }
  if (!TYPE_CHECKS.object(doc)) {
    return { error: `${name} holds ${typeName(doc)}, not a results file's object` };
  }
  if (doc.type === 'header' && 'log_version' in doc) {
    return { error: `${name} is a match log, not a results file: replay it instead` };
  }
  if (!('results_version' in doc)) {
    return { error: `${name} has no "results_version": not a results file` };
  }
  if (doc.results_version !== RESULTS_VERSION) {
    return {
      error: `${name} has results_version ${JSON.stringify(doc.results_version)}; ` +
        `this viewer reads version ${RESULTS_VERSION}`,
    };
  }
  try {
    checkResults(doc);
  } catch (err) {
    if (!(err instanceof NotResults)) throw err;
    return { error: `${name} is not a complete results file: ${err.message}` };
  }
  return { results: doc };
}

// ---- numbers as the HTML report writes them (experiment/report_format.h) -------------------

/** `x` with `decimals` digits after the point, never "-0.00". */
function fixed(x, decimals) {
  const text = x.toFixed(decimals);
  return /^-[0.]*$/.test(text) ? text.slice(1) : text;
}

/**
 * For people, as the report's `readable`: at least three significant digits and two decimals,
 * at most six decimals (31.06, 2.50, 0.0123), but no more significant digits than the file's
 * six (12345.7, not 12345.70: the file does not know the second decimal).
 */
export function readable(x) {
  if (!Number.isFinite(x) || x === 0) return '0.00';
  const magnitude = Math.floor(Math.log10(Math.abs(x)));
  const reportDecimals = Math.min(Math.max(2 - magnitude, 2), 6);
  const fileDecimals = Math.max(5 - magnitude, 0); // to the sixth significant digit
  return fixed(x, Math.min(reportDecimals, fileDecimals));
}

/** A p-value: four decimals, or "<0.0001". */
export const pValue = (p) => (p < 0.0001 ? '<0.0001' : fixed(p, 4));

/** A share as people write it: "90 %", "43.1 %". */
export function percent(share) {
  const text = fixed(share * 100, 1);
  return `${text.endsWith('.0') ? text.slice(0, -2) : text} %`;
}

// ---- the tables (experiment/report.cpp's, cell for cell) -----------------------------------

/** The line under the title: configurations, trials, seed and confidence. */
export function headline(results) {
  const e = results.experiment;
  const name = e.title ? `${e.title} (${e.name})` : e.name;
  const trials = `${e.trials} ${e.trials === 1 ? 'trial' : 'trials'} each`;
  return `${name}: ${e.configurations.length} configurations, ${trials}, seed ${e.seed}, ` +
    `intervals at ${percent(e.confidence)}`;
}

function unitAndKind(measure) {
  return `${measure.name} (${measure.unit ? `${measure.unit}, ` : ''}${measure.kind})`;
}

const withDescription = (caption, measure) =>
  (measure.description ? `${caption}: ${measure.description}` : caption);

const figure = (x) => (x === null ? '-' : readable(x));
const interval = (c) => (c.ci_low === null || c.ci_high === null ? '-'
  : `[${readable(c.ci_low)}, ${readable(c.ci_high)}]`);

function figuresTable(results, measure) {
  const samples = measure.kind === 'samples';
  // "fastest" and "slowest" for a time a trial takes, as the papers' figures say it.
  const trialTime = measure.kind === 'scalar' && measure.unit === 's';
  return {
    kind: 'figures',
    measure: measure.name,
    caption: withDescription(unitAndKind(measure), measure),
    header: ['configuration', samples ? 'samples' : 'n', samples ? 'trials without' : 'missing',
      'mean', `${percent(results.experiment.confidence)} interval`, 'stddev',
      trialTime ? 'fastest' : 'min', trialTime ? 'slowest' : 'max'],
    rows: measure.configurations.map((c) => ({
      key: c.configuration,
      cells: [c.configuration, String(c.n), String(c.missing), figure(c.mean),
        interval(c), figure(c.stddev), figure(c.min), figure(c.max)],
    })),
    note: '',
  };
}

const STATISTIC = { too_few: 'too few', no_variance: 'constant' };

function testCells(test, dfDecimals) {
  return [test.status === 'ok' ? fixed(test.t, 3) : STATISTIC[test.status] || test.status,
    test.status === 'too_few' ? '-' : fixed(test.df, dfDecimals), pValue(test.p)];
}

function testsTable(measure) {
  const listed = measure.tests.slice(0, MAX_LISTED_PAIRS);
  return {
    kind: 'tests',
    measure: measure.name,
    caption: `${measure.name}: two-tailed t-tests between configurations`,
    header: ['pair', 'Student t', 'df', 'p', 'Welch t', 'df', 'p'],
    rows: listed.map((t) => ({
      key: `${t.first} vs ${t.second}`,
      cells: [`${t.first} vs ${t.second}`, ...testCells(t.student, 0), ...testCells(t.welch, 1)],
    })),
    note: measure.tests.length > listed.length ? `the first ${listed.length} of ` +
      `${measure.tests.length} pairs; results.json has them all` : '',
  };
}

function sharesTable(measure) {
  const first = measure.configurations[0];
  return {
    kind: 'shares',
    measure: measure.name,
    caption: withDescription(`${unitAndKind(measure)}, share of the total`, measure),
    header: ['configuration', 'total', ...(first ? first.shares.map((s) => s.name) : [])],
    rows: measure.configurations.map((c) => ({
      key: c.configuration,
      cells: [c.configuration, readable(c.total), ...c.shares.map((s) => percent(s.share))],
    })),
    note: '',
  };
}

function endingsTable(results) {
  const first = results.endings[0];
  const names = first ? Object.keys(first.counts) : [];
  return {
    kind: 'endings',
    measure: '',
    caption: 'endings: how the trials ended',
    header: ['configuration', 'trials', ...names],
    rows: results.endings.map((e) => ({
      key: e.configuration,
      cells: [e.configuration, String(e.trials), ...names.map((n) => String(e.counts[n] ?? 0))],
    })),
    note: '',
  };
}

/**
 * Every table of the results, in the report's order: per measure its figures and its tests (a
 * Breakdown its shares instead), then the endings. Each is `{ kind, measure, caption, header,
 * rows: [{ key, cells }], note }`: `kind` figures, tests, shares or endings; `key` the row's
 * configuration, or "A vs B" for a pair; `cells` the texts shown.
 */
export function resultsTables(results) {
  const tables = [];
  for (const measure of results.measures) {
    if (measure.kind === 'breakdown') {
      tables.push(sharesTable(measure));
      continue;
    }
    tables.push(figuresTable(results, measure));
    if (measure.tests.length) tables.push(testsTable(measure));
  }
  tables.push(endingsTable(results));
  return tables;
}

/** A configuration's parameters as one line: "playbook = dsi.play, scheme = plays". */
export const parametersText = (configuration) =>
  Object.entries(configuration.parameters).map(([k, v]) => `${k} = ${v}`).join(', ');

// ---- the view ------------------------------------------------------------------------------

/**
 * The results view (index.html's #results-view) and the "Open results…" file input beside the
 * replay (#results-file, its status line #results-status); a file dropped anywhere on the page
 * is opened the same way. A file that is not a results file changes nothing but the status
 * line; a good one fires `opened` ({ results, name }) once the view is built, for main.js to
 * show it in place of the live view.
 */
export class ResultsView extends EventTarget {
  constructor(doc = document) {
    super();
    this.doc = doc;
    this.$ = (id) => doc.getElementById(id);
    this.results = null;
    this.name = null;
    const input = this.$('results-file');
    input.addEventListener('change', async () => {
      const file = input.files && input.files[0];
      input.value = ''; // so that choosing the same file again opens it again
      if (file) this.open(file.name, await file.text());
    });
    // Only drags that carry files: a text dragged into the editor stays the editor's. Without
    // this a dropped file would replace the page.
    const carriesFiles = (e) => !!e.dataTransfer && [...e.dataTransfer.types].includes('Files');
    doc.addEventListener('dragover', (e) => {
      if (carriesFiles(e)) e.preventDefault();
    });
    doc.addEventListener('drop', async (e) => {
      if (!carriesFiles(e)) return;
      e.preventDefault();
      const file = e.dataTransfer.files[0];
      if (file) this.open(file.name, await file.text());
    });
  }

  status(text, ok) {
    const s = this.$('results-status');
    s.textContent = text;
    if (ok === undefined) delete s.dataset.ok;
    else s.dataset.ok = String(ok);
  }

  /** Reads `text`, the file `name`; shows its results, or says why it cannot. */
  open(name, text) {
    const { results, error } = readResults(text, name);
    if (error) {
      this.status(error, false);
      return;
    }
    this.results = results;
    this.name = name;
    this.render();
    const plots = results.plots.length;
    this.status(`${name}: ${results.measures.length} measure(s), ${plots} plot(s)`, true);
    this.dispatchEvent(new CustomEvent('opened', { detail: { results, name } }));
  }

  render() {
    const r = this.results;
    this.$('results-title').textContent = r.experiment.title || r.experiment.name;
    this.$('results-headline').textContent = headline(r);
    this.$('results-configurations').replaceChildren(...r.experiment.configurations.map((c) => {
      const parameters = parametersText(c);
      return el('li', { 'data-configuration': c.name }, el('b', { text: c.name }),
        parameters ? `: ${parameters}` : '');
    }));
    this.$('results-tables').replaceChildren(...resultsTables(r).map(tableElement));
    this.$('results-plots').replaceChildren(...r.plots.map((p) => this.plotElement(p)));
  }

  /** A plot as an image of its SVG, or, when its SVG does not parse, a line that says so. */
  plotElement(plot) {
    const parsed = new DOMParser().parseFromString(plot.svg, 'image/svg+xml');
    const root = parsed.documentElement;
    const broken = parsed.getElementsByTagName('parsererror').length > 0 ||
      root.localName !== 'svg' || root.namespaceURI !== 'http://www.w3.org/2000/svg';
    const message = `plot ${plot.id}: its SVG is not a valid SVG document`;
    const body = broken
      ? el('p', { class: 'plot-error', text: message })
      : el('img', {
        src: `data:image/svg+xml;charset=utf-8,${encodeURIComponent(plot.svg)}`, alt: plot.title,
        // The SVG's own size, so the image takes it (at most the column's width, style.css).
        ...svgSize(root),
      });
    return el('figure', { class: 'plot', 'data-plot': plot.id }, body);
  }
}

/** The width and height attributes an <img> takes from an SVG root, when it has them. */
function svgSize(root) {
  const size = {};
  for (const key of ['width', 'height']) {
    const value = parseFloat(root.getAttribute(key));
    if (value > 0) size[key] = String(Math.round(value));
  }
  return size;
}

function tableElement(table) {
  return el('section', { class: 'results-table' },
    el('table', { 'data-kind': table.kind, 'data-measure': table.measure || null },
      el('caption', { text: table.caption }),
      el('thead', {}, el('tr', {}, table.header.map((h) => el('th', { scope: 'col', text: h })))),
      el('tbody', {}, table.rows.map((row) => el('tr', { 'data-key': row.key },
        row.cells.map((cell, i) => el(i === 0 ? 'th' : 'td', i === 0 ? { scope: 'row', text: cell }
          : { text: cell })))))),
    table.note ? el('p', { class: 'note', text: table.note }) : null);
}
