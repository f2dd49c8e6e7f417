// The VS Code side of Huddle's editor support: the highlighting comes from the TextMate grammar
// (syntaxes/), everything else (diagnostics, hover, definitions, references, completion, symbols,
// rename) from the real compiler, through `huddle lsp` on stdin/stdout. This file only
// starts that process; it knows nothing of the language.
'use strict';

const vscode = require('vscode');
const { LanguageClient, TransportKind } = require('vscode-languageclient/node');

let client;

function activate(context) {
  const config = vscode.workspace.getConfiguration('huddle');
  const command = config.get('path', 'huddle');
  const args = ['lsp', ...config.get('lspArguments', [])];
  const server = { command, args, transport: TransportKind.stdio };
  client = new LanguageClient('huddle', 'Huddle playbooks', { run: server, debug: server }, {
    documentSelector: [{ language: 'huddle-playbook' }],
  });
  context.subscriptions.push(vscode.workspace.onDidChangeConfiguration((e) => {
    if (e.affectsConfiguration('huddle')) {
      vscode.window.showInformationMessage('Huddle: reload the window to restart `huddle lsp` with the new settings.');
    }
  }));
  return client.start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
