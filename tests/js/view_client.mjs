// SPDX-License-Identifier: Apache-2.0
// node view_client.mjs URL SECONDS MODE [URDF_OUT]
// A client of `duet view` built on Foxglove's own client (@foxglove/ws-protocol over `ws`), decoding every message
// with Foxglove's OMG IDL deserializer from the schema the server advertised (tests/integration/view_test).
//   decode  subscribes to every channel as it is advertised; prints "msg\t<topic>\t<dump>" (Duet's exact text of a
//           value, as verify_mcap.mjs) for the first 200 messages of each, asks for /robot_description (written to
//           URDF_OUT), then per channel "summary\t<topic>\t<schemaName>\t<count>\t<lost>" (lost: gaps in header.seq)
//   count   the same without the message lines
//   stall   subscribes to everything and then never reads again (the socket is paused): a dead client
//   watch   the same as count; every mode also prints "event\t(un)advertise\t<topic>" as channels come and go
import { writeFileSync } from "node:fs";
import wsProtocol from "@foxglove/ws-protocol";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import WebSocket from "ws";
import { dump } from "./duet_dump.mjs";

const { FoxgloveClient } = wsProtocol;

const [url, seconds, mode, urdfOut] = process.argv.slice(2);
const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
const client = new FoxgloveClient({ ws });

let serverInfo = null;
const channels = new Map(); // channel id → {topic, schemaName, reader, defs, count, lost, lastSeq}
const bySub = new Map();
const lines = [];
client.on("serverInfo", (info) => { serverInfo = info; });
client.on("error", (e) => { process.stderr.write(`view_client: ${e?.message ?? e}\n`); });
const events = [];
client.on("unadvertise", (ids) => { for (const id of ids) events.push(`event\tunadvertise\t${channels.get(id)?.topic ?? id}`); });
let asset = -1;
client.on("fetchAssetResponse", (r) => { asset = r.status === 0 ? r.data.byteLength : -2; });
client.on("advertise", (list) => {
  for (const ch of list) {
    events.push(`event\tadvertise\t${ch.topic}`);
    if (ch.encoding === "json") {  // a derived channel (foxglove.FrameTransforms): JSON text
      const c = { topic: ch.topic, schemaName: ch.schemaName, json: true, count: 0, lost: 0n };
      channels.set(ch.id, c);
      bySub.set(client.subscribe(ch.id), c);
      continue;
    }
    if (ch.encoding !== "cdr" || ch.schemaEncoding !== "omgidl") throw new Error(`channel ${ch.topic}: ${ch.encoding}/${ch.schemaEncoding}`);
    const defs = parseIDL(ch.schema);
    const byName = new Map(defs.map((d) => [d.name, d]));
    if (!byName.has(ch.schemaName)) throw new Error(`schema ${ch.schemaName} not in its advertised IDL`);
    const c = { topic: ch.topic, schemaName: ch.schemaName, reader: new MessageReader(ch.schemaName, defs), defs: byName, count: 0, lost: 0n, lastSeq: -1n };
    channels.set(ch.id, c);
    bySub.set(client.subscribe(ch.id), c);
    if (mode === "stall") setTimeout(() => ws._socket?.pause(), 200);
  }
});
client.on("message", ({ subscriptionId, data }) => {
  const c = bySub.get(subscriptionId);
  if (!c) throw new Error(`message for unknown subscription ${subscriptionId}`);
  const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
  if (c.json) {
    const text = new TextDecoder().decode(bytes);
    JSON.parse(text);  // must be valid JSON
    if (mode === "decode" && c.count < 20) lines.push(`json\t${c.topic}\t${text}`);
    c.count++;
    return;
  }
  const value = c.reader.readMessage(bytes);
  const seq = BigInt(value.header.seq);
  if (c.lastSeq >= 0n && seq > c.lastSeq + 1n) c.lost += seq - c.lastSeq - 1n;
  if (seq > c.lastSeq) c.lastSeq = seq;
  if (mode === "decode" && c.count < 200) lines.push(`msg\t${c.topic}\t${dump(value, c.schemaName, c.defs)}`);
  c.count++;
});
let urdf = null;
client.on("parameterValues", (p) => {
  for (const x of p.parameters) if (x.name === "/robot_description") urdf = x.value;
});
ws.on("open", () => {
  if (mode === "decode")
    setTimeout(() => {
      client.getParameters(["/robot_description"], "urdf");
      client.fetchAsset("package://duet/robot.urdf", 1);
    }, 300);
});

setTimeout(() => {
  if (!serverInfo) { process.stderr.write("view_client: no serverInfo\n"); process.exit(1); }
  let out = `serverInfo\t${serverInfo.name}\t${serverInfo.capabilities.join(",")}\n`;
  if (lines.length) out += lines.join("\n") + "\n";
  if (events.length) out += events.join("\n") + "\n";
  for (const c of channels.values()) out += `summary\t${c.topic}\t${c.schemaName}\t${c.count}\t${c.lost}\n`;
  if (mode === "decode") {
    out += `param\t/robot_description\t${urdf === null ? -1 : urdf.length}\n`;
    out += `asset\tpackage://duet/robot.urdf\t${asset}\n`;
    if (urdfOut && urdf !== null) writeFileSync(urdfOut, urdf);
  }
  // Exit only once the pipe has taken everything (stdout to a pipe is asynchronous in Node).
  process.stdout.write(out, () => process.exit(0));
}, Number(seconds) * 1000);
