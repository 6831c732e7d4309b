// Reads a Vantage MCAP file with the reference reader (@mcap/core) and checks it against its
// run record (docs/view.md, "Checks"):
//   - the CRCs: every chunk's, the summary's (footer) and the data section's (data end);
//   - an indexed read (summary, chunk indexes, message indexes) and a streaming read of the
//     whole file give the same schemas, channels and messages, in the same order;
//   - every message validates against its channel's embedded JSON Schema (ajv);
//   - the decoded values equal the JSONL record line by line, log time k x step_duration.
// With --compare OTHER.mcap: both files hold the same messages once plan.seconds is set
// aside (`vantage run` against `vantage sim`).
//
//   node check_mcap.mjs --mcap F.mcap [--record run.jsonl [--step-duration S]] [--compare G.mcap]
// Exit 0: every check passed; 1: a check failed (the first failure is printed); 2: bad usage.
import { readFileSync } from "node:fs";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { crc32 } from "@foxglove/crc";
import Ajv from "ajv";

const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, "")] = process.argv[i + 1];
if (!args.mcap) {
  console.error("usage: check_mcap.mjs --mcap F.mcap [--record run.jsonl [--step-duration S]] [--compare G.mcap]");
  process.exit(2);
}

class CheckFailed extends Error {}
function check(condition, message) {
  if (!condition) throw new CheckFailed(message);
}

const decoder = new TextDecoder();

function bufferReadable(bytes) {
  return {
    size: async () => BigInt(bytes.byteLength),
    read: async (offset, length) => {
      check(offset + length <= BigInt(bytes.byteLength), `read past the end of the file (${offset}+${length})`);
      return bytes.subarray(Number(offset), Number(offset + length));
    },
  };
}

// Every record of the file, in order, by the streaming reader (it checks each chunk's CRC).
function streamRead(bytes) {
  const reader = new McapStreamReader({ validateCrcs: true });
  reader.append(bytes);
  const out = { schemas: new Map(), channels: new Map(), messages: [], footer: undefined, dataEnd: undefined };
  for (let record; (record = reader.nextRecord()); ) {
    if (record.type === "Schema") out.schemas.set(record.id, record);
    else if (record.type === "Channel") out.channels.set(record.id, record);
    else if (record.type === "Message") out.messages.push(record);
    else if (record.type === "DataEnd") out.dataEnd = record;
    else if (record.type === "Footer") out.footer = record;
  }
  check(reader.done(), "the streaming reader did not reach the end of the file (truncated or corrupt)");
  check(out.footer !== undefined && out.dataEnd !== undefined, "no data end or footer record");
  return out;
}

async function indexedRead(bytes) {
  const reader = await McapIndexedReader.Initialize({ readable: bufferReadable(bytes) });
  check(reader.chunkIndexes.length > 0, "the summary has no chunk index");
  check(reader.statistics !== undefined, "the summary has no statistics");
  const messages = [];
  for await (const m of reader.readMessages({ validateCrcs: true })) messages.push(m);
  check(BigInt(messages.length) === reader.statistics.messageCount,
        `statistics say ${reader.statistics.messageCount} messages, the chunks hold ${messages.length}`);
  return { reader, messages };
}

function key(m) {
  return `${m.channelId}/${m.sequence}/${m.logTime}/${m.publishTime}/${decoder.decode(m.data)}`;
}

async function readAndCheck(path) {
  const bytes = new Uint8Array(readFileSync(path));
  const stream = streamRead(bytes);
  // The data section's CRC (the data end record): from the magic up to the data end.
  const dataEndOffset = Number(stream.footer.summaryStart) - (1 + 8 + 4);
  check(stream.dataEnd.dataSectionCrc !== 0, "the data end record carries no CRC");
  check(crc32(bytes.subarray(0, dataEndOffset)) === stream.dataEnd.dataSectionCrc, "the data section CRC is wrong");
  check(stream.footer.summaryCrc !== 0, "the footer carries no summary CRC");
  const { reader, messages } = await indexedRead(bytes);  // checks the summary CRC
  check(messages.length === stream.messages.length,
        `indexed read: ${messages.length} messages, streaming read: ${stream.messages.length}`);
  for (let i = 0; i < messages.length; ++i)
    check(key(messages[i]) === key(stream.messages[i]), `message ${i} differs between the indexed and the streaming read`);
  for (const [id, ch] of reader.channelsById) {
    const s = stream.channels.get(id);
    check(s && s.topic === ch.topic && s.schemaId === ch.schemaId, `channel ${id} differs between summary and data`);
  }
  // Every message against its channel's embedded schema.
  const ajv = new Ajv({ allErrors: true, strict: false });
  const validators = new Map();
  for (const [id, schema] of reader.schemasById) {
    check(schema.encoding === "jsonschema", `schema ${schema.name} is not jsonschema`);
    validators.set(id, ajv.compile(JSON.parse(decoder.decode(schema.data))));
  }
  const decoded = messages.map((m) => {
    const channel = reader.channelsById.get(m.channelId);
    check(channel.messageEncoding === "json", `${channel.topic} is not json`);
    const value = JSON.parse(decoder.decode(m.data));
    const validate = validators.get(channel.schemaId);
    check(validate(value), `${channel.topic} at ${m.logTime}: ${ajv.errorsText(validate.errors)}`);
    return { topic: channel.topic, logTime: m.logTime, value };
  });
  return decoded;
}

function near(a, b) {
  return Math.abs(a - b) <= 1e-12 * Math.max(1, Math.abs(a), Math.abs(b));
}
function yaw(q) {
  return 2 * Math.atan2(q.z, q.w);
}
function sameAngle(a, b) {
  const d = Math.atan2(Math.sin(a - b), Math.cos(a - b));
  return Math.abs(d) <= 1e-9;
}

// The messages of line k against the line.
function compareLine(line, msgs, stepNs) {
  const at = `line k=${line.k}`;
  const t = BigInt(Math.round(line.k * stepNs));
  for (const m of msgs) check(m.logTime === t, `${at}: ${m.topic} has log time ${m.logTime}, expected ${t}`);
  const byTopic = new Map();
  for (const m of msgs) {
    if (!byTopic.has(m.topic)) byTopic.set(m.topic, []);
    byTopic.get(m.topic).push(m.value);
  }
  const one = (topic) => {
    const list = byTopic.get(topic) ?? [];
    check(list.length === 1, `${at}: ${list.length} messages on ${topic}, expected 1`);
    return list[0];
  };
  const poses = one("/vantage/robots").poses;
  check(poses.length === line.robots.length, `${at}: ${poses.length} poses for ${line.robots.length} robots`);
  line.robots.forEach((r, i) => {
    const p = poses[i];
    check(p.position.x === r.pose[0] && p.position.y === r.pose[1] && sameAngle(yaw(p.orientation), r.pose[2]),
          `${at}: the pose of ${r.id} differs from the record`);
    const own = one(`/vantage/robots/${r.id}`).pose;
    check(own.position.x === r.pose[0] && own.position.y === r.pose[1], `${at}: /vantage/robots/${r.id} differs`);
  });
  const targets = one("/vantage/targets");
  check(Object.keys(targets).length === line.targets.length, `${at}: the targets differ in number`);
  for (const tr of line.targets) {
    const v = targets[tr.id];
    check(v !== undefined, `${at}: target ${tr.id} missing`);
    check(v.estimate.x === tr.estimate[0] && v.estimate.y === tr.estimate[1], `${at}: estimate of ${tr.id} differs`);
    check(v.information.xx === tr.information[0] && v.information.xy === tr.information[1] &&
          v.information.yy === tr.information[2], `${at}: information of ${tr.id} differs`);
    check(v.truth.x === tr.truth[0] && v.truth.y === tr.truth[1], `${at}: truth of ${tr.id} differs`);
    const [a, b, c] = tr.information;
    const lmin = (a + c) / 2 - Math.sqrt(((a - c) / 2) ** 2 + b * b);
    check(near(v.lambda_min, lmin), `${at}: lambda_min of ${tr.id} is ${v.lambda_min}, the record gives ${lmin}`);
    check(near(v.error, Math.hypot(tr.estimate[0] - tr.truth[0], tr.estimate[1] - tr.truth[1])), `${at}: error of ${tr.id}`);
  }
  const plans = byTopic.get("/vantage/plan") ?? [];
  check(plans.length === (line.plan ? 1 : 0), `${at}: ${plans.length} plan messages, the record has ${line.plan ? 1 : 0}`);
  if (line.plan) {
    const p = plans[0];
    check(p.k === line.k && p.objective === line.plan.objective && p.seconds === line.plan.seconds,
          `${at}: the plan's objective or seconds differ`);
    check((p.bound ?? undefined) === line.plan.bound, `${at}: the plan's bound differs`);
    check(JSON.stringify(p.controls) === JSON.stringify(line.plan.controls), `${at}: the controls differ`);
    check(JSON.stringify(p.by) === JSON.stringify(line.plan.by ?? {}), `${at}: plan.by differs`);
    // Every robot with controls has its step multiplier; the record names only those > 1.
    const multipliers = Object.fromEntries(Object.keys(line.plan.controls).map((id) => [id, line.plan.step_multiplier?.[id] ?? 1]));
    check(JSON.stringify(p.step_multiplier) === JSON.stringify(multipliers), `${at}: plan.step_multiplier differs`);
  }
  const scene = one("/vantage/scene");
  for (const r of line.robots) {
    const e = scene.entities.find((x) => x.id === `robot/${r.id}`);
    check(e && e.arrows[0].pose.position.x === r.pose[0] && e.arrows[0].pose.position.y === r.pose[1],
          `${at}: the scene's arrow of ${r.id} is not at its pose`);
  }
  for (const tr of line.targets) {
    const e = scene.entities.find((x) => x.id === `target/${tr.id}`);
    check(e && e.spheres[0].pose.position.x === tr.estimate[0], `${at}: the scene's estimate of ${tr.id} differs`);
  }
}

function withoutSeconds(decoded) {
  return decoded.map((m) => {
    const value = structuredClone(m.value);
    if (m.topic === "/vantage/plan") delete value.seconds;
    return `${m.topic} ${m.logTime} ${JSON.stringify(value)}`;
  });
}

try {
  const decoded = await readAndCheck(args.mcap);
  if (args.record) {
    const lines = readFileSync(args.record, "utf8").split("\n").filter((l) => l.length > 0).map((l) => JSON.parse(l));
    const groups = new Map();
    for (const m of decoded) {
      if (!groups.has(m.logTime)) groups.set(m.logTime, []);
      groups.get(m.logTime).push(m);
    }
    check(groups.size === lines.length, `${groups.size} log times in the MCAP, ${lines.length} lines in the record`);
    const times = [...groups.keys()];
    // Without --step-duration, the step is the log time of line 1 (line 0 is at 0).
    const stepNs = args["step-duration"] !== undefined ? Number(args["step-duration"]) * 1e9
                                                        : times.length > 1 ? Number(times[1]) : 1e9;
    lines.forEach((line, i) => compareLine(line, groups.get(times[i]), stepNs));
  }
  if (args.compare) {
    const a = withoutSeconds(decoded), b = withoutSeconds(await readAndCheck(args.compare));
    check(a.length === b.length, `${a.length} messages against ${b.length} in ${args.compare}`);
    for (let i = 0; i < a.length; ++i) check(a[i] === b[i], `message ${i} differs from ${args.compare}: ${a[i].slice(0, 200)}`);
  }
  console.log(`mcap OK: ${args.mcap}: ${decoded.length} messages` + (args.record ? `, equal to ${args.record}` : "") +
              (args.compare ? `, the same as ${args.compare} (plan.seconds aside)` : ""));
} catch (e) {
  console.error(`mcap BAD: ${args.mcap}: ${e instanceof Error ? e.message : e}`);
  process.exit(1);
}
