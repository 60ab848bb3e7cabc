#!/usr/bin/env node
// Writes tests/mavlink/golden_frames.txt: MAVLink 2 frames made by node-mavlink
// (another implementation than alight's), unsigned and signed, one a line with
// the fields, ids, sequence number and signature they were made of, for
// codec_test (MavlinkGolden.*): alight's parser must read the same fields
// from them, and alight's encoder and signer make the same bytes.
//
//   cd tests/mavlink/js && npm ci && node golden_frames.js
//
// Deterministic: the same versions of node-mavlink and mavlink-mappings
// (package-lock.json) write the same file.
'use strict';
const fs = require('fs');
const path = require('path');
const { MavLinkProtocolV2, MavLinkPacketSignature } = require('node-mavlink');
const mappings = require('mavlink-mappings');

const REGISTRY = { ...mappings.minimal.REGISTRY, ...mappings.standard.REGISTRY, ...mappings.common.REGISTRY };
const byName = Object.fromEntries(Object.values(REGISTRY).map((m) => [m.MSG_NAME, m]));

// The signing key as ground stations make it of a passphrase (SHA-256 of it).
const PASSPHRASE = 'alight golden frames';
const KEY = MavLinkPacketSignature.key(PASSPHRASE);
// Signature times [ms since 1970]: 2026-06-01 and on.
const SIGNED_AT_MS = Date.UTC(2026, 5, 1);

// Field values by their MAVLink names; 64-bit integers as decimal strings.
const frames = [
  ['HEARTBEAT', { custom_mode: 4, type: 2, autopilot: 3, base_mode: 81, system_status: 4, mavlink_version: 3 }],
  ['ATTITUDE', { time_boot_ms: 123456, roll: 0.1, pitch: -0.05, yaw: 1.5707963, rollspeed: 0.01, pitchspeed: -0.02, yawspeed: 0.5 }],
  ['LOCAL_POSITION_NED', { time_boot_ms: 4294967000, x: 10.25, y: -20.5, z: -6.125, vx: 1, vy: 0, vz: -0.3 }],
  ['HIGHRES_IMU', {
    time_usec: '1000000000123', xacc: 0.5, yacc: -0.25, zacc: -9.80665, xgyro: 0.125, ygyro: 0, zgyro: -0.0625,
    xmag: 0.2, ymag: 0, zmag: 0.4, abs_pressure: 1013.25, diff_pressure: 0, pressure_alt: 12.5, temperature: 21.5,
    fields_updated: 63, id: 1,
  }],
  ['HIGHRES_IMU', {  // the extension zero: cut with the trailing zeros
    time_usec: '77', xacc: 1, yacc: 2, zacc: 3, xgyro: 0, ygyro: 0, zgyro: 0, xmag: 0, ymag: 0, zmag: 0,
    abs_pressure: 0, diff_pressure: 0, pressure_alt: 0, temperature: 0, fields_updated: 7, id: 0,
  }],
  ['TIMESYNC', { tc1: '0', ts1: '-1234567890123', target_system: 0, target_component: 0 }],
  ['TIMESYNC', { tc1: '987654321987654', ts1: '123456789', target_system: 1, target_component: 2 }],
  ['SET_ATTITUDE_TARGET', {
    time_boot_ms: 5000, q: [0.7071068, 0, 0, 0.7071068], body_roll_rate: 0, body_pitch_rate: 0, body_yaw_rate: 0,
    thrust: 0.4, target_system: 1, target_component: 1, type_mask: 7, thrust_body: [0, 0, 0],
  }],
  ['LANDING_TARGET', {
    time_usec: '1767225600000000', target_num: 0, frame: 12, angle_x: 0.16514868, angle_y: -0.32175055,
    distance: 6.4031243, size_x: 0, size_y: 0, x: 2, y: 1, z: 6, q: [1, 0, 0, 0], type: 2, position_valid: 1,
  }],
  ['LANDING_TARGET', {
    time_usec: '42', target_num: 0, frame: 1, angle_x: 0.1, angle_y: -0.2, distance: 6.4, size_x: 0, size_y: 0,
    x: 9, y: 22, z: 0.0001, q: [1, 0, 0, 0], type: 2, position_valid: 1,
  }],
  ['GIMBAL_DEVICE_SET_ATTITUDE', {
    q: [0.9238795, 0, 0.3826834, 0], angular_velocity_x: NaN, angular_velocity_y: NaN, angular_velocity_z: NaN,
    flags: 44, target_system: 1, target_component: 154,
  }],
  ['GIMBAL_DEVICE_ATTITUDE_STATUS', {
    time_boot_ms: 777, q: [0.9238795, 0, 0.3826834, 0], angular_velocity_x: 0, angular_velocity_y: 0.1,
    angular_velocity_z: -0.2, failure_flags: 0, flags: 44, target_system: 0, target_component: 0,
    delta_yaw: 0.5, delta_yaw_velocity: NaN, gimbal_device_id: 0,
  }],
];

const int64 = new Set(['int64_t', 'uint64_t']);
// JSON has no NaN: written as the string "NaN".
const jsonValue = (v) => (Array.isArray(v) ? v.map(jsonValue) : typeof v === 'number' && Number.isNaN(v) ? 'NaN' : v);
const jsonFields = (fields) => Object.fromEntries(Object.entries(fields).map(([k, v]) => [k, jsonValue(v)]));

const lines = [
  `# MAVLink 2 frames by node-mavlink ${require('node-mavlink/package.json').version} with mavlink-mappings ` +
    `${require('mavlink-mappings/package.json').version}, written by tests/mavlink/js/golden_frames.js.`,
  `# Signed frames: link id, timestamp (10 us since 2015) and the key SHA-256("${PASSPHRASE}").`,
  '# One JSON object a line: message, id, seq, system, component, fields, [signature], hex.',
];
let seq = 250;  // through the wrap
frames.forEach(([name, fields], i) => {
  for (const signed of [false, true]) {
    const Message = byName[name];
    if (!Message) throw new Error(`no message ${name}`);
    const message = new Message();
    for (const f of Message.FIELDS) {
      if (!(f.source in fields)) throw new Error(`${name}: no value for ${f.source}`);
      const v = fields[f.source];
      message[f.name] = int64.has(f.type) ? BigInt(v) : v;
    }
    const system = 1 + (i % 3), component = signed ? 191 : 1;
    const protocol = new MavLinkProtocolV2(system, component, signed ? MavLinkProtocolV2.IFLAG_SIGNED : 0);
    let buffer = protocol.serialize(message, seq & 255);
    const record = { message: name, id: Message.MSG_ID, seq: seq & 255, system, component, fields: jsonFields(fields) };
    if (signed) {
      const link = i % 4, at = SIGNED_AT_MS + 1000 * i;
      buffer = protocol.sign(buffer, link, KEY, at);
      record.signature = {
        link, timestamp: new MavLinkPacketSignature(buffer).timestamp, unix_ms: at,
        key: KEY.toString('hex'), passphrase: PASSPHRASE,
      };
    }
    record.hex = buffer.toString('hex');
    lines.push(JSON.stringify(record));
    ++seq;
  }
});
const out = process.argv[2] || path.join(__dirname, '..', 'golden_frames.txt');
fs.writeFileSync(out, lines.join('\n') + '\n');
console.log(`golden_frames.js: ${lines.length - 3} frames into ${out}`);
