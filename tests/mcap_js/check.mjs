#!/usr/bin/env node
// The independent reader of Vireo's flight logs (issue 17, docs/log-format.md "Independent reader
// (@mcap/core)"): the MCAP project's own TypeScript library reads each file twice, indexed and
// streamed, and every JSON message is validated against its channel's JSON Schema with Ajv.
//
// usage: node tests/mcap_js/check.mjs FILE...
//   stdout, per good file: "FILE: N messages on K channels, A attachments, M metadata, ok"
//   stderr, per problem:   "FILE: what went wrong (channel, message index, log time)"
//   exit 0: all files good; 1: some file rejected; 2: cannot run (node_modules missing, usage).
//
// Test-only: installed by `./vireo setup` (npm ci --prefix tests/mcap_js); versions pinned in
// package.json and package-lock.json.

import { open } from "node:fs/promises";
import { createRequire } from "node:module";
import { existsSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));

if (!existsSync(join(here, "node_modules", "@mcap", "core"))) {
  process.stderr.write(
    `check.mjs: ${join(here, "node_modules")} is missing: run ./vireo setup ` +
      `(it runs npm ci --prefix tests/mcap_js)\n`,
  );
  process.exit(2);
}

const { McapIndexedReader, McapStreamReader } = await import("@mcap/core");
const { crc32Init, crc32Update, crc32Final } = await import("@foxglove/crc");
const require = createRequire(import.meta.url);
const zstd = require("@foxglove/wasm-zstd");
const Ajv2020 = require("ajv/dist/2020").default;
await zstd.isLoaded;

const decompressHandlers = {
  zstd: (buffer, size) => zstd.decompress(buffer, Number(size)),
};

const Op = {
  Header: 0x01,
  Footer: 0x02,
  Schema: 0x03,
  Channel: 0x04,
  Message: 0x05,
  Chunk: 0x06,
  MessageIndex: 0x07,
  ChunkIndex: 0x08,
  Attachment: 0x09,
  AttachmentIndex: 0x0a,
  Statistics: 0x0b,
  Metadata: 0x0c,
  MetadataIndex: 0x0d,
  SummaryOffset: 0x0e,
  DataEnd: 0x0f,
};
const opName = (op) =>
  Object.entries(Op).find(([, v]) => v === op)?.[0] ?? `opcode 0x${op.toString(16)}`;
const MAGIC_LENGTH = 8;
const MAX_PROBLEMS = 20; // per file: the first ones say what is wrong; the rest are counted

/** A problem found in a file: what, and where (record, channel, message, log time). */
class Rejected extends Error {}

/** The IReadable McapIndexedReader needs, over a file handle. */
class FileReadable {
  constructor(handle, size) {
    this.handle = handle;
    this.bytes = size;
  }
  async size() {
    return BigInt(this.bytes);
  }
  async read(offset, length) {
    const start = Number(offset);
    const n = Number(length);
    if (offset < 0n || length < 0n || start + n > this.bytes) {
      throw new Error(`read of ${length} bytes at offset ${offset} runs past the end of the file (${this.bytes} bytes)`);
    }
    const buffer = new Uint8Array(n);
    let done = 0;
    while (done < n) {
      const { bytesRead } = await this.handle.read(buffer, done, n - done, start + done);
      if (bytesRead === 0) throw new Error(`file ends at ${start + done} while reading offset ${offset}`);
      done += bytesRead;
    }
    return buffer;
  }
}

const view = (u8) => new DataView(u8.buffer, u8.byteOffset, u8.byteLength);
const crc32 = (...parts) => {
  let c = crc32Init();
  for (const p of parts) c = crc32Update(c, p);
  return crc32Final(c);
};

/** Every top-level record of the file by its framing only (opcode, length): where it lies. */
async function frame(readable, size) {
  const records = [];
  let offset = MAGIC_LENGTH;
  while (offset < size - MAGIC_LENGTH) {
    if (offset + 9 > size - MAGIC_LENGTH) {
      throw new Rejected(`offset ${offset}: ${size - MAGIC_LENGTH - offset} stray bytes before the trailing magic`);
    }
    const head = view(await readable.read(BigInt(offset), 9n));
    const op = head.getUint8(0);
    const length = head.getBigUint64(1, true);
    const total = 9n + length;
    if (BigInt(offset) + total > BigInt(size - MAGIC_LENGTH)) {
      throw new Rejected(`offset ${offset}: ${opName(op)} record of ${length} bytes runs past the end of the file`);
    }
    records.push({ op, offset, length: Number(total) });
    offset += Number(total);
  }
  return records;
}

/** A string or bytes field of a record's content, from `at`; returns [value, next offset]. */
function lengthPrefixed(dv, at, wide) {
  const n = wide ? Number(dv.getBigUint64(at, true)) : dv.getUint32(at, true);
  const width = wide ? 8 : 4;
  if (at + width + n > dv.byteLength) throw new Rejected(`field of ${n} bytes runs past its record`);
  return [new Uint8Array(dv.buffer, dv.byteOffset + at + width, n), at + width + n];
}
const utf8 = new TextDecoder("utf-8", { fatal: true });

/**
 * For every string in `data` whose schema says `contentEncoding: base64` (Ajv treats the keyword
 * as an annotation only): is it base64? Follows properties, items and prefixItems; $ref, allOf and
 * the like are not followed (the schemas Vireo writes do not use them for such fields).
 */
function base64Problems(schema, data, path, out) {
  if (!schema || typeof schema !== "object") return;
  if (schema.contentEncoding === "base64" && typeof data === "string") {
    if (data.length % 4 !== 0 || !/^[A-Za-z0-9+/]*={0,2}$/.test(data)) {
      out.push(`${path || "/"}: not base64 (contentEncoding base64)`);
    }
  }
  if (data && typeof data === "object" && !Array.isArray(data) && schema.properties) {
    for (const [k, s] of Object.entries(schema.properties)) {
      if (k in data) base64Problems(s, data[k], `${path}/${k}`, out);
    }
  }
  if (Array.isArray(data)) {
    data.forEach((item, i) => {
      const s = schema.prefixItems?.[i] ?? schema.items;
      base64Problems(s, item, `${path}/${i}`, out);
    });
  }
}

async function check(file) {
  const problems = [];
  const problem = (what) => {
    problems.push(what);
    if (problems.length >= MAX_PROBLEMS) throw new Rejected("too many problems; stopped");
  };
  const handle = await open(file, "r");
  try {
    const size = (await handle.stat()).size;
    const readable = new FileReadable(handle, size);

    // (a) The indexed read: footer, summary (its CRC), summary offsets, every chunk the chunk
    // indexes point at (its CRC), every message through the message indexes.
    let reader;
    try {
      reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
    } catch (e) {
      throw new Rejected(`indexed read: ${e.message}`);
    }
    const { footer, statistics, schemasById, channelsById } = reader;
    if (footer.summaryCrc === 0) problem("Footer: summary_crc is 0 (not written)");
    if (reader.dataSectionCrc === undefined) problem("DataEnd: data_section_crc is 0 (not written)");
    else {
      const data = await readable.read(0n, reader.dataEndOffset);
      const crc = crc32(data);
      if (crc !== reader.dataSectionCrc) {
        problem(`DataEnd: data_section_crc ${reader.dataSectionCrc} does not match the data section (${crc})`);
      }
    }

    // Each channel's schema, compiled once: a schema that does not compile is a problem.
    const ajv = new Ajv2020({ strict: false, strictSchema: true, allErrors: false, validateFormats: true });
    const validators = new Map(); // channel id -> { validate, schema } or null
    for (const channel of channelsById.values()) {
      const where = `channel ${channel.id} (${channel.topic})`;
      validators.set(channel.id, null);
      if (channel.messageEncoding !== "json") {
        problem(`${where}: message encoding "${channel.messageEncoding}" (only "json" is decoded)`);
        continue;
      }
      const schema = schemasById.get(channel.schemaId);
      if (!schema) {
        problem(`${where}: schema id ${channel.schemaId} is not in the summary`);
        continue;
      }
      if (schema.encoding !== "jsonschema") {
        problem(`${where}: schema "${schema.name}" has encoding "${schema.encoding}", not "jsonschema"`);
        continue;
      }
      let parsed;
      try {
        parsed = JSON.parse(utf8.decode(schema.data));
        validators.set(channel.id, { validate: ajv.compile(parsed), schema: parsed });
      } catch (e) {
        problem(`${where}: schema "${schema.name}" does not compile: ${e.message}`);
      }
    }

    const indexedCounts = new Map();
    const indexedKeys = [];
    let indexed = 0;
    let lastTime = -1n;
    try {
      for await (const m of reader.readMessages({ validateCrcs: true })) {
        const channel = channelsById.get(m.channelId);
        const where = `channel ${m.channelId} (${channel?.topic ?? "?"}) message ${indexed} (log time ${m.logTime})`;
        ++indexed;
        indexedCounts.set(m.channelId, (indexedCounts.get(m.channelId) ?? 0) + 1);
        indexedKeys.push(`${m.channelId}:${m.logTime}:${m.sequence}:${crc32(m.data)}`);
        if (m.logTime < lastTime) problem(`${where}: messages out of log-time order in the indexed read`);
        lastTime = m.logTime;
        if (!channel) {
          problem(`${where}: no Channel record in the summary`);
          continue;
        }
        const v = validators.get(m.channelId);
        if (!v) continue; // the channel's problem is already reported
        let value;
        try {
          value = JSON.parse(utf8.decode(m.data));
        } catch (e) {
          problem(`${where}: not JSON: ${e.message}`);
          continue;
        }
        if (!v.validate(value)) {
          const err = v.validate.errors[0];
          problem(`${where}: violates schema "${schemasById.get(channel.schemaId).name}": ` +
            `${err.instancePath || "/"} ${err.message} (schema ${err.schemaPath})`);
          continue;
        }
        const b64 = [];
        base64Problems(v.schema, value, "", b64);
        if (b64.length) problem(`${where}: ${b64[0]}`);
      }
    } catch (e) {
      if (e instanceof Rejected) throw e;
      throw new Rejected(`indexed read of the messages (after ${indexed}): ${e.message}`);
    }

    const attachments = [];
    try {
      for await (const a of reader.readAttachments({ validateCrcs: true })) attachments.push(a);
    } catch (e) {
      throw new Rejected(`indexed read of the attachments: ${e.message}`);
    }
    const metadata = [];
    try {
      for await (const m of reader.readMetadata()) metadata.push(m);
    } catch (e) {
      throw new Rejected(`indexed read of the metadata: ${e.message}`);
    }
    if (attachments.length !== reader.attachmentIndexes.length) {
      problem(`${reader.attachmentIndexes.length} attachment indexes but ${attachments.length} attachments read`);
    }
    reader.attachmentIndexes.forEach((index, i) => {
      const a = attachments[i];
      if (!a) return;
      if (a.name !== index.name || a.mediaType !== index.mediaType || a.logTime !== index.logTime ||
          a.createTime !== index.createTime || BigInt(a.data.byteLength) !== index.dataSize) {
        problem(`attachment ${i} ("${index.name}" at ${index.offset}): the record does not match its AttachmentIndex`);
      }
    });
    reader.metadataIndexes.forEach((index, i) => {
      if (metadata[i] && metadata[i].name !== index.name) {
        problem(`metadata ${i} at ${index.offset}: named "${metadata[i].name}", its index says "${index.name}"`);
      }
    });

    // The statistics against what was read.
    if (!statistics) problem("no Statistics record in the summary");
    else {
      const s = statistics;
      const expect = (what, got, want) => {
        if (BigInt(got) !== BigInt(want)) problem(`Statistics: ${what} ${want}, but the file holds ${got}`);
      };
      expect("message_count", indexed, s.messageCount);
      expect("schema_count", schemasById.size, s.schemaCount);
      expect("channel_count", channelsById.size, s.channelCount);
      expect("attachment_count", attachments.length, s.attachmentCount);
      expect("metadata_count", metadata.length, s.metadataCount);
      expect("chunk_count", reader.chunkIndexes.length, s.chunkCount);
      for (const id of new Set([...s.channelMessageCounts.keys(), ...indexedCounts.keys()])) {
        expect(`channel ${id} message count`, indexedCounts.get(id) ?? 0, s.channelMessageCounts.get(id) ?? 0n);
      }
    }

    // The indexes against the records they point at, by the file's own framing.
    const records = await frame(readable, size);
    const at = new Map(records.map((r) => [r.offset, r]));
    const dataEnd = records.find((r) => r.op === Op.DataEnd);
    if (!dataEnd) problem("no DataEnd record");
    else if (BigInt(dataEnd.offset) !== reader.dataEndOffset) {
      problem(`DataEnd at ${dataEnd.offset}, but the footer's summary_start puts it at ${reader.dataEndOffset}`);
    }
    const last = records[records.length - 1];
    if (!last || last.op !== Op.Footer) problem("the last record is not the Footer");
    for (const [i, ci] of reader.chunkIndexes.entries()) {
      const where = `ChunkIndex ${i} (chunk at ${ci.chunkStartOffset})`;
      const r = at.get(Number(ci.chunkStartOffset));
      if (!r || r.op !== Op.Chunk) {
        problem(`${where}: no Chunk record there`);
        continue;
      }
      if (BigInt(r.length) !== ci.chunkLength) problem(`${where}: chunk_length ${ci.chunkLength}, the record is ${r.length}`);
      const dv = view(await readable.read(BigInt(r.offset), BigInt(r.length)));
      const start = dv.getBigUint64(9, true);
      const end = dv.getBigUint64(17, true);
      const uncompressedSize = dv.getBigUint64(25, true);
      const crc = dv.getUint32(33, true);
      const [compression, next] = lengthPrefixed(dv, 37, false);
      const [compressed] = lengthPrefixed(dv, next, true);
      if (crc === 0) problem(`${where}: uncompressed_crc is 0 (not written)`);
      if (start !== ci.messageStartTime || end !== ci.messageEndTime) {
        problem(`${where}: message times ${ci.messageStartTime}..${ci.messageEndTime}, the chunk says ${start}..${end}`);
      }
      if (utf8.decode(compression) !== ci.compression || BigInt(compressed.byteLength) !== ci.compressedSize ||
          uncompressedSize !== ci.uncompressedSize) {
        problem(`${where}: compression, compressed_size or uncompressed_size differ from the chunk's`);
      }
      // The message indexes: the records right after the chunk, each where the index says.
      let offset = r.offset + r.length;
      let total = 0;
      const found = new Map();
      for (let mi; (mi = at.get(offset)) && mi.op === Op.MessageIndex; offset += mi.length) {
        total += mi.length;
        const head = view(await readable.read(BigInt(mi.offset + 9), 2n));
        found.set(head.getUint16(0, true), mi.offset);
      }
      if (BigInt(total) !== ci.messageIndexLength) {
        problem(`${where}: message_index_length ${ci.messageIndexLength}, the MessageIndex records after it hold ${total}`);
      }
      for (const [channelId, miOffset] of ci.messageIndexOffsets) {
        if (found.get(channelId) !== Number(miOffset)) {
          problem(`${where}: the MessageIndex of channel ${channelId} is not at ${miOffset}`);
        }
      }
    }
    for (const [i, ai] of reader.attachmentIndexes.entries()) {
      const r = at.get(Number(ai.offset));
      if (!r || r.op !== Op.Attachment || BigInt(r.length) !== ai.length) {
        problem(`AttachmentIndex ${i}: no Attachment record of ${ai.length} bytes at ${ai.offset}`);
        continue;
      }
      const dv = view(await readable.read(BigInt(r.offset + 9), BigInt(r.length - 9)));
      let p = 16;
      [, p] = lengthPrefixed(dv, p, false);
      [, p] = lengthPrefixed(dv, p, false);
      [, p] = lengthPrefixed(dv, p, true);
      if (dv.getUint32(p, true) === 0) problem(`attachment ${i} ("${ai.name}"): crc is 0 (not written)`);
    }
    for (const [i, mi] of reader.metadataIndexes.entries()) {
      const r = at.get(Number(mi.offset));
      if (!r || r.op !== Op.Metadata || BigInt(r.length) !== mi.length) {
        problem(`MetadataIndex ${i}: no Metadata record of ${mi.length} bytes at ${mi.offset}`);
      }
    }
    for (const so of reader.summaryOffsetsByOpcode.values()) {
      const where = `SummaryOffset for ${opName(so.groupOpcode)} (${so.groupStart}, ${so.groupLength} bytes)`;
      let offset = Number(so.groupStart);
      const end = offset + Number(so.groupLength);
      if (so.groupStart < footer.summaryStart || BigInt(end) > footer.summaryOffsetStart) {
        problem(`${where}: outside the summary section`);
        continue;
      }
      while (offset < end) {
        const r = at.get(offset);
        if (!r || r.op !== so.groupOpcode) {
          problem(`${where}: at ${offset} ${r ? opName(r.op) : "no record boundary"}`);
          break;
        }
        offset += r.length;
      }
      if (offset > end) problem(`${where}: its last record runs past the group`);
    }

    // (b) The streamed read from the first byte: the same messages, schemas, channels,
    // attachments and metadata; each chunk's time range against its messages; DataEnd and Footer.
    const stream = new McapStreamReader({ includeChunks: true, decompressHandlers, validateCrcs: true });
    const streamed = { messages: 0, attachments: 0, metadata: 0, dataEnd: false, footer: false };
    const streamedKeys = [];
    const streamSchemas = new Map();
    const streamChannels = new Map();
    let chunk = null; // the open chunk: its record and the times of its messages
    const closeChunk = () => {
      if (chunk && chunk.messages > 0 && (chunk.min !== chunk.record.messageStartTime || chunk.max !== chunk.record.messageEndTime)) {
        problem(`streamed: chunk ${chunk.n} says message times ${chunk.record.messageStartTime}..${chunk.record.messageEndTime}, its messages span ${chunk.min}..${chunk.max}`);
      }
      chunk = null;
    };
    let chunks = 0;
    const piece = 1 << 20;
    try {
      for (let offset = 0; offset < size; offset += piece) {
        stream.append(await readable.read(BigInt(offset), BigInt(Math.min(piece, size - offset))));
        for (let record; (record = stream.nextRecord()); ) {
          const inner = ["Schema", "Channel", "Message", "Unknown"].includes(record.type);
          if (!inner) closeChunk();
          switch (record.type) {
            case "Chunk":
              chunk = { record, n: chunks++, messages: 0, min: 0n, max: 0n };
              break;
            case "Message":
              ++streamed.messages;
              streamedKeys.push(`${record.channelId}:${record.logTime}:${record.sequence}:${crc32(record.data)}`);
              if (chunk) {
                if (chunk.messages === 0 || record.logTime < chunk.min) chunk.min = record.logTime;
                if (chunk.messages === 0 || record.logTime > chunk.max) chunk.max = record.logTime;
                ++chunk.messages;
              }
              break;
            case "Schema":
              streamSchemas.set(record.id, record);
              break;
            case "Channel":
              streamChannels.set(record.id, record);
              break;
            case "Attachment":
              ++streamed.attachments;
              break;
            case "Metadata":
              ++streamed.metadata;
              break;
            case "DataEnd":
              streamed.dataEnd = true;
              break;
            case "Footer":
              streamed.footer = true;
              break;
          }
        }
      }
    } catch (e) {
      if (e instanceof Rejected) throw e;
      throw new Rejected(`streamed read: ${e.message}`);
    }
    closeChunk();
    if (!stream.done()) problem("streamed read: the file ends before the Footer and its trailing magic");
    if (!streamed.dataEnd) problem("streamed read: no DataEnd record");
    if (!streamed.footer) problem("streamed read: no Footer record");
    if (chunks !== reader.chunkIndexes.length) {
      problem(`streamed read: ${chunks} chunks, but the summary indexes ${reader.chunkIndexes.length}`);
    }
    if (streamed.messages !== indexed) {
      problem(`streamed read: ${streamed.messages} messages, the indexed read ${indexed}`);
    } else {
      indexedKeys.sort();
      streamedKeys.sort();
      const i = indexedKeys.findIndex((k, j) => k !== streamedKeys[j]);
      if (i >= 0) problem(`streamed and indexed reads differ in a message (channel:time:sequence:crc ${streamedKeys[i]} vs ${indexedKeys[i]})`);
    }
    if (streamed.attachments !== attachments.length) {
      problem(`streamed read: ${streamed.attachments} attachments, the indexed read ${attachments.length}`);
    }
    if (streamed.metadata !== metadata.length) {
      problem(`streamed read: ${streamed.metadata} metadata records, the indexed read ${metadata.length}`);
    }
    for (const [id, s] of schemasById) {
      const t = streamSchemas.get(id);
      if (!t || t.name !== s.name || t.encoding !== s.encoding || Buffer.compare(t.data, s.data) !== 0) {
        problem(`schema ${id} ("${s.name}"): the summary's differs from the data section's`);
      }
    }
    for (const [id, c] of channelsById) {
      const t = streamChannels.get(id);
      if (!t || t.topic !== c.topic || t.schemaId !== c.schemaId || t.messageEncoding !== c.messageEncoding) {
        problem(`channel ${id} (${c.topic}): the summary's differs from the data section's`);
      }
    }
    if (streamSchemas.size !== schemasById.size || streamChannels.size !== channelsById.size) {
      problem(`the data section has ${streamSchemas.size} schemas and ${streamChannels.size} channels, the summary ${schemasById.size} and ${channelsById.size}`);
    }

    if (problems.length === 0) {
      return `${indexed} messages on ${channelsById.size} channels, ${attachments.length} attachments, ${metadata.length} metadata, ok`;
    }
    throw new Rejected(problems.join("\n"));
  } catch (e) {
    if (!(e instanceof Rejected)) throw e;
    const all = problems.length && e.message !== problems.join("\n") ? [...problems, e.message] : [e.message];
    throw new Rejected([...new Set(all.join("\n").split("\n"))].join("\n"));
  } finally {
    await handle.close();
  }
}

const files = process.argv.slice(2);
if (files.length === 0) {
  process.stderr.write("usage: node check.mjs FILE...\n");
  process.exit(2);
}
let failed = false;
for (const file of files) {
  try {
    process.stdout.write(`${file}: ${await check(file)}\n`);
  } catch (e) {
    failed = true;
    const lines = e instanceof Rejected ? e.message.split("\n") : [`${e.message ?? e}`];
    for (const line of lines) process.stderr.write(`${file}: ${line}\n`);
  }
}
process.exit(failed ? 1 : 0);
