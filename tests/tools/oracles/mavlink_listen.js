// Listens on the loopback address for MAVLink and prints what node-mavlink decodes, as JSON:
// first a line with the UDP port it listens on, then, once `count` messages have come (or
// `timeout_s` passed with none new), one line: every message's header and fields, and the
// counts of packets it took as valid, unknown and invalid (a bad checksum). Test-only.
//   node mavlink_listen.js COUNT [TIMEOUT_S]
"use strict";
const dgram = require("node:dgram");
const { MavLinkPacketSplitter, MavLinkPacketParser, minimal, common } = require("node-mavlink");

const wanted = Number(process.argv[2]);
const timeoutMs = 1000 * Number(process.argv[3] || 10);
const registry = { ...minimal.REGISTRY, ...common.REGISTRY };
const splitter = new MavLinkPacketSplitter();
const parser = splitter.pipe(new MavLinkPacketParser());
const messages = [];
const socket = dgram.createSocket("udp4");
let timer;
let done = false;

function plain(value) {
  if (typeof value === "bigint") return value.toString();
  if (Array.isArray(value)) return value.map(plain);
  return value;
}

function finish() {
  if (done) return;
  done = true;
  clearTimeout(timer);
  const counts = { valid: splitter.validPackages, unknown: splitter.unknownPackagesCount, invalid: splitter.invalidPackages };
  process.stdout.write(JSON.stringify({ counts, messages }) + "\n");
  socket.close();
}

function rearm() {
  if (done) return;
  clearTimeout(timer);
  timer = setTimeout(finish, timeoutMs);
}

parser.on("data", (packet) => {
  const clazz = registry[packet.header.msgid];
  const message = { msgid: packet.header.msgid, seq: packet.header.seq, sysid: packet.header.sysid, compid: packet.header.compid,
                    magic: packet.header.magic, fields: {} };
  if (clazz) {
    const data = packet.protocol.data(packet.payload, clazz);
    for (const field of clazz.FIELDS) message.fields[field.source] = plain(data[field.name]);
  }
  messages.push(message);
  if (messages.length >= wanted) setImmediate(finish);
});
socket.on("message", (datagram) => {
  splitter.write(datagram);
  rearm();
});
socket.bind(0, "127.0.0.1", () => {
  process.stdout.write(JSON.stringify({ port: socket.address().port }) + "\n");
  rearm();
});
