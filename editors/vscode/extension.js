// Starts `lgnc lsp` (the lgnc language server) for .lgn files.
// The executable is the `lgn.server.path` setting (default: `lgnc` on PATH).
const vscode = require("vscode");
const { LanguageClient } = require("vscode-languageclient/node");

let client;

function activate(context) {
  const command = vscode.workspace.getConfiguration("lgn").get("server.path", "lgnc");
  const server = { command, args: ["lsp"] };
  client = new LanguageClient(
    "lgn",
    "lgnc language server",
    { run: server, debug: server },
    { documentSelector: [{ scheme: "file", language: "lgn" }] }
  );
  context.subscriptions.push(client);
  return client.start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
