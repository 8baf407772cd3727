// Prints a ULog as Foxglove's reader reads it, as JSON: the information messages, and each
// subscription's format and every sample's fields (64-bit integers as decimal strings, arrays
// as arrays). Test-only: the round trip in tests/tools/test_cli.cpp compares it with
// the project's own reader, field for field.
//   node dump_ulog.js FILE.ulg
"use strict";
const { ULog } = require("@foxglove/ulog");
const { FileReader } = require("@foxglove/ulog/node");

function plain(value) {
  if (typeof value === "bigint") return value.toString();
  if (Array.isArray(value) || ArrayBuffer.isView(value)) return Array.from(value, plain);
  return value;
}

async function main(path) {
  const ulog = new ULog(new FileReader(path));
  await ulog.open();
  const topics = {};
  for (const [id, sub] of ulog.subscriptions) {
    topics[id] = { name: sub.name, multi_id: sub.multiId, fields: sub.fields.map((f) => f.name), samples: [] };
  }
  for await (const message of ulog.readMessages()) {
    if (message.value === undefined || topics[message.msgId] === undefined) continue;
    const sample = {};
    for (const [field, value] of Object.entries(message.value)) sample[field] = plain(value);
    topics[message.msgId].samples.push(sample);
  }
  const info = {};
  for (const [key, value] of ulog.header.information) info[key] = plain(value);
  process.stdout.write(JSON.stringify({ version: ulog.header.version, info, topics: Object.values(topics) }) + "\n");
}

main(process.argv[2]).catch((e) => {
  process.stderr.write(`dump.js: ${e.stack || e}\n`);
  process.exit(1);
});
