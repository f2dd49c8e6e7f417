// The reference for bench/load_bench: a Node `ws` server doing the plainest fan-out, to measure
// huddle serve against side by side, with the same viewers, on the same machine, in one run.
//   node ws_fanout.mjs RATE BYTES
// Listens on a free loopback port and prints `port N`; every 1/RATE s it serialises one frame of
// about BYTES bytes, shaped like huddle's state frame where the viewers look (`"type":"state"`,
// `sent_at` in seconds of the wall clock), once, and sends that buffer to every open client.
import { WebSocketServer, WebSocket } from 'ws';

const rate = Number(process.argv[2] ?? 30);
const bytes = Number(process.argv[3] ?? 2000);
const padding = 'x'.repeat(Math.max(0, bytes - 80));

const server = new WebSocketServer({ host: '127.0.0.1', port: 0, path: '/ws' });
server.on('listening', () => {
  process.stdout.write(`port ${server.address().port}\n`);
});

let seq = 0;
setInterval(() => {
  const sentAt = (performance.timeOrigin + performance.now()) / 1000;
  const frame = Buffer.from(
    JSON.stringify({ type: 'state', seq: seq++, sent_at: Number(sentAt.toFixed(6)), padding }),
  );
  for (const client of server.clients) {
    if (client.readyState === WebSocket.OPEN) client.send(frame, { binary: false });
  }
}, 1000 / rate);

process.on('SIGTERM', () => process.exit(0));
