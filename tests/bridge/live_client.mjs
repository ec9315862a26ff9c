// A client of fcs_bridge made only of code nobody in fcs wrote: @foxglove/ws-protocol's
// FoxgloveClient over the `ws` WebSocket library, decoding with @foxglove/omgidl-parser and
// @foxglove/omgidl-serialization from the schemas the bridge advertises.
//
//   node live_client.mjs URL SECONDS OUT.json
// Opens two connections for SECONDS: URL as is (CDR channels, subprotocol
// foxglove.websocket.v1) and URL?encoding=json (JSON channels, foxglove.sdk.v1), subscribes to
// every channel on both, decodes every message, and writes OUT.json: the channels, counts per
// topic, decode failures, every fcs/actuators/command sample (flattened to the field table's
// names), and the comparison of each JSON object with the CDR-decoded sample of the same
// topic and header.seq. Exit 0 unless it could not connect.
import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";
import idlParser from "@foxglove/omgidl-parser";
import serialization from "@foxglove/omgidl-serialization";
import { writeFileSync } from "node:fs";

const { FoxgloveClient } = wsProtocol;
const { parseIDL } = idlParser;
const { MessageReader } = serialization;
const [url, secondsText, outPath] = process.argv.slice(2);
const seconds = Number(secondsText);

/// A decoded sample as the field table names it: nested members joined by '.', arrays [i].
function flatten(value, prefix = "", out = {}) {
  if (value !== null && typeof value === "object" && !ArrayBuffer.isView(value) && !Array.isArray(value)) {
    for (const [k, v] of Object.entries(value)) flatten(v, prefix ? `${prefix}.${k}` : k, out);
  } else if (ArrayBuffer.isView(value) || Array.isArray(value)) {
    Array.from(value).forEach((v, i) => flatten(v, `${prefix}[${i}]`, out));
  } else {
    out[prefix] = value;
  }
  return out;
}

/// For OUT.json: 64-bit integers (BigInt) as decimal strings, doubles as JSON numbers (shortest round trip).
const replacer = (_k, v) => (typeof v === "bigint" ? v.toString() : v);

function connect(address, subprotocol, onMessage) {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(address, [subprotocol]);
    const client = new FoxgloveClient({ ws });
    const state = { client, ws, channels: new Map(), readers: new Map(), serverInfo: null, statuses: [], times: 0,
                    subprotocol: null, decodeErrors: [] };
    ws.on("upgrade", (res) => { state.subprotocol = res.headers["sec-websocket-protocol"] ?? null; });
    client.on("serverInfo", (info) => { state.serverInfo = info; });
    client.on("status", (s) => state.statuses.push(s));
    client.on("time", () => { state.times += 1; });
    client.on("error", (e) => reject(e));
    client.on("advertise", (channels) => {
      for (const c of channels) {
        state.channels.set(c.id, c);
        if (c.encoding === "cdr") state.readers.set(c.id, new MessageReader(c.schemaName, parseIDL(c.schema)));
        const sub = client.subscribe(c.id);
        state.channels.get(c.id).subscription = sub;
      }
      resolve(state);
    });
    client.on("message", ({ subscriptionId, timestamp, data }) => {
      const channel = [...state.channels.values()].find((c) => c.subscription === subscriptionId);
      if (!channel) return state.decodeErrors.push(`a message of unknown subscription ${subscriptionId}`);
      let value;
      try {
        value = channel.encoding === "cdr" ? state.readers.get(channel.id).readMessage(data)
                                           : JSON.parse(new TextDecoder().decode(data));
      } catch (e) {
        return state.decodeErrors.push(`${channel.topic}: ${e.message}`);
      }
      onMessage(channel, value, timestamp);
    });
  });
}

const cdrByTopic = {}, jsonByTopic = {}, counts = { cdr: {}, json: {} }, command = [];
const cdr = await connect(url, "foxglove.websocket.v1", (channel, value, timestamp) => {
  const flat = flatten(value);
  counts.cdr[channel.topic] = (counts.cdr[channel.topic] ?? 0) + 1;
  // (keyed as JSON.parse reads the numbers of the same sample: 64-bit integers as doubles)
  (cdrByTopic[channel.topic] ??= new Map()).set(`${Number(flat["header.seq"])}/${Number(flat["header.stamp_ns"])}`, flat);
  if (channel.topic === "fcs/actuators/command") command.push({ timestamp, fields: flat });
});
const sep = url.includes("?") ? "&" : "?";
const json = await connect(`${url}${sep}encoding=json`, "foxglove.sdk.v1", (channel, value) => {
  counts.json[channel.topic] = (counts.json[channel.topic] ?? 0) + 1;
  (jsonByTopic[channel.topic] ??= []).push(value);
});
await new Promise((r) => setTimeout(r, seconds * 1000));
cdr.client.close();
json.client.close();

// Each JSON object against the CDR sample of its topic and seq (and stamp: fcs/health has many
// writers, each with its own seq): same keys in the same order, same values (enums by name,
// non-finite doubles null, 64-bit integers as the nearest double, as JSON.parse reads them).
const enumsOf = new Map([...json.channels.values()].map((c) => [c.topic, JSON.parse(c.schema).properties]));
const mismatches = [];
let compared = 0;
for (const [topic, objects] of Object.entries(jsonByTopic)) {
  const properties = enumsOf.get(topic);
  for (const o of objects) {
    const key = `${o["header.seq"]}/${o["header.stamp_ns"]}`;
    const f = cdrByTopic[topic]?.get(key);
    if (!f) continue;  // (not received on the CDR connection in its window)
    compared += 1;
    const keys = Object.keys(o), want = Object.keys(f);
    if (keys.join(",") !== want.join(",")) { mismatches.push(`${topic} ${key}: keys ${keys} vs ${want}`); continue; }
    for (const k of keys) {
      let expect = f[k];
      if (properties[k]?.enum) expect = properties[k].enum[expect];
      else if (typeof expect === "bigint") expect = Number(expect);
      else if (typeof expect === "number" && !Number.isFinite(expect)) expect = null;
      if (o[k] !== expect && mismatches.length < 50) mismatches.push(`${topic} seq ${key} ${k}: json ${o[k]} vs cdr ${expect}`);
    }
  }
}

const describe = (s) => ({
  subprotocol: s.subprotocol, serverInfo: s.serverInfo, statuses: s.statuses, times: s.times, decodeErrors: s.decodeErrors,
  channels: [...s.channels.values()].map(({ id, topic, encoding, schemaName, schemaEncoding }) =>
    ({ id, topic, encoding, schemaName, schemaEncoding })),
});
writeFileSync(outPath, JSON.stringify({ cdr: describe(cdr), json: describe(json), counts, command, compared, mismatches },
                                      replacer));
