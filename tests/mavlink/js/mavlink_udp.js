// A MAVLink 2 end over UDP on 127.0.0.1 with node-mavlink, for the stand-ins
// of tests/mavlink (standin_autopilot.js, standin_gimbal.js): frames out,
// signed or not; frames in through node-mavlink's splitter (which checks each
// checksum) and parser, each decoded and its signature checked; a list of
// what was wrong, for the test to print.
'use strict';
const dgram = require('dgram');
const {
  MavLinkProtocolV2, MavLinkPacketSplitter, MavLinkPacketParser, MavLinkPacketSignature,
} = require('node-mavlink');
const mappings = require('mavlink-mappings');

const REGISTRY = { ...mappings.minimal.REGISTRY, ...mappings.standard.REGISTRY, ...mappings.common.REGISTRY };
const byName = Object.fromEntries(Object.values(REGISTRY).map((m) => [m.MSG_NAME, m]));

/// Command-line options as --name value pairs (flags without a value are true).
function options(argv, defaults) {
  const o = { ...defaults };
  for (let i = 0; i < argv.length; ++i) {
    if (!argv[i].startsWith('--')) throw new Error(`not an option: ${argv[i]}`);
    const name = argv[i].slice(2);
    o[name] = i + 1 < argv.length && !argv[i + 1].startsWith('--') ? argv[++i] : true;
  }
  return o;
}

/// A message of `name` with its fields (MAVLink names) set; 64-bit integers as BigInt.
function message(name, fields) {
  const Message = byName[name];
  if (!Message) throw new Error(`no message ${name}`);
  const m = new Message();
  for (const f of Message.FIELDS) {
    if (!(f.source in fields)) continue;
    const v = fields[f.source];
    m[f.name] = f.type === 'uint64_t' || f.type === 'int64_t' ? BigInt(v) : v;
  }
  return m;
}

/// A decoded message's fields by their MAVLink names.
function fieldsOf(data) {
  const out = {};
  for (const f of data.constructor.FIELDS) out[f.source] = data[f.name];
  return out;
}

class MavlinkUdp {
  /// `key`: a 32-byte Buffer to sign with and check with, or null.
  constructor({ system, component, remote, key = null, link = 0, signClockAheadMs = 0 }) {
    this.system = system;
    this.component = component;
    const [host, port] = remote.split(':');
    this.remote = { host, port: Number(port) };
    this.key = key;
    this.link = link;
    this.signClockAheadMs = signClockAheadMs;
    this.lastSignedMs = 0;
    this.seq = 0;
    this.sent = {};
    this.failures = [];
    this.received = [];  // {name, fields, header, signature, at_ns}
    this.stats = { datagrams: 0 };
    this.socket = dgram.createSocket('udp4');
    this.splitter = new MavLinkPacketSplitter({}, { onCrcError: () => this.fail('a frame with a wrong checksum') });
    this.parser = new MavLinkPacketParser();
    this.splitter.pipe(this.parser);
    this.parser.on('data', (packet) => this.heard(packet));
    this.socket.on('message', (datagram) => {
      ++this.stats.datagrams;
      this.arrivalNs = process.hrtime.bigint();
      this.splitter.write(datagram);
    });
  }

  bind() {
    return new Promise((resolve) => this.socket.bind(0, '127.0.0.1', resolve));
  }

  fail(what) {
    if (this.failures.length < 50) this.failures.push(what);
  }

  /// Serialises (and with a key signs) `m`; returns the bytes without sending them.
  frame(m, { signed = this.key !== null, seq = this.seq++ & 255 } = {}) {
    const protocol = new MavLinkProtocolV2(this.system, this.component, signed ? MavLinkProtocolV2.IFLAG_SIGNED : 0);
    let buffer = protocol.serialize(m, seq);
    if (signed) {
      // Strictly rising timestamps (node-mavlink signs whole milliseconds).
      this.lastSignedMs = Math.max(Date.now() + this.signClockAheadMs, this.lastSignedMs + 1);
      buffer = protocol.sign(buffer, this.link, this.key, this.lastSignedMs);
    }
    return buffer;
  }

  sendBytes(buffer) {
    this.socket.send(buffer, this.remote.port, this.remote.host);
  }

  send(name, fields, options = {}) {
    this.sent[name] = (this.sent[name] || 0) + 1;
    const buffer = this.frame(message(name, fields), options);
    this.sendBytes(buffer);
    return buffer;
  }

  heard(packet) {
    const Message = REGISTRY[packet.header.msgid];
    if (!Message) return this.fail(`an unknown message ${packet.header.msgid}`);
    let signature = null;
    if (this.key) {
      if (!packet.signature) return this.fail(`${Message.MSG_NAME} unsigned on a signed link`);
      if (!packet.signature.matches(this.key)) return this.fail(`${Message.MSG_NAME} with a bad signature`);
      signature = { link: packet.signature.linkId, timestamp: packet.signature.timestamp };
    } else if (packet.signature) {
      this.fail(`${Message.MSG_NAME} signed on an unsigned link`);
    }
    const data = packet.protocol.data(packet.payload, Message);
    this.received.push({
      name: Message.MSG_NAME, fields: fieldsOf(data), header: packet.header, signature, at_ns: this.arrivalNs,
    });
  }

  close() {
    this.socket.close();
  }

  /// What the splitter counted: frames with a wrong checksum, unknown ones.
  splitterCounts() {
    return {
      valid: this.splitter.validPackages, invalid: this.splitter.invalidPackages,
      unknown: this.splitter.unknownPackagesCount,
    };
  }
}

const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

/// Yaw, pitch, roll [rad] (ZYX) of a quaternion w x y z.
function euler([w, x, y, z]) {
  return {
    roll: Math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)),
    pitch: Math.asin(Math.max(-1, Math.min(1, 2 * (w * y - z * x)))),
    yaw: Math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)),
  };
}

module.exports = { MavlinkUdp, MavLinkPacketSignature, message, options, sleep, euler, byName };
