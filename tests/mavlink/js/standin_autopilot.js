#!/usr/bin/env node
// A stand-in autopilot made with node-mavlink — another MAVLink
// implementation than alight's — for tests/mavlink (MavlinkInterop.*): it
// talks to a running mavlink.link stage over UDP on 127.0.0.1 and checks every
// frame the stage sends back.
//
//   node standin_autopilot.js --stage 127.0.0.1:PORT [--seconds 1.2]
//        [--frame body_frd|local_ned] [--key HEX [--ahead-s 3600]]
//
// It sends, as ArduPilot or PX4 would: HIGHRES_IMU at 200 Hz, ATTITUDE (nose
// east) and LOCAL_POSITION_NED (10, 20, -6 m) at 50 Hz, a TIMESYNC request
// every 0.1 s, a HEARTBEAT every 0.5 s. With --key every frame is signed (its
// clock --ahead-s ahead of this machine's, so that the stage must take its
// timestamps up), and it also sends 10 unsigned frames, 5 with a forged
// signature and one played again, which the stage must refuse.
//
// It checks each frame back: its checksum (node-mavlink's splitter), its
// signature with the key, rising signature timestamps above the stand-in's
// own once the stage has seen them, the sender (1, 191) and sequence, and the
// fields of HEARTBEAT, LANDING_TARGET (the pad of the test's mavtest.pose in
// the frame asked for), SET_ATTITUDE_TARGET (mavtest.command's) and the
// TIMESYNC answers. One JSON object on stdout: what it sent, what it heard,
// and every failure.
'use strict';
const { MavlinkUdp, options, sleep, euler } = require('./mavlink_udp');

const o = options(process.argv.slice(2), { seconds: '1.2', frame: 'body_frd', key: null, 'ahead-s': '3600' });
if (!o.stage) {
  console.error('usage: standin_autopilot.js --stage HOST:PORT [--seconds S] [--frame body_frd|local_ned] [--key HEX]');
  process.exit(2);
}
const key = o.key ? Buffer.from(o.key, 'hex') : null;
const end = new MavlinkUdp({
  system: 1, component: 1, remote: o.stage, key, signClockAheadMs: key ? 1000 * Number(o['ahead-s']) : 0,
});
const startNs = process.hrtime.bigint();
// Its clocks: booted a day before it started.
const bootUs = () => (process.hrtime.bigint() - startNs) / 1000n + 86_400_000_000n;
const bootMs = () => Number(bootUs() / 1000n) >>> 0;

const probes = new Map();    // ts1 -> {sentNs (hrtime: CLOCK_MONOTONIC, the stage's clock), signature timestamp}
const ourSigned = [];        // {sentNs, timestamp} of our signed frames
let imuGood = 0, replay = null;

function sendCounted(name, fields, opts) {
  const buffer = end.send(name, fields, opts);
  if (key && opts?.signed !== false) ourSigned.push({ sentNs: process.hrtime.bigint(), timestamp: buffer.readUIntLE(buffer.length - 12, 6) });
  return buffer;
}

async function fly() {
  await end.bind();
  // For --seconds of this machine's time, however late the timers fire on a loaded one.
  const until = process.hrtime.bigint() + BigInt(Math.round(Number(o.seconds) * 1e9));
  for (let tick = 0; process.hrtime.bigint() < until; ++tick) {
    const imu = sendCounted('HIGHRES_IMU', {
      time_usec: bootUs(), xacc: 0.5, yacc: -0.25, zacc: -9.75, xgyro: 0.125, ygyro: 0, zgyro: -0.0625,
      xmag: 0, ymag: 0, zmag: 0, abs_pressure: 0, diff_pressure: 0, pressure_alt: 0, temperature: 0,
      fields_updated: 63, id: 0,
    });
    ++imuGood;
    if (tick === 20) replay = imu;
    if (tick % 4 === 0) {
      sendCounted('ATTITUDE', { time_boot_ms: bootMs(), roll: 0, pitch: 0, yaw: Math.PI / 2, rollspeed: 0, pitchspeed: 0, yawspeed: 0 });
      sendCounted('LOCAL_POSITION_NED', { time_boot_ms: bootMs(), x: 10, y: 20, z: -6, vx: 0, vy: 0, vz: 0 });
    }
    if (tick % 20 === 0) {
      const ts1 = process.hrtime.bigint();
      const request = sendCounted('TIMESYNC', { tc1: 0n, ts1, target_system: 0, target_component: 0 });
      probes.set(ts1, { sentNs: ts1, timestamp: key ? request.readUIntLE(request.length - 12, 6) : 0 });
    }
    if (tick % 100 === 0)
      sendCounted('HEARTBEAT', { custom_mode: 0, type: 2, autopilot: 3, base_mode: 81, system_status: 4, mavlink_version: 3 });
    if (key && tick >= 60 && tick < 70)
      end.send('HEARTBEAT', { custom_mode: 0, type: 2, autopilot: 3, base_mode: 81, system_status: 4, mavlink_version: 3 }, { signed: false });
    if (key && tick >= 80 && tick < 85) {
      const forged = end.frame(require('./mavlink_udp').message('HIGHRES_IMU', { time_usec: bootUs(), xacc: 1, fields_updated: 7 }));
      forged[forged.length - 1] ^= 0x40;
      end.sendBytes(forged);
    }
    if (key && tick === 90) end.sendBytes(replay);
    await sleep(5);
  }
  await sleep(300);  // what the stage still sends
  end.close();
  check();
}

const near = (a, b, tolerance) => Math.abs(a - b) <= tolerance;
const text = (fields) => JSON.stringify(fields, (k, v) => (typeof v === 'bigint' ? v.toString() : v));

function check() {
  const counts = {};
  let lastSeq = null, lastTimestamp = 0;
  for (const r of end.received) {
    counts[r.name] = (counts[r.name] || 0) + 1;
    const f = r.fields, what = `${r.name} #${counts[r.name]}`;
    if (r.header.sysid !== 1 || r.header.compid !== 191) end.fail(`${what} from ${r.header.sysid}/${r.header.compid}`);
    if (lastSeq !== null && r.header.seq !== ((lastSeq + 1) & 255)) end.fail(`${what}: seq ${r.header.seq} after ${lastSeq}`);
    lastSeq = r.header.seq;
    if (key) {
      if (r.signature.timestamp <= lastTimestamp) end.fail(`${what}: timestamp ${r.signature.timestamp} not above ${lastTimestamp}`);
      lastTimestamp = r.signature.timestamp;
      // Our timestamps taken up: a TIMESYNC answer's is above its request's (which the stage
      // read before answering); any frame's above those of ours sent half a second before it
      // arrived (read by then, however loaded the machine).
      const request = r.name === 'TIMESYNC' ? probes.get(r.fields.ts1) : undefined;
      if (request && r.signature.timestamp <= request.timestamp)
        end.fail(`${what}: timestamp ${r.signature.timestamp} not above its request's ${request.timestamp}`);
      const seen = ourSigned.filter((s) => s.sentNs + 500_000_000n < r.at_ns);
      if (seen.length && r.signature.timestamp <= seen[seen.length - 1].timestamp)
        end.fail(`${what}: timestamp ${r.signature.timestamp} not above ours ${seen[seen.length - 1].timestamp}`);
    }
    if (r.name === 'HEARTBEAT') {
      if (f.type !== 18 || f.autopilot !== 8 || f.system_status !== 4 || f.mavlink_version !== 3)
        end.fail(`${what}: ${text(f)}`);
    } else if (r.name === 'LANDING_TARGET') {
      // The pad 1 m north, 2 m west, 6 m below a vehicle nose east: in the body
      // frame 2 m forward, 1 m right, 6 m down; in the autopilot's frame, from
      // (10, 20, -6): (9, 22, 0).
      const local = o.frame === 'local_ned';
      const [x, y, z] = local ? [9, 22, 0] : [2, 1, 6];
      if (f.frame !== (local ? 1 : 12) || !near(f.x, x, 1e-3) || !near(f.y, y, 1e-3) || !near(f.z, z, 1e-3) ||
          !near(f.distance, Math.sqrt(41), 1e-4) || !near(f.angle_x, Math.atan2(1, 6), 1e-5) ||
          !near(f.angle_y, Math.atan2(-2, 6), 1e-5) || f.type !== 2 || f.position_valid !== 1)
        end.fail(`${what}: ${text(f)}`);
    } else if (r.name === 'SET_ATTITUDE_TARGET') {
      // mavtest.command: roll 0.1, pitch -0.05, turning right at 0.5 rad/s from
      // the autopilot's heading (east), at most 20 degrees ahead; sinking at 0.3 of 1.5 m/s.
      const e = euler(f.q);
      if (f.type_mask !== 7 || f.target_system !== 1 || f.target_component !== 1 || !near(f.thrust, 0.4, 1e-6) ||
          !near(e.roll, 0.1, 1e-4) || !near(e.pitch, -0.05, 1e-4) || e.yaw < Math.PI / 2 - 1e-4 ||
          e.yaw > Math.PI / 2 + (20 * Math.PI) / 180 + 1e-4)
        end.fail(`${what}: ${text(f)} (roll ${e.roll}, pitch ${e.pitch}, yaw ${e.yaw})`);
    } else if (r.name === 'TIMESYNC') {
      // An answer: our ts1 back, the stage's time between our sending and its arrival.
      const probe = probes.get(f.ts1);
      if (probe === undefined || f.tc1 < probe.sentNs || f.tc1 > r.at_ns || f.target_system !== 1 || f.target_component !== 1)
        end.fail(`${what}: ${text(f)}`);
    } else {
      end.fail(`${what}: not expected`);
    }
  }
  process.stdout.write(JSON.stringify({
    sent: end.sent, imu_good: imuGood, probes: probes.size, received: counts, splitter: end.splitterCounts(),
    signed_timestamps: key ? { ours_last: ourSigned.length ? ourSigned[ourSigned.length - 1].timestamp : 0, stage_last: lastTimestamp } : null,
    failures: end.failures,
  }) + '\n');
}

fly().catch((e) => {
  console.error(e.stack || String(e));
  process.exit(1);
});
