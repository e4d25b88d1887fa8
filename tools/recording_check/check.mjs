// Reads an MCAP recording with the libraries Foxglove's app is built on: @mcap/core's indexed
// reader (summary, chunk indexes, CRCs) and Foxglove's OMG IDL parser and CDR reader, which decode
// every message with its channel's omgidl schema. Prints one line per channel and exits 1 at the
// first record or message it cannot read.
//   node check.mjs FILE.mcap
import { McapIndexedReader } from "@mcap/core";
import omgidlParser from "@foxglove/omgidl-parser";
import omgidlSerialization from "@foxglove/omgidl-serialization";
import { open } from "node:fs/promises";

const { parseIDL } = omgidlParser;
const { MessageReader } = omgidlSerialization;

const path = process.argv[2];
if (!path) {
  console.error("usage: node check.mjs FILE.mcap");
  process.exit(3);
}
const handle = await open(path, "r");
const readable = {
  size: async () => BigInt((await handle.stat()).size),
  read: async (offset, length) => {
    const bytes = new Uint8Array(Number(length));
    await handle.read(bytes, 0, Number(length), Number(offset));
    return bytes;
  },
};
const reader = await McapIndexedReader.Initialize({ readable });
const decoders = new Map();
const counts = new Map();
for (const [id, channel] of reader.channelsById) {
  const schema = reader.schemasById.get(channel.schemaId);
  if (!schema || schema.encoding !== "omgidl" || channel.messageEncoding !== "cdr") {
    console.error(`channel ${channel.topic}: not cdr with an omgidl schema`);
    process.exit(1);
  }
  decoders.set(id, new MessageReader(schema.name, parseIDL(new TextDecoder().decode(schema.data))));
  counts.set(id, 0);
}
let first = new Map();
for await (const message of reader.readMessages()) {
  const value = decoders.get(message.channelId).readMessage(message.data);
  counts.set(message.channelId, counts.get(message.channelId) + 1);
  if (!first.has(message.channelId)) first.set(message.channelId, value);
}
let total = 0;
for (const [id, channel] of reader.channelsById) {
  const text = JSON.stringify(first.get(id), (key, v) => (typeof v === "bigint" ? v.toString() : v));
  console.log(`${channel.topic} [${reader.schemasById.get(channel.schemaId).name}]: ` +
              `${counts.get(id)} messages, first ${text?.slice(0, 100)}`);
  total += counts.get(id);
}
if (BigInt(total) !== reader.statistics.messageCount) {
  console.error(`read ${total} messages but the Statistics record says ${reader.statistics.messageCount}`);
  process.exit(1);
}
console.log(`${path}: ${reader.chunkIndexes.length} chunks, ${total} messages, all decoded`);
