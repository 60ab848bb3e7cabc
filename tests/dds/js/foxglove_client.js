// A real Foxglove WebSocket client (@foxglove/ws-protocol over ws): connects to
// alight-ground foxglove, waits for the channels of the given topics, subscribes,
// decodes N messages of each with the advertised OMG IDL schema, and prints one JSON
// line {"serverInfo": ..., "topics": {"rt/x": {"count": n, "schema": ..., "last": {...}}}}.
// Exit status 1 on a timeout or a problem.
// Usage: node foxglove_client.js ws://127.0.0.1:PORT N TIMEOUT_S TOPIC...
"use strict";
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");

const [url, nText, timeoutText, ...wanted] = process.argv.slice(2);
const need = Number(nText);
const result = { serverInfo: null, topics: {} };
const subs = new Map();

const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
const client = new FoxgloveClient({ ws });
const timer = setTimeout(() => {
  console.error(`foxglove_client: timeout; got ${JSON.stringify(result)}`);
  process.exit(1);
}, Number(timeoutText) * 1000);

function done() {
  return wanted.every((t) => result.topics[t] && result.topics[t].count >= need);
}

client.on("serverInfo", (info) => {
  result.serverInfo = { name: info.name, capabilities: info.capabilities };
});
client.on("error", (e) => {
  console.error(`foxglove_client: ${e}`);
  process.exit(1);
});
client.on("advertise", (channels) => {
  for (const ch of channels) {
    if (!wanted.includes(ch.topic)) continue;
    if (ch.encoding !== "cdr" || ch.schemaEncoding !== "omgidl") throw new Error(`${ch.topic}: ${ch.encoding}/${ch.schemaEncoding}`);
    const reader = new MessageReader(ch.schemaName, parseIDL(ch.schema));
    const id = client.subscribe(ch.id);
    subs.set(id, { topic: ch.topic, reader });
    result.topics[ch.topic] = { count: 0, schema: ch.schemaName };
  }
});
let finished = false;  // messages still in flight after the unsubscribe must not print again
client.on("message", ({ subscriptionId, data }) => {
  const s = subs.get(subscriptionId);
  if (!s) return;
  const msg = s.reader.readMessage(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
  const t = result.topics[s.topic];
  t.count += 1;
  t.last = JSON.parse(JSON.stringify(msg, (_k, v) => (typeof v === "bigint" ? v.toString() : v)));
  if (!finished && done()) {
    finished = true;
    clearTimeout(timer);
    for (const id of subs.keys()) client.unsubscribe(id);
    console.log(JSON.stringify(result));
    client.close();
    setTimeout(() => process.exit(0), 50);
  }
});
