// Decodes every <type>.cdr that ros2_cdr_samples wrote against the ROS 2 message definitions
// (@foxglove/rosmsg-msgs-common, ROS 2 Humble; vantage_interfaces from its .msg files),
// checks each value it set, and re-encodes the decoded message: the bytes must be identical
// (docs/ros2.md, "Wire check").
//   node check_cdr.mjs <dir of .cdr/.json> <ros2/vantage_interfaces/msg>
import { readFileSync, readdirSync } from "node:fs";
import { join } from "node:path";
import { MessageReader, MessageWriter } from "@foxglove/rosmsg2-serialization";
import { ros2humble } from "@foxglove/rosmsg-msgs-common";
import { parse } from "@foxglove/rosmsg";

const [dir, msgDir] = process.argv.slice(2);
if (!dir || !msgDir) {
  console.error("usage: node check_cdr.mjs <samples dir> <vantage_interfaces msg dir>");
  process.exit(2);
}

// Every definition known: ROS 2 Humble's common messages and ours (from the .msg files).
const known = new Map(Object.entries(ros2humble));
const ours = ["Bearing", "BearingArray"].map((n) => ({
  name: `vantage_interfaces/${n}`,
  text: readFileSync(join(msgDir, `${n}.msg`), "utf8"),
}));
for (const { name, text } of ours) {
  const [root] = parse(text, { ros2: true, skipTypeFixup: true });
  known.set(name, { ...root, name });
}

function definitionsFor(type) {
  const root = known.get(type);
  if (!root) throw new Error(`no ROS 2 definition of ${type}`);
  // The root first, then every other definition (the reader looks complex types up by name).
  return [root, ...[...known.values()].filter((d) => d !== root)];
}

function normalise(value) {
  if (ArrayBuffer.isView(value)) return Array.from(value);
  if (Array.isArray(value)) return value.map(normalise);
  if (value && typeof value === "object") {
    return Object.fromEntries(Object.entries(value).map(([k, v]) => [k, normalise(v)]));
  }
  return value;
}

function compare(expected, actual, path, problems) {
  if (expected && typeof expected === "object") {
    if (!actual || typeof actual !== "object") return problems.push(`${path}: expected an object or array`);
    for (const key of Object.keys(expected)) compare(expected[key], actual[key], `${path}.${key}`, problems);
    if (Array.isArray(expected) && expected.length !== actual.length)
      problems.push(`${path}: ${actual.length} elements, expected ${expected.length}`);
  } else if (expected !== actual) {
    problems.push(`${path}: ${JSON.stringify(actual)}, expected ${JSON.stringify(expected)}`);
  }
}

let passed = 0;
let failed = 0;
for (const file of readdirSync(dir).filter((f) => f.endsWith(".json")).sort()) {
  const { type, values } = JSON.parse(readFileSync(join(dir, file), "utf8"));
  const bytes = readFileSync(join(dir, file.replace(/\.json$/, ".cdr")));
  const problems = [];
  try {
    const definitions = definitionsFor(type);
    const decoded = normalise(new MessageReader(definitions).readMessage(bytes));
    compare(values, decoded, type, problems);
    const again = new MessageWriter(definitions).writeMessage(new MessageReader(definitions).readMessage(bytes));
    if (Buffer.compare(Buffer.from(again), bytes) !== 0)
      problems.push(`re-encoded: ${again.length} bytes differ from the ${bytes.length} Vantage wrote`);
  } catch (e) {
    problems.push(String(e));
  }
  if (problems.length === 0) {
    console.log(`ok ${type} (${bytes.length} bytes)`);
    ++passed;
  } else {
    console.log(`FAIL ${type}:\n  ${problems.join("\n  ")}`);
    ++failed;
  }
}
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 && passed > 0 ? 0 : 1);
