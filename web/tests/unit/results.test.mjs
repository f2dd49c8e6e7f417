// An experiment's results file read and laid out as the viewer shows it (web/results.js): what
// is refused and the message that says why, the tables' cells as the HTML report writes them
// (experiment/report.cpp), and the numbers' formats.

import assert from 'node:assert/strict';
import test from 'node:test';

import { headline, parametersText, pValue, percent, readResults, readable, resultsTables }
  from '../../results.js';

const stats = (configuration, n, missing, mean, stddev, low, high, min, max) => ({
  configuration, n, missing, mean, stddev, ci_low: low, ci_high: high, min, max,
});

const ttest = (status, t, df, p) => ({ status, t, df, p });

/** A results file of the shape docs/experiments.md describes: two configurations, 3 measures. */
function sample() {
  return {
    results_version: 1,
    experiment: {
      name: 'ball_advancement', title: 'Ball advancement', seed: 7, trials: 3, confidence: 0.9,
      sweep_axes: [],
      configurations: [
        { name: 'DSI', parameters: { playbook: 'ball_advancement_dsi.play' } },
        { name: 'DMI', parameters: { playbook: 'ball_advancement_dmi.play', scheme: 'plays' } },
      ],
    },
    endings: [
      { configuration: 'DSI', trials: 3, counts: { goal: 2, back_line: 1, time_limit: 0 } },
      { configuration: 'DMI', trials: 3, counts: { goal: 2, back_line: 0, time_limit: 1 } },
    ],
    measures: [
      {
        name: 'completion_seconds', kind: 'scalar', unit: 's', description: 'time to the goal',
        configurations: [stats('DSI', 3, 0, 31, 1, 29.3141, 32.6859, 30, 32),
          stats('DMI', 1, 2, 35, null, null, null, 35, 35)],
        tests: [{ first: 'DSI', second: 'DMI', student: ttest('too_few', 0, 0, 1),
          welch: ttest('too_few', 0, 0, 1) }],
      },
      {
        name: 'between_role_changes', kind: 'samples', unit: 's', description: '',
        bins: { low: 0, width: 2, count: 5 },
        configurations: [
          { ...stats('DSI', 3, 1, 1.86667, 1.80370, -2.61083, 6.34416, 0.5, 3.9), histogram: [2, 1] },
          { ...stats('DMI', 2, 1, 8.795, 1.70413, 1.18632, 16.4037, 7.6, 9.99), histogram: [0, 2] },
        ],
        tests: [{ first: 'DSI', second: 'DMI', student: ttest('ok', -4.74342, 3, 0.0177719),
          welch: ttest('ok', -4.33013, 1.68421, 0.000012) }],
      },
      {
        name: 'time_per_play', kind: 'breakdown', unit: 's', description: 'time in each play',
        configurations: [
          { configuration: 'DSI', missing: 0, total: 93,
            shares: [{ name: 'DSI', total: 93, share: 1 }, { name: 'DMI', total: 0, share: 0 }] },
          { configuration: 'DMI', missing: 0, total: 132,
            shares: [{ name: 'DSI', total: 0, share: 0 }, { name: 'DMI', total: 132, share: 1 }] },
        ],
      },
    ],
    plots: [{ id: 'bars-completion_seconds', title: 'completion_seconds: mean', svg: '<svg/>' }],
  };
}

const read = (doc, name = 'r.json') => readResults(JSON.stringify(doc), name);

test('a results file is read whole', () => {
  const { results, error } = read(sample());
  assert.equal(error, undefined);
  assert.deepEqual(results, sample());
});

test('what is not a results file is refused with the file named and the reason', () => {
  const refused = (text, message) => assert.equal(readResults(text, 'r.json').error, message);
  assert.match(readResults('{"results_version": 1,', 'r.json').error,
    /^r\.json is not JSON \(.+\), so not a results file$/);
  const log = [{ type: 'header', log_version: 2, profile: 'legged' }, { type: 'state', t: 0 }]
    .map((r) => JSON.stringify(r)).join('\n');
  refused(log, 'r.json is a match log, not a results file: replay it instead');
  refused(JSON.stringify({ type: 'header', log_version: 2 }),
    'r.json is a match log, not a results file: replay it instead');
  refused('[1, 2]', 'r.json holds an array, not a results file\'s object');
  refused('{"name": "x"}', 'r.json has no "results_version": not a results file');
  refused(JSON.stringify({ ...sample(), results_version: 2 }),
    'r.json has results_version 2; this viewer reads version 1');
});

test('a missing or mistyped part is named by where it is in the file', () => {
  const broken = (mend, message) => {
    const doc = sample();
    mend(doc);
    assert.equal(read(doc).error, `r.json is not a complete results file: ${message}`);
  };
  broken((d) => delete d.plots, 'the file has no "plots"');
  broken((d) => delete d.experiment.title, 'experiment has no "title"');
  broken((d) => { d.experiment.configurations[1].parameters.scheme = 2; },
    'experiment.configurations[1].parameters.scheme is a number, not a string');
  broken((d) => delete d.measures[1].configurations[0].mean,
    'measures[1].configurations[0] has no "mean"');
  broken((d) => { d.measures[0].configurations[1].ci_low = 'low'; },
    'measures[0].configurations[1].ci_low is a string, not a number or null');
  broken((d) => { d.measures[2].kind = 'pie'; },
    'measures[2].kind is "pie", not one of scalar, samples, breakdown');
  broken((d) => delete d.measures[2].configurations[1].shares[0].share,
    'measures[2].configurations[1].shares[0] has no "share"');
  broken((d) => delete d.measures[1].tests[0].welch.p, 'measures[1].tests[0].welch has no "p"');
  broken((d) => { d.measures[0].tests = {}; }, 'measures[0].tests is an object, not an array');
  broken((d) => { d.endings[0].counts.goal = null; },
    'endings[0].counts.goal is null, not a number');
  broken((d) => { d.plots[0] = 'svg'; }, 'plots[0] is a string, not an object');
  broken((d) => delete d.plots[0].svg, 'plots[0] has no "svg"');
});

test('the headline and the configurations read as the report\'s', () => {
  const results = sample();
  assert.equal(headline(results), 'Ball advancement (ball_advancement): 2 configurations, ' +
    '3 trials each, seed 7, intervals at 90 %');
  assert.equal(parametersText(results.experiment.configurations[1]),
    'playbook = ball_advancement_dmi.play, scheme = plays');
});

const cells = (table) => table.rows.map((r) => r.cells);

test('per measure its figures and tests, a breakdown its shares, then the endings', () => {
  const tables = resultsTables(sample());
  assert.deepEqual(tables.map((t) => [t.kind, t.measure]), [
    ['figures', 'completion_seconds'], ['tests', 'completion_seconds'],
    ['figures', 'between_role_changes'], ['tests', 'between_role_changes'],
    ['shares', 'time_per_play'], ['endings', '']]);
  const [times, timeTests, samples, sampleTests, shares, endings] = tables;
  assert.equal(times.caption, 'completion_seconds (s, scalar): time to the goal');
  assert.deepEqual(times.header, ['configuration', 'n', 'missing', 'mean', '90 % interval',
    'stddev', 'fastest', 'slowest']);
  assert.deepEqual(cells(times), [
    ['DSI', '3', '0', '31.00', '[29.31, 32.69]', '1.00', '30.00', '32.00'],
    ['DMI', '1', '2', '35.00', '-', '-', '35.00', '35.00']]);
  assert.deepEqual(times.rows.map((r) => r.key), ['DSI', 'DMI']);
  assert.deepEqual(cells(timeTests), [['DSI vs DMI', 'too few', '-', '1.0000', 'too few', '-', '1.0000']]);
  assert.equal(timeTests.rows[0].key, 'DSI vs DMI');
  assert.equal(samples.caption, 'between_role_changes (s, samples)');
  assert.deepEqual(samples.header.slice(0, 3), ['configuration', 'samples', 'trials without']);
  assert.deepEqual(samples.header.slice(6), ['min', 'max'], 'fastest and slowest only for a trial\'s time');
  assert.deepEqual(cells(samples)[0], ['DSI', '3', '1', '1.87', '[-2.61, 6.34]', '1.80', '0.500', '3.90']);
  assert.deepEqual(cells(sampleTests), [['DSI vs DMI', '-4.743', '3', '0.0178', '-4.330', '1.7', '<0.0001']]);
  assert.equal(shares.caption, 'time_per_play (s, breakdown), share of the total: time in each play');
  assert.deepEqual(shares.header, ['configuration', 'total', 'DSI', 'DMI']);
  assert.deepEqual(cells(shares), [['DSI', '93.00', '100 %', '0 %'], ['DMI', '132.00', '0 %', '100 %']]);
  assert.deepEqual(endings.header, ['configuration', 'trials', 'goal', 'back_line', 'time_limit']);
  assert.deepEqual(cells(endings), [['DSI', '3', '2', '1', '0'], ['DMI', '3', '2', '0', '1']]);
});

test('a sweep\'s tests list the report\'s first 45 pairs and say where the rest are', () => {
  const doc = sample();
  const pair = doc.measures[0].tests[0];
  doc.measures[0].tests = Array.from({ length: 50 }, (_, i) => ({ ...pair, second: `c${i}` }));
  const tests = resultsTables(doc)[1];
  assert.equal(tests.rows.length, 45);
  assert.equal(tests.rows[44].key, 'DSI vs c44');
  assert.equal(tests.note, 'the first 45 of 50 pairs; results.json has them all');
  assert.equal(resultsTables(sample())[1].note, '');
});

test('numbers read as the report writes them, with no more digits than the file has', () => {
  assert.equal(readable(31.06), '31.06');
  assert.equal(readable(2.5), '2.50');
  assert.equal(readable(0.0123), '0.0123');
  assert.equal(readable(0.000012), '0.000012');
  assert.equal(readable(1234.5), '1234.50');
  assert.equal(readable(12345.7), '12345.7', 'six significant digits, as in the file');
  assert.equal(readable(1234570), '1234570');
  assert.equal(readable(0), '0.00');
  assert.equal(readable(-0.001), '-0.00100');
  assert.equal(readable(-0.0000001), '0.000000', 'never a negative zero');
  assert.equal(pValue(0.048), '0.0480');
  assert.equal(pValue(0.00009), '<0.0001');
  assert.equal(percent(0.9), '90 %');
  assert.equal(percent(0.430556), '43.1 %');
  assert.equal(percent(0.95), '95 %');
});
