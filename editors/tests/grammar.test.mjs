// The VS Code extension's TextMate grammar (editors/vscode/syntaxes/), run by the tokenizer VS
// Code itself uses (vscode-textmate with the Oniguruma regex engine): every token of every
// shipped playbook gets a scope of its own, none is marked invalid, every keyword of the
// language's ANTLR grammar is highlighted as one, and names are scoped by what they name.
//
// Run: node --test (from editors/tests), or ctest -R EditorGrammar from the build tree.

import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';
import { before, test } from 'node:test';

import oniguruma from 'vscode-oniguruma';
import textmate from 'vscode-textmate';

const require = createRequire(import.meta.url);
const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const SCOPE = 'source.huddle-playbook';
let grammar;

before(async () => {
  const wasm = fs.readFileSync(require.resolve('vscode-oniguruma/release/onig.wasm'));
  await oniguruma.loadWASM(wasm.buffer.slice(wasm.byteOffset, wasm.byteOffset + wasm.byteLength));
  const registry = new textmate.Registry({
    onigLib: Promise.resolve({
      createOnigScanner: (patterns) => new oniguruma.OnigScanner(patterns),
      createOnigString: (s) => new oniguruma.OnigString(s),
    }),
    loadGrammar: async (scopeName) => {
      if (scopeName !== SCOPE) return null;
      const file = path.join(root, 'editors/vscode/syntaxes/playbook.tmLanguage.json');
      return textmate.parseRawGrammar(fs.readFileSync(file, 'utf8'), file);
    },
  });
  grammar = await registry.loadGrammar(SCOPE);
});

/** Every token of `text`: its line (1-based), text and innermost scope. */
function tokenize(text) {
  const tokens = [];
  let stack = textmate.INITIAL;
  text.split('\n').forEach((line, i) => {
    const result = grammar.tokenizeLine(line, stack);
    for (const t of result.tokens) {
      tokens.push({ line: i + 1, text: line.slice(t.startIndex, t.endIndex), scopes: t.scopes });
    }
    stack = result.ruleStack;
  });
  return tokens;
}

const innermost = (token) => token.scopes[token.scopes.length - 1];
const scopeOf = (text, word) => {
  const token = tokenize(text).find((t) => t.text === word);
  assert.ok(token, `no token "${word}" in ${JSON.stringify(text)}`);
  return innermost(token);
};

const shipped = [
  ...fs.readdirSync(path.join(root, 'plays')).filter((f) => f.endsWith('.play')).map((f) => path.join('plays', f)),
  'compiler/prelude/prelude.play',
];

test('every token of every shipped playbook is scoped, and none is invalid', () => {
  assert.ok(shipped.length >= 8, `the shipped playbooks: ${shipped}`);
  for (const file of shipped) {
    for (const t of tokenize(fs.readFileSync(path.join(root, file), 'utf8'))) {
      if (t.text.trim() === '') continue;
      assert.ok(t.scopes.length > 1, `${file}:${t.line}: "${t.text}" has no scope but the file's`);
      assert.ok(!t.scopes.some((s) => s.startsWith('invalid')), `${file}:${t.line}: "${t.text}" is marked invalid`);
    }
  }
});

test("every keyword of the language's grammar is highlighted as a keyword", () => {
  // The grammar's literal tokens spelled with letters (PLAY : 'PLAY' ; and : 'and' ; …).
  const g4 = fs.readFileSync(path.join(root, 'grammar/Playbook.g4'), 'utf8');
  const words = [...g4.matchAll(/^[A-Z_]+\s*:\s*'([A-Za-z_]+)'\s*;/gm)].map((m) => m[1]);
  assert.ok(words.includes('PLAY') && words.includes('and'), `keywords read from the grammar: ${words}`);
  for (const word of words) {
    const scope = scopeOf(word, word);
    assert.match(scope, /^(keyword|constant\.language)\./, `${word} is scoped ${scope}`);
  }
});

test('names are scoped by what they name', () => {
  const play = fs.readFileSync(path.join(root, 'plays/cmpack_legged.play'), 'utf8');
  const tokens = tokenize(play);
  const at = (text, scopePrefix) => tokens.some((t) => t.text === text && innermost(t).startsWith(scopePrefix));
  assert.ok(at('Balanced', 'entity.name.function.play'), 'a play where it is declared');
  assert.ok(at('Balanced', 'variable.other.play'), 'a play where DEFAULT names it');
  assert.ok(at('LeftWing', 'entity.name.type.role'), 'a role where it is declared');
  assert.ok(at('Striker', 'variable.other.role'), 'a role in a ROLES line');
  assert.ok(at('ballUpfield', 'entity.name.function.predicate'), 'a predicate where it is declared');
  assert.ok(at('attack', 'support.function.behavior'), 'a behaviour');

  assert.equal(scopeOf('APPLICABLE losing !tied', 'tied'), 'variable.other.predicate.huddle-playbook');
  assert.equal(scopeOf('APPLICABLE losing !tied', '!'), 'keyword.operator.negation.huddle-playbook');
  assert.equal(scopeOf('ORDER AttackWithBall PassiveDefend', 'PassiveDefend'), 'variable.other.role.huddle-playbook');
  assert.equal(scopeOf('FORBID Defend -> Intercept', 'Intercept'), 'variable.other.play.huddle-playbook');
  assert.equal(scopeOf('FIXED 1 Goalkeeper', 'Goalkeeper'), 'variable.other.role.huddle-playbook');
  // A name list ends at the next keyword, on the same line too.
  assert.equal(scopeOf('ROLES 1 Striker WEIGHT 2', 'WEIGHT'), 'keyword.other.directive.huddle-playbook');
  // Expressions: features, calls, numbers, operators; comments either way.
  const expr = 'PREDICATE near = dist(self.x, 1.5) <= field.length / 6 and not possessionOurs # why';
  assert.equal(scopeOf(expr, 'dist'), 'support.function.call.huddle-playbook');
  assert.equal(scopeOf(expr, 'self'), 'variable.language.object.huddle-playbook');
  assert.equal(scopeOf(expr, 'length'), 'variable.other.property.huddle-playbook');
  assert.equal(scopeOf(expr, '1.5'), 'constant.numeric.huddle-playbook');
  assert.equal(scopeOf(expr, '<='), 'keyword.operator.comparison.huddle-playbook');
  assert.equal(scopeOf(expr, 'not'), 'keyword.operator.logical.huddle-playbook');
  assert.equal(scopeOf(expr, '# why'), 'comment.line.number-sign.huddle-playbook');
  // Weighted selection and adaptation: their words, and an OUTCOME's built-in word or predicate.
  assert.equal(scopeOf('SELECTION weighted', 'weighted'), 'constant.language.selection.huddle-playbook');
  assert.equal(scopeOf('ADAPT exp3 RATE 0.2 BOUNDS 0.05 20', 'exp3'), 'constant.language.rule.huddle-playbook');
  assert.equal(scopeOf('ADAPT exp3 RATE 0.2 BOUNDS 0.05 20', 'BOUNDS'), 'keyword.other.directive.huddle-playbook');
  assert.equal(scopeOf('OUTCOME goalAgainst -1', 'goalAgainst'), 'constant.language.outcome.huddle-playbook');
  assert.equal(scopeOf('OUTCOME ballDeep 0.5', 'ballDeep'), 'variable.other.predicate.huddle-playbook');
  assert.equal(scopeOf('ROLES 1 Striker DURATION 30', 'DURATION'), 'keyword.other.directive.huddle-playbook');
  assert.equal(scopeOf('TEAM 4 // four a side', '// four a side'), 'comment.line.double-slash.huddle-playbook');
});

test('a character the language does not have is marked invalid', () => {
  assert.equal(scopeOf('PREDICATE p = ball.x > 0 $', '$'), 'invalid.illegal.character.huddle-playbook');
  assert.equal(scopeOf('ROLES 2 Striker @', '@'), 'invalid.illegal.character.huddle-playbook');
});
