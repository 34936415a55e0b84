// SPDX-License-Identifier: Apache-2.0
// node verify_mcap.mjs FILE.mcap
// Reads a Duet recording with the official MCAP reader (@mcap/core, indexed: summary, chunk indexes, message
// indexes, CRCs) and decodes every message with Foxglove's OMG IDL deserializer from the channel's `omgidl`
// schema. Prints one line per message: "<topic>\t<dump>", where <dump> is Duet's exact text of a value
// (duet::mw::dump: doubles as 64-bit hex patterns, integers and booleans as decimal, strings JSON-escaped), so the
// C++ test compares it to the values the publishers sent. Exit 1 with a reason on any failure.
import { open } from "node:fs/promises";
import { McapIndexedReader } from "@mcap/core";
import { loadDecompressHandlers } from "@mcap/support";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { dump } from "./duet_dump.mjs";

const file = process.argv[2];
const fh = await open(file, "r");
const size = BigInt((await fh.stat()).size);
const readable = {
  size: async () => size,
  read: async (offset, length) => {
    const buf = new Uint8Array(Number(length));
    await fh.read(buf, 0, Number(length), Number(offset));
    return buf;
  },
};
const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers: await loadDecompressHandlers() });

const decoders = new Map();
for (const [id, ch] of reader.channelsById) {
  const schema = reader.schemasById.get(ch.schemaId);
  if (!schema || schema.encoding !== "omgidl" || ch.messageEncoding !== "cdr")
    throw new Error(`channel ${ch.topic}: schema ${schema?.encoding}/${ch.messageEncoding}, expected omgidl/cdr`);
  const text = new TextDecoder().decode(schema.data);
  const defs = parseIDL(text);
  const byName = new Map(defs.map((d) => [d.name, d]));
  if (!byName.has(schema.name)) throw new Error(`schema ${schema.name} not defined in its own IDL text`);
  decoders.set(id, { topic: ch.topic, type: schema.name, reader: new MessageReader(schema.name, defs), byName });
}
let n = 0;
const lines = [];
for await (const m of reader.readMessages()) {
  const d = decoders.get(m.channelId);
  const value = d.reader.readMessage(m.data);
  lines.push(`${d.topic}\t${dump(value, d.type, d.byName)}`);
  if (lines.length >= 4096) {
    process.stdout.write(lines.join("\n") + "\n");
    lines.length = 0;
  }
  n++;
}
if (lines.length) process.stdout.write(lines.join("\n") + "\n");
const stats = reader.statistics;
if (stats && BigInt(n) !== stats.messageCount) throw new Error(`read ${n} messages, statistics say ${stats.messageCount}`);
process.stderr.write(`verify_mcap: ${n} messages, ${reader.chunkIndexes.length} chunks, ${decoders.size} channels\n`);
await fh.close();
