// Checks what a live-view client received (live_client.mjs) against the run's MCAP file
// (docs/view.md, "Live view"): the same messages in the same order. A client joins a run
// in progress, so each channel's messages before its first received one are left out of
// the file's sequence; after that, nothing may be missing, added or reordered.
//   node compare_live.mjs --mcap run.mcap --received received.jsonl
// The client must have received the file's last message (the run's last line).
import { readFileSync } from "node:fs";
import { McapIndexedReader } from "@mcap/core";

const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, "")] = process.argv[i + 1];
const bytes = new Uint8Array(readFileSync(args.mcap));
const reader = await McapIndexedReader.Initialize({
  readable: { size: async () => BigInt(bytes.byteLength), read: async (o, l) => bytes.subarray(Number(o), Number(o + l)) },
});
const decoder = new TextDecoder();
const file = [];
for await (const m of reader.readMessages())
  file.push({ topic: reader.channelsById.get(m.channelId).topic, logTime: m.logTime.toString(), data: decoder.decode(m.data) });
const received = readFileSync(args.received, "utf8").split("\n").filter((l) => l).map((l) => JSON.parse(l));
const fail = (message) => { console.error(`live BAD: ${message}`); process.exit(1); };
if (received.length === 0) fail("the client received nothing");
const first = new Map();
for (const m of received) if (!first.has(m.topic)) first.set(m.topic, BigInt(m.logTime));
const expected = file.filter((m) => first.has(m.topic) && BigInt(m.logTime) >= first.get(m.topic));
const topics = new Set(file.map((m) => m.topic));
for (const t of topics) if (!first.has(t)) fail(`nothing received on ${t}`);
if (received.length !== expected.length)
  fail(`${received.length} messages received, the file has ${expected.length} from the client's first on`);
for (let i = 0; i < expected.length; ++i) {
  const a = received[i], b = expected[i];
  if (a.topic !== b.topic || a.logTime !== b.logTime || a.data !== b.data)
    fail(`message ${i}: received ${a.topic} at ${a.logTime}, the file has ${b.topic} at ${b.logTime}` +
         (a.topic === b.topic && a.logTime === b.logTime ? " (different data)" : ""));
}
// (Given the equality above, the last received is the file's last.)
if (expected.length === 0 || expected[expected.length - 1] !== file[file.length - 1]) fail("the last line was not received");
console.log(`live OK: ${received.length} messages, the same and in the same order as ${args.mcap}` +
            ` (from log time ${[...first.values()].reduce((a, b) => (a > b ? a : b))} ns on)`);
