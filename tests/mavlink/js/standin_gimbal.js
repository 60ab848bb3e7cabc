#!/usr/bin/env node
// A stand-in gimbal device of MAVLink's gimbal protocol v2, made with
// node-mavlink, for tests/gimbal (MavlinkGimbal.*): it talks to a running
// gimbal.mavlink stage over UDP on 127.0.0.1 as a gimbal would.
//
//   node standin_gimbal.js --stage 127.0.0.1:PORT [--seconds 1.2] [--rate-deg-s 200]
//
// As system 1, component 154 (MAV_COMP_ID_GIMBAL) it sends a HEARTBEAT
// (MAV_TYPE_GIMBAL) every 0.5 s and GIMBAL_DEVICE_ATTITUDE_STATUS at 50 Hz:
// its attitude in the vehicle frame, turning towards the last attitude set at
// --rate-deg-s about each axis. It checks every frame the stage sends:
// checksum (node-mavlink's splitter), sender, and of each
// GIMBAL_DEVICE_SET_ATTITUDE the target (1, 154), the flags (yaw in the
// vehicle frame, no horizon lock, no retract or neutral), the rates (NaN: its
// own), a unit quaternion without roll. One JSON object on stdout.
'use strict';
const { MavlinkUdp, options, sleep, euler } = require('./mavlink_udp');

const o = options(process.argv.slice(2), { seconds: '1.2', 'rate-deg-s': '200' });
if (!o.stage) {
  console.error('usage: standin_gimbal.js --stage HOST:PORT [--seconds S] [--rate-deg-s R]');
  process.exit(2);
}
const YAW_IN_VEHICLE_FRAME = 32;
const end = new MavlinkUdp({ system: 1, component: 154, remote: o.stage });
const startNs = process.hrtime.bigint();
const bootMs = () => Number((process.hrtime.bigint() - startNs) / 1_000_000n + 5000n) >>> 0;
const rate = (Number(o['rate-deg-s']) * Math.PI) / 180;

// Its attitude (yaw, pitch) and where it was told to go.
let yaw = 0, pitch = 0, yawRate = 0, pitchRate = 0;
let target = null;
let checked = 0;

/// q = R_z(yaw) R_y(pitch), w x y z.
const quaternion = (y, p) => [
  Math.cos(y / 2) * Math.cos(p / 2), -Math.sin(y / 2) * Math.sin(p / 2),
  Math.cos(y / 2) * Math.sin(p / 2), Math.sin(y / 2) * Math.cos(p / 2),
];

function step(dt) {
  const toward = (at, want) => {
    const d = Math.max(-rate * dt, Math.min(rate * dt, want - at));
    return [at + d, d / dt];
  };
  if (!target) return;
  [yaw, yawRate] = toward(yaw, target.yaw);
  [pitch, pitchRate] = toward(pitch, target.pitch);
}

function checkNew() {
  for (; checked < end.received.length; ++checked) {
    const r = end.received[checked], f = r.fields, what = `${r.name} #${checked + 1}`;
    if (r.header.sysid !== 1 || r.header.compid !== 191) end.fail(`${what} from ${r.header.sysid}/${r.header.compid}`);
    if (r.name === 'HEARTBEAT') {
      if (f.type !== 18 || f.autopilot !== 8) end.fail(`${what}: ${JSON.stringify(f)}`);
    } else if (r.name === 'GIMBAL_DEVICE_SET_ATTITUDE') {
      const norm = Math.hypot(...f.q), e = euler(f.q);
      if (f.target_system !== 1 || f.target_component !== 154 || f.flags !== YAW_IN_VEHICLE_FRAME ||
          !Number.isNaN(f.angular_velocity_x) || !Number.isNaN(f.angular_velocity_y) ||
          !Number.isNaN(f.angular_velocity_z) || Math.abs(norm - 1) > 1e-6 || Math.abs(e.roll) > 1e-6)
        end.fail(`${what}: ${JSON.stringify(f, (k, v) => (Number.isNaN(v) ? 'NaN' : v))}`);
      target = { yaw: e.yaw, pitch: e.pitch };
    } else {
      end.fail(`${what}: not expected`);
    }
  }
}

async function run() {
  await end.bind();
  const until = process.hrtime.bigint() + BigInt(Math.round(Number(o.seconds) * 1e9));
  let last = process.hrtime.bigint();
  let statuses = 0, heartbeats = 0;
  for (let tick = 0; process.hrtime.bigint() < until; ++tick) {
    const now = process.hrtime.bigint();
    step(Number(now - last) * 1e-9);
    last = now;
    checkNew();
    if (tick % 25 === 0) {
      end.send('HEARTBEAT', { custom_mode: 0, type: 26, autopilot: 8, base_mode: 0, system_status: 4, mavlink_version: 3 });
      ++heartbeats;
    }
    // The angular velocity in the vehicle frame: yaw about z, pitch about the turned y.
    end.send('GIMBAL_DEVICE_ATTITUDE_STATUS', {
      target_system: 0, target_component: 0, time_boot_ms: bootMs(), flags: YAW_IN_VEHICLE_FRAME,
      q: quaternion(yaw, pitch), angular_velocity_x: -Math.sin(yaw) * pitchRate,
      angular_velocity_y: Math.cos(yaw) * pitchRate, angular_velocity_z: yawRate, failure_flags: 0,
      delta_yaw: NaN, delta_yaw_velocity: NaN, gimbal_device_id: 0,
    });
    ++statuses;
    await sleep(20);
  }
  await sleep(100);
  checkNew();
  end.close();
  const counts = {};
  for (const r of end.received) counts[r.name] = (counts[r.name] || 0) + 1;
  process.stdout.write(JSON.stringify({
    statuses, heartbeats, received: counts, target, attitude: { yaw, pitch }, splitter: end.splitterCounts(),
    failures: end.failures,
  }) + '\n');
}

run().catch((e) => {
  console.error(e.stack || String(e));
  process.exit(1);
});
