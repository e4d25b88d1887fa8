// Reads an MCAP recording with the libraries Foxglove's app is built on: @mcap/core's indexed
// reader (summary, chunk indexes, CRCs) and Foxglove's OMG IDL parser and CDR reader, which decode
// every message with its channel's omgidl schema (channels without one are counted only). Prints
// one line per channel and exits 1, with the reason, at the first record or message it cannot
// read.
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
try {
  await check(path);
} catch (error) {
  console.error(`${path}: ${error.message}`);
  process.exit(1);
}

async function check(path) {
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
    counts.set(id, 0);
    const schema = reader.schemasById.get(channel.schemaId);
    // A channel without a schema is valid MCAP (Foxglove shows it undecoded): counted, not decoded.
    if (!schema) continue;
    if (schema.encoding !== "omgidl" || channel.messageEncoding !== "cdr") {
      throw new Error(`channel ${channel.topic}: ${channel.messageEncoding} with a ${schema.encoding} schema, not cdr with omgidl`);
    }
    decoders.set(id, new MessageReader(schema.name, parseIDL(new TextDecoder().decode(schema.data))));
  }
  const first = new Map();
  for await (const message of reader.readMessages()) {
    counts.set(message.channelId, counts.get(message.channelId) + 1);
    const decoder = decoders.get(message.channelId);
    if (!decoder) continue;
    const value = decoder.readMessage(message.data);
    if (!first.has(message.channelId)) first.set(message.channelId, value);
  }
  let total = 0;
  for (const [id, channel] of reader.channelsById) {
    const schema = reader.schemasById.get(channel.schemaId);
    const shown = !schema ? "no schema: not decoded"
        : first.has(id) ? "first " + JSON.stringify(first.get(id), (key, v) => (typeof v === "bigint" ? v.toString() : v)).slice(0, 100)
        : "no messages";
    console.log(`${channel.topic} [${schema ? schema.name : "-"}]: ${counts.get(id)} messages, ${shown}`);
    total += counts.get(id);
  }
  if (BigInt(total) !== reader.statistics.messageCount) {
    throw new Error(`read ${total} messages but the Statistics record says ${reader.statistics.messageCount}`);
  }
  console.log(`${path}: ${reader.chunkIndexes.length} chunks, ${total} messages, all with a schema decoded`);
}
