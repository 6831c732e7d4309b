// A live-view client (docs/view.md, "Live view") on @foxglove/ws-protocol's FoxgloveClient:
// connects to a `vantage run --view` (retrying until the server is up), subscribes to every
// advertised channel and writes each message it receives, in order, to a JSON Lines file
// ({"topic", "logTime", "data"}), until the server closes the connection.
//   node live_client.mjs --url ws://127.0.0.1:PORT --out received.jsonl [--stall] [--wait-ms 60000]
// --stall: after the first message, stops reading (a stuck client); the caller ends it.
import { createWriteStream } from "node:fs";
import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;

const args = { "wait-ms": "60000" };
for (let i = 2; i < process.argv.length; ++i) {
  const name = process.argv[i].replace(/^--/, "");
  if (name === "stall") args.stall = true;
  else args[name] = process.argv[++i];
}
if (!args.url || !args.out) {
  console.error("usage: live_client.mjs --url ws://HOST:PORT --out FILE [--stall] [--wait-ms MS]");
  process.exit(2);
}
const out = createWriteStream(args.out);
const deadline = Date.now() + Number(args["wait-ms"]);
const decoder = new TextDecoder();

function connect() {
  const ws = new WebSocket(args.url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  let opened = false;
  const client = new FoxgloveClient({ ws });
  const topics = new Map();  // subscription id -> topic
  let received = 0;
  client.on("open", () => { opened = true; });
  client.on("advertise", (channels) => {
    for (const c of channels) topics.set(client.subscribe(c.id), c.topic);
  });
  client.on("message", ({ subscriptionId, timestamp, data }) => {
    const text = decoder.decode(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
    out.write(JSON.stringify({ topic: topics.get(subscriptionId), logTime: timestamp.toString(), data: text }) + "\n");
    if (++received === 1 && args.stall) {
      // Stuck for good: the thread sleeps, nothing more is read from the socket (ws would
      // resume a paused one) and the server's queue for this client fills.
      console.log("live client: stalled after its first message");
      Atomics.wait(new Int32Array(new SharedArrayBuffer(4)), 0, 0, 600000);
    }
  });
  client.on("error", () => {});
  client.on("close", () => {
    if (!opened) {
      if (Date.now() > deadline) {
        console.error(`live client: no server at ${args.url}`);
        process.exit(1);
      }
      setTimeout(connect, 20);
      return;
    }
    out.end(() => {
      console.log(`live client: ${received} messages from ${args.url}`);
      process.exit(0);
    });
  });
}
connect();
