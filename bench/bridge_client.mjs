// A bench client of fcs_bridge (bench/bridge.py): FoxgloveClient over ws, subscribes to every
// channel and counts what arrives, decoding nothing (its own cost stays out of the figures).
//   node bridge_client.mjs URL SECONDS  -> prints {"messages": N} when SECONDS are over
import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;
const [url, seconds] = process.argv.slice(2);
const client = new FoxgloveClient({ ws: new WebSocket(url, ["foxglove.websocket.v1"]) });
let messages = 0;
client.on("advertise", (channels) => channels.forEach((c) => client.subscribe(c.id)));
client.on("message", () => { messages += 1; });
setTimeout(() => { client.close(); console.log(JSON.stringify({ messages })); }, Number(seconds) * 1000);
