// `huddle lsp` driven end to end by a real LSP client library (vscode-languageserver-protocol
// over vscode-jsonrpc, what VS Code's own client is built on), against the real executable:
// open a playbook with an error and see its diagnostic, fix it and see it go, hover, complete,
// go to the prelude's definition, references, symbols, rename, formatting, and bad input that must get the
// protocol's error replies without ending the server.
//
// Run: HUDDLE_BIN=path/to/huddle node --test lsp.test.mjs (from editors/tests), or
// ctest -R EditorLspTest from the build tree, which passes HUDDLE_BIN.

import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { after, before, test } from 'node:test';
import { fileURLToPath, pathToFileURL } from 'node:url';

import * as lsp from 'vscode-languageserver-protocol/node.js';

const HUDDLE = process.env.HUDDLE_BIN;
const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const URI = pathToFileURL(path.join(root, 'plays/editor-session.play')).href;  // never written

// TEAM 2 so that two ROLES lines cover every size; DEFAULT so that the fixed file has no note.
const WITH_ERROR = [
  '# An editor session: é and 𝄞 in a comment shift nothing below.', // line 0
  'TEAM 2',
  'DEFAULT Hold',
  '',
  'PLAY Hold',                     // line 4
  'APPLICABLE fewerPlayers',       // line 5
  'ROLES 1 Goalkeeper',            // line 6
  'ROLES 2 Goalkeeper Defendr',    // line 7: PB202 at characters 19..26
  'WEIGHT 2',
  '',
].join('\n');
const FIXED = WITH_ERROR.replace('Defendr', 'Defender');

let server;
let connection;
let prelude;  // the folder the server writes the prelude into
const logged = [];  // what the client library logs: error replies without an id land here
const published = [];  // every publishDiagnostics, in order
let waiters = [];

function nextDiagnostics(uri) {
  return new Promise((resolve) => waiters.push({ uri, resolve }));
}

async function expectError(promise, code) {
  await assert.rejects(promise, (error) => {
    assert.ok(error instanceof lsp.ResponseError, `a ResponseError, got ${error}`);
    assert.equal(error.code, code, error.message);
    return true;
  });
}

/** Writes one frame by hand, for what a well-behaved library would never send. */
function writeRaw(content) {
  const body = Buffer.isBuffer(content) ? content : Buffer.from(content, 'utf8');
  server.stdin.write(Buffer.concat([Buffer.from(`Content-Length: ${body.length}\r\n\r\n`), body]));
}

/** Waits until the client library logged an error reply with `code` (it has no id to match). */
async function expectLoggedError(code) {
  for (let i = 0; i < 200; i++) {
    const found = logged.findIndex((line) => line.includes(`"code": ${code}`));
    if (found >= 0) {
      logged.splice(0, found + 1);
      return;
    }
    await new Promise((r) => setTimeout(r, 10));
  }
  assert.fail(`no error reply ${code}; logged: ${logged.join('\n')}`);
}

async function stillAnswers() {
  const hover = await connection.sendRequest(lsp.HoverRequest.type, {
    textDocument: { uri: URI }, position: { line: 5, character: 13 },
  });
  assert.ok(hover && hover.contents.value.includes('fewerPlayers'), 'the server still answers');
}

before(async () => {
  assert.ok(HUDDLE, 'set HUDDLE_BIN to the huddle executable');
  prelude = fs.mkdtempSync(path.join(os.tmpdir(), 'huddle-lsp-test-'));
  server = spawn(HUDDLE, ['lsp', '--prelude-dir', prelude], { stdio: ['pipe', 'pipe', 'inherit'] });
  const logger = {
    error: (m) => logged.push(m), warn: (m) => logged.push(m), info: () => {}, log: () => {},
  };
  connection = lsp.createProtocolConnection(
    new lsp.StreamMessageReader(server.stdout), new lsp.StreamMessageWriter(server.stdin), logger);
  connection.onNotification(lsp.PublishDiagnosticsNotification.type, (params) => {
    published.push(params);
    const ready = waiters.filter((w) => w.uri === params.uri);
    waiters = waiters.filter((w) => w.uri !== params.uri);
    for (const w of ready) w.resolve(params.diagnostics);
  });
  connection.listen();
  const init = await connection.sendRequest(lsp.InitializeRequest.type, {
    processId: process.pid, rootUri: pathToFileURL(root).href, capabilities: {},
  });
  assert.equal(init.capabilities.hoverProvider, true);
  assert.equal(init.capabilities.documentFormattingProvider, true);
  await connection.sendNotification(lsp.InitializedNotification.type, {});
});

after(async () => {
  if (!connection) return;
  const exited = new Promise((resolve) => server.once('exit', (code) => resolve(code)));
  await connection.sendRequest(lsp.ShutdownRequest.type);
  await connection.sendNotification(lsp.ExitNotification.type);
  assert.equal(await exited, 0, 'exit after shutdown is exit code 0');
  connection.dispose();
  fs.rmSync(prelude, { recursive: true, force: true });
});

test('a playbook with an error gets the PB code at the exact range, and a fix clears it', async () => {
  const first = nextDiagnostics(URI);
  await connection.sendNotification(lsp.DidOpenTextDocumentNotification.type, {
    textDocument: { uri: URI, languageId: 'huddle-playbook', version: 1, text: WITH_ERROR },
  });
  const diagnostics = await first;
  assert.equal(diagnostics.length, 1, JSON.stringify(diagnostics));
  const [d] = diagnostics;
  assert.equal(d.code, 'PB202');
  assert.equal(d.severity, lsp.DiagnosticSeverity.Error);
  assert.match(d.message, /Defendr/);
  assert.deepEqual(d.range, { start: { line: 7, character: 19 }, end: { line: 7, character: 26 } });

  const second = nextDiagnostics(URI);
  await connection.sendNotification(lsp.DidChangeTextDocumentNotification.type, {
    textDocument: { uri: URI, version: 2 }, contentChanges: [{ text: FIXED }],
  });
  assert.deepEqual(await second, []);
});

test('hover shows a prelude predicate with its definition and a play with its weight and roles', async () => {
  const predicate = await connection.sendRequest(lsp.HoverRequest.type, {
    textDocument: { uri: URI }, position: { line: 5, character: 13 },
  });
  assert.match(predicate.contents.value, /PREDICATE fewerPlayers = ourActive < theirActive/);
  assert.match(predicate.contents.value, /prelude/);
  assert.deepEqual(predicate.range, { start: { line: 5, character: 11 }, end: { line: 5, character: 23 } });

  const play = await connection.sendRequest(lsp.HoverRequest.type, {
    textDocument: { uri: URI }, position: { line: 4, character: 6 },
  });
  assert.match(play.contents.value, /weight 2/);
  assert.match(play.contents.value, /applicable: `fewerPlayers`/);
  assert.match(play.contents.value, /- 2: Goalkeeper Defender/);
});

test('completion after `ROLES 2 ` offers roles only', async () => {
  const items = await connection.sendRequest(lsp.CompletionRequest.type, {
    textDocument: { uri: URI }, position: { line: 7, character: 8 },
  });
  const labels = items.map((i) => i.label);
  assert.ok(labels.includes('Goalkeeper') && labels.includes('Striker'), labels.join(' '));
  assert.ok(items.every((i) => i.kind === lsp.CompletionItemKind.Interface), JSON.stringify(items));
  assert.ok(!labels.includes('fewerPlayers') && !labels.includes('Hold') && !labels.includes('PLAY'));
});

test('the definition of a prelude role opens the read-only prelude the server provides', async () => {
  const locations = await connection.sendRequest(lsp.DefinitionRequest.type, {
    textDocument: { uri: URI }, position: { line: 6, character: 10 },
  });
  assert.equal(locations.length, 1);
  const [where] = locations;
  const file = fileURLToPath(where.uri);
  assert.ok(file.startsWith(prelude), `${file} is in the prelude folder given`);
  assert.equal(fs.statSync(file).mode & 0o222, 0, 'the prelude is read-only');
  const lines = fs.readFileSync(file, 'utf8').split('\n');
  assert.equal(lines[where.range.start.line].slice(where.range.start.character, where.range.end.character),
               'Goalkeeper');
  assert.match(lines[where.range.start.line], /^ROLE Goalkeeper/);

  // Opened in the editor, the prelude gets no diagnostics and its own names resolve.
  const none = nextDiagnostics(where.uri);
  await connection.sendNotification(lsp.DidOpenTextDocumentNotification.type, {
    textDocument: { uri: where.uri, languageId: 'huddle-playbook', version: 1, text: lines.join('\n') },
  });
  assert.deepEqual(await none, []);
  const behaviour = await connection.sendRequest(lsp.HoverRequest.type, {
    textDocument: { uri: where.uri }, position: { line: where.range.start.line + 1, character: 13 },
  });
  assert.match(behaviour.contents.value, /behaviour/);
});

test('references of a role span the playbook and the prelude', async () => {
  const refs = await connection.sendRequest(lsp.ReferencesRequest.type, {
    textDocument: { uri: URI }, position: { line: 6, character: 10 }, context: { includeDeclaration: true },
  });
  const inPlaybook = refs.filter((r) => r.uri === URI).map((r) => r.range.start.line);
  assert.deepEqual(inPlaybook, [6, 7]);
  assert.equal(refs.filter((r) => r.uri !== URI).length, 1, 'the declaration, in the prelude');
});

test('document symbols and rename of the playbook\'s own play', async () => {
  const symbols = await connection.sendRequest(lsp.DocumentSymbolRequest.type, { textDocument: { uri: URI } });
  assert.deepEqual(symbols.map((s) => [s.name, s.kind]), [['Hold', lsp.SymbolKind.Class]]);

  const prepared = await connection.sendRequest(lsp.PrepareRenameRequest.type, {
    textDocument: { uri: URI }, position: { line: 2, character: 9 },
  });
  assert.equal(prepared.placeholder, 'Hold');
  const edit = await connection.sendRequest(lsp.RenameRequest.type, {
    textDocument: { uri: URI }, position: { line: 4, character: 6 }, newName: 'Guard',
  });
  assert.deepEqual(edit.changes[URI].map((e) => [e.range.start.line, e.range.start.character, e.newText]),
                   [[4, 5, 'Guard'], [2, 8, 'Guard']]);
  await expectError(connection.sendRequest(lsp.RenameRequest.type, {
    textDocument: { uri: URI }, position: { line: 6, character: 10 }, newName: 'Keeper',
  }), lsp.LSPErrorCodes.RequestFailed);  // Goalkeeper is the prelude's
});

test('formatting gives huddle fmt\'s layout as one edit, then none; a syntax error is refused', async () => {
  const uri = pathToFileURL(path.join(root, 'plays/editor-fmt.play')).href;
  const messy = '# é𝄞\nTEAM 2   DEFAULT Hold\n\n\n\nPLAY Hold\n  ROLES 1 Goalkeeper   # keeps goal\n' +
                'ROLES 2 Goalkeeper Defender WEIGHT 2';
  const formatted = '# é𝄞\nTEAM 2\nDEFAULT Hold\n\nPLAY Hold\nROLES 1 Goalkeeper  # keeps goal\n' +
                    'ROLES 2 Goalkeeper Defender\nWEIGHT 2\n';
  await connection.sendNotification(lsp.DidOpenTextDocumentNotification.type, {
    textDocument: { uri, languageId: 'huddle-playbook', version: 1, text: messy },
  });
  const format = () => connection.sendRequest(lsp.DocumentFormattingRequest.type, {
    textDocument: { uri }, options: { tabSize: 2, insertSpaces: true },
  });
  const edits = await format();
  assert.equal(edits.length, 1);
  // The whole text: from the start to past its last character (line 7, `… WEIGHT 2`).
  assert.deepEqual(edits[0].range, { start: { line: 0, character: 0 }, end: { line: 7, character: 36 } });
  assert.equal(edits[0].newText, formatted);

  await connection.sendNotification(lsp.DidChangeTextDocumentNotification.type, {
    textDocument: { uri, version: 2 }, contentChanges: [{ text: formatted }],
  });
  assert.deepEqual(await format(), [], 'already formatted: no edit');

  await connection.sendNotification(lsp.DidChangeTextDocumentNotification.type, {
    textDocument: { uri, version: 3 }, contentChanges: [{ text: 'PLAY Hold WEIGHT heavy\n' }],
  });
  await expectError(format(), lsp.LSPErrorCodes.RequestFailed);
  await connection.sendNotification(lsp.DidCloseTextDocumentNotification.type, { textDocument: { uri } });
});

test('a name after non-ASCII text is found at its UTF-16 position', async () => {
  const uri = pathToFileURL(path.join(root, 'plays/editor-utf16.play')).href;
  const diagnostics = nextDiagnostics(uri);
  await connection.sendNotification(lsp.DidOpenTextDocumentNotification.type, {
    textDocument: { uri, languageId: 'huddle-playbook', version: 1, text: 'PLAY P\nROLES 1 𝄞 Goalkeeper\n' },
  });
  const unexpected = (await diagnostics).find((d) => d.code === 'PB102');
  assert.ok(unexpected, 'the unexpected character is reported');
  assert.deepEqual(unexpected.range, { start: { line: 1, character: 8 }, end: { line: 1, character: 10 } });
  const hover = await connection.sendRequest(lsp.HoverRequest.type, {
    textDocument: { uri }, position: { line: 1, character: 11 },
  });
  assert.deepEqual(hover.range, { start: { line: 1, character: 11 }, end: { line: 1, character: 21 } });
  assert.match(hover.contents.value, /ROLE Goalkeeper/);
});

test('bad input gets the protocol\'s error replies and the server goes on', async () => {
  writeRaw('{"jsonrpc": "2.0", "id": 77, "method": ');  // malformed JSON
  await expectLoggedError(lsp.ErrorCodes.ParseError);
  await stillAnswers();

  writeRaw('[1, 2, 3]');  // JSON, but not a message
  await expectLoggedError(lsp.ErrorCodes.InvalidRequest);
  await stillAnswers();

  await expectError(connection.sendRequest('huddle/noSuchMethod', {}), lsp.ErrorCodes.MethodNotFound);
  await stillAnswers();

  await expectError(connection.sendRequest(lsp.HoverRequest.type, {
    textDocument: { uri: URI }, position: { line: 999, character: 0 },
  }), lsp.ErrorCodes.InvalidParams);
  await expectError(connection.sendRequest(lsp.HoverRequest.type, {
    textDocument: { uri: URI }, position: { line: -1, character: 0 },
  }), lsp.ErrorCodes.InvalidParams);
  await stillAnswers();

  // A document with invalid UTF-8: raw bytes, and a lone surrogate (what a JS string can hold).
  const bad = Buffer.concat([
    Buffer.from('{"jsonrpc":"2.0","method":"textDocument/didOpen","params":{"textDocument":' +
                '{"uri":"file:///bad.play","languageId":"huddle-playbook","version":1,"text":"PLAY '),
    Buffer.from([0xff, 0xfe]),
    Buffer.from('"}}}'),
  ]);
  writeRaw(bad);
  await expectLoggedError(lsp.ErrorCodes.ParseError);
  await stillAnswers();
  await connection.sendNotification(lsp.DidOpenTextDocumentNotification.type, {
    textDocument: { uri: 'file:///bad2.play', languageId: 'huddle-playbook', version: 1, text: 'PLAY \uD800' },
  });
  await expectLoggedError(lsp.ErrorCodes.ParseError);
  await stillAnswers();

  server.stdin.write('X-Not-A-Length: 12\r\n\r\n');  // a header without Content-Length
  await expectLoggedError(lsp.ErrorCodes.ParseError);
  await stillAnswers();
});
