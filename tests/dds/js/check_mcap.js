// Reads an MCAP file with @mcap/core (indexed reader: footer, summary, chunk indexes,
// CRCs; then a stream reader over every record), decodes every message with its
// schema through @foxglove/omgidl-serialization, and prints one JSON line:
//   {"messages": N, "topics": {"rt/x": {"count": n, "schema": "pkg::msg::T", "first": {...}}}}
// Exit status 1 on any problem. Usage: node check_mcap.js FILE
"use strict";
const fs = require("node:fs");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");
const fzstd = require("fzstd");

const decompressHandlers = {
  zstd: (buffer, size) => {
    const out = fzstd.decompress(buffer);
    if (BigInt(out.length) !== size) throw new Error(`zstd chunk: ${out.length} bytes, expected ${size}`);
    return out;
  },
};

function jsonSafe(value) {
  return JSON.parse(JSON.stringify(value, (_k, v) => (typeof v === "bigint" ? v.toString() : ArrayBuffer.isView(v) ? Array.from(v).slice(0, 8) : v)));
}

async function main() {
  const file = process.argv[2];
  const bytes = fs.readFileSync(file);
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
  const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  const readers = new Map();
  const topics = {};
  let messages = 0;
  for (const [id, channel] of indexed.channelsById) {
    const schema = indexed.schemasById.get(channel.schemaId);
    if (!schema) throw new Error(`channel ${channel.topic} has no schema`);
    if (schema.encoding !== "omgidl") throw new Error(`schema ${schema.name}: encoding ${schema.encoding}`);
    if (channel.messageEncoding !== "cdr") throw new Error(`channel ${channel.topic}: encoding ${channel.messageEncoding}`);
    const text = new TextDecoder().decode(schema.data);
    readers.set(id, new MessageReader(schema.name, parseIDL(text)));
    topics[channel.topic] = { count: 0, schema: schema.name };
  }
  for await (const m of indexed.readMessages()) {
    const channel = indexed.channelsById.get(m.channelId);
    const decoded = readers.get(m.channelId).readMessage(m.data);
    const t = topics[channel.topic];
    if (t.count === 0) t.first = jsonSafe(decoded);
    t.count += 1;
    messages += 1;
  }
  const stats = indexed.statistics;
  if (stats && Number(stats.messageCount) !== messages)
    throw new Error(`statistics say ${stats.messageCount} messages, the chunks hold ${messages}`);
  // The same file as a stream, record by record.
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(bytes);
  let streamed = 0;
  let footer = false;
  for (let r; (r = stream.nextRecord()); ) {
    if (r.type === "Message") streamed += 1;
    if (r.type === "Footer") footer = true;
  }
  if (!stream.done() || !footer) throw new Error("the stream reader did not reach the footer");
  if (streamed !== messages) throw new Error(`stream reader: ${streamed} messages, indexed reader: ${messages}`);
  console.log(JSON.stringify({ messages, chunks: indexed.chunkIndexes.length, topics }));
}

main().catch((e) => {
  console.error(`check_mcap: ${e.stack || e}`);
  process.exit(1);
});
