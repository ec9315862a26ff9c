// Reads fcs MCAP recordings with readers nobody in fcs wrote: @mcap/core (indexed and stream
// readers; zstd/lz4 chunks through @foxglove/wasm-zstd / wasm-lz4) and Foxglove's OMG IDL
// parser and CDR deserializer, decoding every sample from the schema text in the file.
//   node check_recording.mjs check RUN.mcap SIM.mcap TRACE.csv STEPS
//       the node-set recording against fcs_sim's: one schema per type, one channel per topic,
//       STEPS messages per step-rate topic; every command and truth sample bit-equal to the
//       fcs_sim run (its --mcap file and its trace CSV)
//   node check_recording.mjs same A.mcap B.mcap TOPIC FIELD STEPS
//       TOPIC's FIELD (an array of doubles) bit-equal in both files at each of STEPS steps
//   node check_recording.mjs indexed FILE    messages per topic through McapIndexedReader (JSON)
//   node check_recording.mjs stream FILE     messages per topic through McapStreamReader (JSON),
//       and how reading ended (a cut file: an error or no footer)
// Exits 1 naming every mismatch.
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { FileHandleReadable } from "@mcap/nodejs";
import { open, readFile } from "node:fs/promises";
import idlParser from "@foxglove/omgidl-parser";
import serialization from "@foxglove/omgidl-serialization";
import zstd from "@foxglove/wasm-zstd";
import lz4 from "@foxglove/wasm-lz4";

const { parseIDL } = idlParser;
const { MessageReader } = serialization;
await zstd.isLoaded;
await lz4.isLoaded;
const decompressHandlers = {
  zstd: (data, size) => zstd.decompress(data, Number(size)),
  lz4: (data, size) => lz4(data, Number(size)),
};

const STEP_TOPICS = ["fcs/plant/truth", "fcs/actuators/command", "fcs/estimate", "fcs/sensors/clean",
  "fcs/sensors/measured", "fcs/reference", "fcs/controller/status"];
const TYPE_OF = {
  "fcs/plant/truth": "fcs::msg::PlantTruth", "fcs/actuators/command": "fcs::msg::ActuatorCommand",
  "fcs/estimate": "fcs::msg::StateEstimate", "fcs/sensors/clean": "fcs::msg::SensorSample",
  "fcs/sensors/measured": "fcs::msg::SensorSample", "fcs/reference": "fcs::msg::AttitudeReference",
  "fcs/controller/status": "fcs::msg::ControllerStatus", "fcs/health": "fcs::msg::NodeHealth",
};

const failures = [];
const fail = (what) => { if (failures.length < 50) failures.push(what); };

async function openIndexed(file) {
  const handle = await open(file);
  const reader = await McapIndexedReader.Initialize({ readable: new FileHandleReadable(handle), decompressHandlers });
  return { handle, reader };
}

/// {topic: [decoded message]} of an indexed file, each decoded from its channel's schema text.
async function decodeAll(file) {
  const { handle, reader } = await openIndexed(file);
  const readers = new Map();
  for (const [id, channel] of reader.channelsById) {
    const schema = reader.schemasById.get(channel.schemaId);
    readers.set(id, new MessageReader(schema.name, parseIDL(new TextDecoder().decode(schema.data))));
  }
  const byTopic = {};
  for await (const m of reader.readMessages()) {
    const topic = reader.channelsById.get(m.channelId).topic;
    (byTopic[topic] ??= []).push({ record: m, value: readers.get(m.channelId).readMessage(m.data) });
  }
  await handle.close();
  return { reader, byTopic };
}

const bits = (x) => new BigUint64Array(new Float64Array([x]).buffer)[0];
function sameDouble(a, b, what) {
  if (typeof a !== "number" || typeof b !== "number" || bits(a) !== bits(b)) fail(`${what}: ${a} vs ${b}`);
}
function sameDoubles(a, b, what) {
  if (a.length !== b.length) return fail(`${what}: ${a.length} vs ${b.length} values`);
  a.forEach((v, i) => sameDouble(v, b[i], `${what}[${i}]`));
}
/// Every double field (arrays of doubles included) of two decoded messages, header aside.
function sameDoubleFields(a, b, what) {
  for (const key of Object.keys(a)) {
    if (key === "header") continue;
    const v = a[key];
    if (typeof v === "number" && !Number.isInteger(v)) sameDouble(v, b[key], `${what}.${key}`);
    else if (v instanceof Float64Array || (Array.isArray(v) && typeof v[0] === "number")) sameDoubles(Array.from(v), Array.from(b[key]), `${what}.${key}`);
    else if (typeof v === "number") sameDouble(v, b[key], `${what}.${key}`);  // (a double that happens to be integral)
  }
}

function byStep(messages, what) {
  const out = new Map();
  for (const { value } of messages) {
    const step = value.header.step;
    if (typeof step !== "bigint") fail(`${what}: header.step is a ${typeof step}, not a BigInt (a 64-bit integer)`);
    if (out.has(step)) fail(`${what}: step ${step} twice`);
    out.set(step, value);
  }
  return out;
}

function readTrace(path, text) {
  const [head, ...rows] = text.trim().split("\n");
  const columns = head.split(",");
  return rows.map((row) => Object.fromEntries(row.split(",").map((cell, i) => [columns[i], cell])));
}

async function check(runFile, simFile, tracePath, stepsText) {
  const steps = Number(stepsText);
  const run = await decodeAll(runFile);
  const sim = await decodeAll(simFile);
  const r = run.reader;

  // One schema per type, one channel per topic, as Foxglove lists them.
  const schemaNames = [...r.schemasById.values()].map((s) => s.name).sort();
  const types = [...new Set(Object.values(TYPE_OF))].sort();
  if (JSON.stringify(schemaNames) !== JSON.stringify(types)) fail(`schemas ${schemaNames} (expected one per type: ${types})`);
  for (const s of r.schemasById.values()) if (s.encoding !== "omgidl") fail(`schema ${s.name}: encoding ${s.encoding}`);
  const topics = [...r.channelsById.values()].map((c) => c.topic).sort();
  if (JSON.stringify(topics) !== JSON.stringify(Object.keys(TYPE_OF).sort())) fail(`channels ${topics}`);
  for (const c of r.channelsById.values()) {
    if (c.messageEncoding !== "cdr") fail(`channel ${c.topic}: message encoding ${c.messageEncoding}`);
    if (r.schemasById.get(c.schemaId).name !== TYPE_OF[c.topic]) fail(`channel ${c.topic}: schema ${r.schemasById.get(c.schemaId).name}`);
    if (!/^[0-9a-f]{24}\|[0-9a-f]{8}$/.test(c.metadata.get("writer_guid") ?? "")) fail(`channel ${c.topic}: writer_guid '${c.metadata.get("writer_guid")}'`);
    if (!c.metadata.get("reliability")) fail(`channel ${c.topic}: no reliability in its metadata`);
  }
  for (const topic of STEP_TOPICS) {
    const n = run.byTopic[topic]?.length ?? 0;
    if (n !== steps) fail(`${topic}: ${n} messages, expected ${steps} (one per step)`);
    if (BigInt(n) !== r.statistics.channelMessageCounts.get([...r.channelsById.values()].find((c) => c.topic === topic).id))
      fail(`${topic}: the Statistics disagree with the messages read`);
  }
  if (!(run.byTopic["fcs/health"]?.length > 0)) fail("no fcs/health messages");
  // Publish time = header.stamp_ns, sequence = header.seq (as 32 bits), log time >= publish time.
  for (const { record, value } of run.byTopic["fcs/actuators/command"] ?? []) {
    if (record.publishTime !== value.header.stamp_ns) { fail(`command seq ${value.header.seq}: publish time ${record.publishTime} != stamp_ns ${value.header.stamp_ns}`); break; }
    if (BigInt(record.sequence) !== (value.header.seq & 0xffffffffn)) { fail(`command: sequence ${record.sequence} != seq ${value.header.seq}`); break; }
  }

  // Commands and truth, bit for bit: against fcs_sim's MCAP run and its trace CSV.
  const trace = readTrace(tracePath, await readFile(tracePath, "utf8"));
  if (trace.length !== steps) fail(`trace: ${trace.length} rows, expected ${steps}`);
  const cmdRun = byStep(run.byTopic["fcs/actuators/command"] ?? [], "run command");
  const cmdSim = byStep(sim.byTopic["fcs/actuators/command"] ?? [], "sim command");
  const truthRun = byStep(run.byTopic["fcs/plant/truth"] ?? [], "run truth");
  const truthSim = byStep(sim.byTopic["fcs/plant/truth"] ?? [], "sim truth");
  let compared = 0;
  trace.forEach((row, k) => {
    const step = BigInt(k);
    const c = cmdRun.get(step), t = truthRun.get(step);
    if (!c || !t || !cmdSim.get(step) || !truthSim.get(step)) return fail(`step ${k}: a command or truth sample is missing`);
    sameDoubles(Array.from(c.delta_cmd_rad), ["cmd_da_rad", "cmd_de_rad", "cmd_dr_rad"].map((f) => Number(row[f])), `step ${k} command vs trace`);
    sameDoubleFields(c, cmdSim.get(step), `step ${k} command vs fcs_sim --mcap`);
    if (c.mode !== cmdSim.get(step).mode) fail(`step ${k}: command mode ${c.mode} vs ${cmdSim.get(step).mode}`);
    const x = Array.from(t.x);
    sameDoubles([t.t_s, x[6], x[7], x[8], t.alpha_rad, t.beta_rad, x[9], x[10], x[11], t.V_mps, -x[2], ...Array.from(t.surface_rad)],
      ["t_s", "true_phi_rad", "true_theta_rad", "true_psi_rad", "true_alpha_rad", "true_beta_rad", "true_p_radps",
        "true_q_radps", "true_r_radps", "true_V_mps", "true_h_m", "surf_da_rad", "surf_de_rad", "surf_dr_rad"].map((f) => Number(row[f])),
      `step ${k} truth vs trace`);
    sameDoubleFields(t, truthSim.get(step), `step ${k} truth vs fcs_sim --mcap`);
    compared++;
  });
  console.log(JSON.stringify({ schemas: schemaNames.length, channels: topics.length, steps, compared,
    messages: Object.fromEntries(Object.entries(run.byTopic).map(([t, m]) => [t, m.length])),
    chunks: r.chunkIndexes.length, compression: [...new Set(r.chunkIndexes.map((c) => c.compression))] }));
}

async function same(fileA, fileB, topic, field, stepsText) {
  const a = byStep((await decodeAll(fileA)).byTopic[topic] ?? [], fileA);
  const b = byStep((await decodeAll(fileB)).byTopic[topic] ?? [], fileB);
  const steps = Number(stepsText);
  if (a.size !== steps || b.size !== steps) fail(`${topic}: ${a.size} and ${b.size} steps, expected ${steps}`);
  for (const [step, m] of a) {
    if (!b.has(step)) { fail(`${topic}: step ${step} only in ${fileA}`); continue; }
    sameDoubles(Array.from(m[field]), Array.from(b.get(step)[field]), `${topic} step ${step} ${field}`);
  }
  console.log(JSON.stringify({ topic, field, compared: a.size }));
}

async function indexed(file) {
  const { handle, reader } = await openIndexed(file);
  const messages = {};
  for await (const m of reader.readMessages()) {
    const topic = reader.channelsById.get(m.channelId).topic;
    messages[topic] = (messages[topic] ?? 0) + 1;
  }
  await handle.close();
  console.log(JSON.stringify({ messages, chunks: reader.chunkIndexes.length, statistics: Number(reader.statistics.messageCount) }));
}

async function stream(file) {
  const reader = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  reader.append(await readFile(file));
  const topicOf = new Map(), messages = {};
  let error = null, footer = false;
  try {
    for (let rec; (rec = reader.nextRecord()); ) {
      if (rec.type === "Channel") topicOf.set(rec.id, rec.topic);
      if (rec.type === "Message") messages[topicOf.get(rec.channelId)] = (messages[topicOf.get(rec.channelId)] ?? 0) + 1;
      if (rec.type === "Footer") footer = true;
    }
  } catch (e) {
    error = String(e.message ?? e);
  }
  console.log(JSON.stringify({ messages, footer, done: reader.done(), error }));
}

const [command, ...args] = process.argv.slice(2);
const commands = { check, same, indexed, stream };
if (!commands[command]) {
  console.error("usage: check_recording.mjs check RUN.mcap SIM.mcap TRACE.csv STEPS | same A B TOPIC FIELD STEPS | indexed FILE | stream FILE");
  process.exit(2);
}
try {
  await commands[command](...args);
} catch (e) {
  fail(`${command} ${args[0]}: ${e.stack ?? e}`);
}
if (failures.length) {
  console.error(failures.join("\n"));
  process.exit(1);
}
