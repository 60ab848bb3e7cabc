// Reads an MCAP file with @mcap/core and holds it to the MCAP registry's ros2 profile
// (https://mcap.dev/spec/registry): the header's profile is "ros2", every channel's
// message encoding is "cdr" with its offered_qos_profiles and its topic a ROS 2 name
// ("/landing/imu", as ROS 2's recorder names it), every schema is "ros2msg"
// (named pkg/msg/Type) or "ros2idl". Every message is decoded with its ros2msg schema
// by Foxglove's ROS 2 readers (@foxglove/rosmsg, @foxglove/rosmsg2-serialization), and
// must use its bytes exactly, but for the zeros that pad an RTPS serialized payload to a
// multiple of 4 bytes (Fast DDS 2.9 pads without saying so in the encapsulation options). With --any-profile only the summary is printed (a file of
// the default profile). Prints one JSON line:
//   {"profile": "ros2", "library": "...", "messages": N,
//    "topics": {"rt/x": {"count": n, "schema": "pkg/msg/T", "schema_encoding": "ros2msg",
//                        "qos": "...", "first": {...}}}}
// Exit status 1 on any problem. Usage: node check_ros2_mcap.js FILE [--any-profile]
"use strict";
const fs = require("node:fs");
const { McapIndexedReader } = require("@mcap/core");
const { parse } = require("@foxglove/rosmsg");
const { MessageReader } = require("@foxglove/rosmsg2-serialization");
const fzstd = require("fzstd");

// Chunks carry their CRC, which the reader checks: a wrong decompression cannot pass.
const decompressHandlers = { zstd: (buffer) => fzstd.decompress(buffer) };

/// A decoded message as JSON: 64-bit integers as strings, byte arrays cut to 8.
const jsonSafe = (value) =>
  JSON.parse(JSON.stringify(value, (_k, v) => (typeof v === "bigint" ? `${v}` : ArrayBuffer.isView(v) ? [...v.slice(0, 8)] : v)));

/// The bytes after `used` are what pads `data` to a multiple of 4: fewer than 4, all zero.
function isPadding(data, used) {
  if (data.length % 4 !== 0 || data.length - used >= 4) return false;
  return data.subarray(used).every((b) => b === 0);
}

async function main() {
  const file = process.argv[2];
  const anyProfile = process.argv.includes("--any-profile");
  const bytes = fs.readFileSync(file);
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
  const mcap = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  const out = { profile: mcap.header.profile, library: mcap.header.library, messages: 0, topics: {} };
  const problems = [];
  if (!anyProfile && mcap.header.profile !== "ros2") problems.push(`header profile '${mcap.header.profile}', not 'ros2'`);
  const readers = new Map();
  for (const [id, channel] of mcap.channelsById) {
    const schema = mcap.schemasById.get(channel.schemaId);
    const topic = (out.topics[channel.topic] = {
      count: 0,
      schema: schema ? schema.name : null,
      schema_encoding: schema ? schema.encoding : null,
      qos: channel.metadata.get("offered_qos_profiles") ?? null,
    });
    if (anyProfile) continue;
    if (!channel.topic.startsWith("/")) problems.push(`${channel.topic}: not a ROS 2 topic name (absolute, /...)`);
    if (channel.messageEncoding !== "cdr") problems.push(`${channel.topic}: message encoding '${channel.messageEncoding}'`);
    if (!topic.qos) problems.push(`${channel.topic}: no offered_qos_profiles`);
    if (!schema) {
      problems.push(`${channel.topic}: no schema`);
      continue;
    }
    if (schema.encoding !== "ros2msg" && schema.encoding !== "ros2idl")
      problems.push(`${channel.topic}: schema encoding '${schema.encoding}'`);
    if (!/^[a-z][a-z0-9_]*\/msg\/[A-Z][A-Za-z0-9]*$/.test(schema.name))
      problems.push(`${channel.topic}: schema name '${schema.name}' is not a package resource name`);
    if (schema.encoding === "ros2msg") {
      const definitions = parse(new TextDecoder().decode(schema.data), { ros2: true });
      readers.set(id, new MessageReader(definitions));
    }
  }
  for await (const m of mcap.readMessages()) {
    const topic = out.topics[mcap.channelsById.get(m.channelId).topic];
    const reader = readers.get(m.channelId);
    if (reader) {
      const decoded = reader.readMessage(m.data);
      if (reader.lastReadHadTrailingBytes() && !isPadding(m.data, reader.lastReadByteLength()))
        problems.push(`${mcap.channelsById.get(m.channelId).topic}: message ${m.sequence} has bytes its schema does not describe`);
      if (topic.count === 0) topic.first = jsonSafe(decoded);
    }
    topic.count += 1;
    out.messages += 1;
  }
  if (problems.length) throw new Error(problems.join("\n"));
  console.log(JSON.stringify(out));
}

main().catch((e) => {
  console.error(`check_ros2_mcap: ${e.stack || e}`);
  process.exit(1);
});
