//! A lean MCAP writer for the recorder's one use: schemas, channels and metadata in the data
//! section, then chunks of messages, each compressed in one piece, with message indexes, and a
//! summary (schemas, channels, statistics, chunk and metadata indexes, summary offsets).
//!
//! Why not the `mcap` crate's writer: it compresses as it goes, one small zstd stream write per
//! record field (about seven per message), and on this project's ~9 small messages per control
//! step that stream overhead, not the compression itself, was most of the cost of recording.
//! Here a chunk is built in memory, messages are encoded straight into it, and it is compressed
//! in one call when it closes. The format is the MCAP specification's (<https://mcap.dev/spec>);
//! the files are read back by the `mcap` crate (crates/record/src/read.rs and the tests) and by
//! the official Python reader with CRCs validated (tests/python/test_mcap.py).

use std::collections::BTreeMap;
use std::io::{self, Write};

/// The file's magic, at both ends.
const MAGIC: &[u8; 8] = b"\x89MCAP0\r\n";

mod op {
    pub const HEADER: u8 = 0x01;
    pub const FOOTER: u8 = 0x02;
    pub const SCHEMA: u8 = 0x03;
    pub const CHANNEL: u8 = 0x04;
    pub const MESSAGE: u8 = 0x05;
    pub const CHUNK: u8 = 0x06;
    pub const MESSAGE_INDEX: u8 = 0x07;
    pub const CHUNK_INDEX: u8 = 0x08;
    pub const STATISTICS: u8 = 0x0B;
    pub const METADATA: u8 = 0x0C;
    pub const METADATA_INDEX: u8 = 0x0D;
    pub const SUMMARY_OFFSET: u8 = 0x0E;
    pub const DATA_END: u8 = 0x0F;
}

/// Bytes of a message record before its data: opcode, length, channel, sequence, two times.
const MESSAGE_HEADER_LEN: usize = 1 + 8 + 2 + 4 + 8 + 8;

fn u16le(b: &mut Vec<u8>, v: u16) {
    b.extend_from_slice(&v.to_le_bytes());
}
fn u32le(b: &mut Vec<u8>, v: u32) {
    b.extend_from_slice(&v.to_le_bytes());
}
fn u64le(b: &mut Vec<u8>, v: u64) {
    b.extend_from_slice(&v.to_le_bytes());
}
fn string(b: &mut Vec<u8>, s: &str) {
    u32le(b, s.len() as u32);
    b.extend_from_slice(s.as_bytes());
}
/// A record: opcode, length, then what `body` writes.
fn record(b: &mut Vec<u8>, opcode: u8, body: impl FnOnce(&mut Vec<u8>)) {
    b.push(opcode);
    let at = b.len();
    u64le(b, 0);
    body(b);
    let len = (b.len() - at - 8) as u64;
    b[at..at + 8].copy_from_slice(&len.to_le_bytes());
}
/// A `Map<string, string>` or an array: a u32 byte length, then what `body` writes.
fn prefixed(b: &mut Vec<u8>, body: impl FnOnce(&mut Vec<u8>)) {
    let at = b.len();
    u32le(b, 0);
    body(b);
    let len = (b.len() - at - 4) as u32;
    b[at..at + 4].copy_from_slice(&len.to_le_bytes());
}

struct Schema {
    id: u16,
    name: String,
    encoding: String,
    data: Vec<u8>,
}

struct Channel {
    id: u16,
    schema_id: u16,
    topic: String,
    encoding: String,
}

struct ChunkIndex {
    start: u64,
    end: u64,
    offset: u64,
    length: u64,
    message_index_offsets: Vec<(u16, u64)>,
    message_index_length: u64,
    compression: &'static str,
    compressed_size: u64,
    uncompressed_size: u64,
}

struct MetadataIndex {
    offset: u64,
    length: u64,
    name: String,
}

/// What [`McapWriter::finish`] reports.
pub(crate) struct Finished {
    pub chunks: usize,
}

/// Writes one MCAP file into `out`. Nothing reaches `out` between chunk closes: the records
/// of the data section wait in `pending` and go out in one write when a chunk closes
/// ([`Self::flush`]) or the file ends.
pub(crate) struct McapWriter<W: Write> {
    out: W,
    /// Bytes already written to `out`.
    written: u64,
    /// CRC of every byte written to `out` (the data section's, up to its end).
    crc: crc32fast::Hasher,
    /// Data-section bytes not yet written to `out`.
    pending: Vec<u8>,
    /// The open chunk's records, uncompressed.
    chunk: Vec<u8>,
    /// The open chunk's message time bounds.
    chunk_bounds: Option<(u64, u64)>,
    /// The open chunk's message index entries per channel id (log time, offset in `chunk`).
    indexes: Vec<Vec<(u64, u64)>>,
    /// Where the open message starts in `chunk`.
    message_at: usize,
    chunk_size: usize,
    zstd: Option<zstd::bulk::Compressor<'static>>,
    compressed: Vec<u8>,
    schemas: Vec<Schema>,
    channels: Vec<Channel>,
    chunk_indexes: Vec<ChunkIndex>,
    metadata_indexes: Vec<MetadataIndex>,
    /// Messages per channel id.
    counts: Vec<u64>,
    bounds: Option<(u64, u64)>,
}

impl<W: Write> McapWriter<W> {
    /// Starts a file: magic and header. Chunks close once their records pass `chunk_size`
    /// bytes; they are compressed with zstd at `zstd_level` (`None`: not compressed).
    pub fn new(
        out: W,
        library: &str,
        chunk_size: u64,
        zstd_level: Option<i32>,
    ) -> io::Result<Self> {
        let zstd = zstd_level.map(zstd::bulk::Compressor::new).transpose()?;
        let mut w = Self {
            out,
            written: 0,
            crc: crc32fast::Hasher::new(),
            pending: Vec::with_capacity(64 * 1024),
            chunk: Vec::with_capacity(chunk_size.min(1 << 24) as usize + 4096),
            chunk_bounds: None,
            indexes: Vec::new(),
            message_at: 0,
            chunk_size: chunk_size.min(u64::from(u32::MAX)) as usize,
            zstd,
            compressed: Vec::new(),
            schemas: Vec::new(),
            channels: Vec::new(),
            chunk_indexes: Vec::new(),
            metadata_indexes: Vec::new(),
            counts: Vec::new(),
            bounds: None,
        };
        w.pending.extend_from_slice(MAGIC);
        record(&mut w.pending, op::HEADER, |b| {
            string(b, "");
            string(b, library);
        });
        Ok(w)
    }

    /// The file offset of the next data-section byte.
    fn position(&self) -> u64 {
        self.written + self.pending.len() as u64
    }

    /// Adds a schema (in the data section, before any message) and returns its id.
    pub fn add_schema(&mut self, name: &str, encoding: &str, data: &[u8]) -> u16 {
        let id = self.schemas.len() as u16 + 1;
        let schema = Schema {
            id,
            name: name.into(),
            encoding: encoding.into(),
            data: data.into(),
        };
        write_schema(&mut self.pending, &schema);
        self.schemas.push(schema);
        id
    }

    /// Adds a channel (in the data section) and returns its id.
    pub fn add_channel(&mut self, schema_id: u16, topic: &str, encoding: &str) -> u16 {
        let id = self.channels.len() as u16 + 1;
        let channel = Channel {
            id,
            schema_id,
            topic: topic.into(),
            encoding: encoding.into(),
        };
        write_channel(&mut self.pending, &channel);
        self.channels.push(channel);
        if self.indexes.len() <= usize::from(id) {
            self.indexes.resize_with(usize::from(id) + 1, Vec::new);
            self.counts.resize(usize::from(id) + 1, 0);
        }
        id
    }

    /// Writes a metadata record (in the data section, outside chunks).
    pub fn write_metadata(&mut self, name: &str, metadata: &BTreeMap<String, String>) {
        let offset = self.position();
        record(&mut self.pending, op::METADATA, |b| {
            string(b, name);
            prefixed(b, |b| {
                for (k, v) in metadata {
                    string(b, k);
                    string(b, v);
                }
            });
        });
        self.metadata_indexes.push(MetadataIndex {
            offset,
            length: self.position() - offset,
            name: name.into(),
        });
    }

    /// Opens a message on `channel` at `log_time` (also its publish time) and returns the
    /// buffer its data is to be appended to; [`Self::end_message`] closes it.
    pub fn begin_message(&mut self, channel: u16, sequence: u32, log_time: u64) -> &mut Vec<u8> {
        let at = self.chunk.len();
        self.message_at = at;
        self.indexes[usize::from(channel)].push((log_time, at as u64));
        self.counts[usize::from(channel)] += 1;
        self.chunk_bounds = Some(match self.chunk_bounds {
            None => (log_time, log_time),
            Some((a, b)) => (a.min(log_time), b.max(log_time)),
        });
        let c = &mut self.chunk;
        c.push(op::MESSAGE);
        u64le(c, 0);
        u16le(c, channel);
        u32le(c, sequence);
        u64le(c, log_time);
        u64le(c, log_time);
        c
    }

    /// Closes the message [`Self::begin_message`] opened, and the chunk when it is full.
    pub fn end_message(&mut self) -> io::Result<()> {
        let at = self.message_at;
        let len = (self.chunk.len() - at - 9) as u64;
        self.chunk[at + 1..at + 9].copy_from_slice(&len.to_le_bytes());
        debug_assert!(self.chunk.len() >= at + MESSAGE_HEADER_LEN);
        if self.chunk.len() >= self.chunk_size {
            self.close_chunk();
            self.write_pending()?;
        }
        Ok(())
    }

    /// Closes the open chunk, if any: compressed, then its message indexes, into `pending`.
    fn close_chunk(&mut self) {
        let Some((start, end)) = self.chunk_bounds.take() else {
            return;
        };
        self.bounds = Some(match self.bounds {
            None => (start, end),
            Some((a, b)) => (a.min(start), b.max(end)),
        });
        let uncompressed_crc = crc32fast::hash(&self.chunk);
        let (compression, data): (&'static str, &[u8]) = match &mut self.zstd {
            Some(z) => {
                self.compressed.clear();
                self.compressed
                    .reserve(zstd::zstd_safe::compress_bound(self.chunk.len()));
                match z.compress_to_buffer(&self.chunk, &mut self.compressed) {
                    Ok(_) => ("zstd", &self.compressed),
                    // Cannot happen with a compress_bound buffer; stay readable regardless.
                    Err(_) => ("", &self.chunk),
                }
            }
            None => ("", &self.chunk),
        };
        let offset = self.position();
        let p = &mut self.pending;
        record(p, op::CHUNK, |b| {
            u64le(b, start);
            u64le(b, end);
            u64le(b, self.chunk.len() as u64);
            u32le(b, uncompressed_crc);
            string(b, compression);
            u64le(b, data.len() as u64);
            b.extend_from_slice(data);
        });
        let compressed_size = data.len() as u64;
        let length = self.written + p.len() as u64 - offset;
        let index_start = self.written + p.len() as u64;
        let mut message_index_offsets = Vec::new();
        for (id, entries) in self.indexes.iter_mut().enumerate() {
            if entries.is_empty() {
                continue;
            }
            message_index_offsets.push((id as u16, self.written + p.len() as u64));
            record(p, op::MESSAGE_INDEX, |b| {
                u16le(b, id as u16);
                u32le(b, (entries.len() * 16) as u32);
                for &(time, at) in entries.iter() {
                    u64le(b, time);
                    u64le(b, at);
                }
            });
            entries.clear();
        }
        self.chunk_indexes.push(ChunkIndex {
            start,
            end,
            offset,
            length,
            message_index_offsets,
            message_index_length: self.written + p.len() as u64 - index_start,
            compression,
            compressed_size,
            uncompressed_size: self.chunk.len() as u64,
        });
        self.chunk.clear();
    }

    fn write_pending(&mut self) -> io::Result<()> {
        if self.pending.is_empty() {
            return Ok(());
        }
        self.crc.update(&self.pending);
        self.out.write_all(&self.pending)?;
        self.written += self.pending.len() as u64;
        self.pending.clear();
        Ok(())
    }

    /// Closes the open chunk and writes everything to `out`, flushed: a reader of the file
    /// as it is now sees every message written so far.
    pub fn flush(&mut self) -> io::Result<()> {
        self.close_chunk();
        self.write_pending()?;
        self.out.flush()
    }

    /// Closes the data section and writes the summary and the footer.
    pub fn finish(mut self) -> io::Result<(W, Finished)> {
        self.close_chunk();
        self.write_pending()?;
        let data_section_crc = self.crc.clone().finalize();
        record(&mut self.pending, op::DATA_END, |b| {
            u32le(b, data_section_crc)
        });
        self.write_pending()?;
        let summary_start = self.written;
        let mut s = Vec::with_capacity(4096 + 80 * self.chunk_indexes.len());
        let mut offsets: Vec<(u8, u64, u64)> = Vec::new();
        let mut group = |s: &mut Vec<u8>, opcode: u8, body: &dyn Fn(&mut Vec<u8>)| {
            let at = s.len();
            body(s);
            if s.len() > at {
                offsets.push((opcode, summary_start + at as u64, (s.len() - at) as u64));
            }
        };
        group(&mut s, op::SCHEMA, &|s| {
            self.schemas.iter().for_each(|x| write_schema(s, x))
        });
        group(&mut s, op::CHANNEL, &|s| {
            self.channels.iter().for_each(|x| write_channel(s, x))
        });
        group(&mut s, op::STATISTICS, &|s| {
            let (start, end) = self.bounds.unwrap_or((0, 0));
            record(s, op::STATISTICS, |b| {
                u64le(b, self.counts.iter().sum());
                u16le(b, self.schemas.len() as u16);
                u32le(b, self.channels.len() as u32);
                u32le(b, 0); // attachments
                u32le(b, self.metadata_indexes.len() as u32);
                u32le(b, self.chunk_indexes.len() as u32);
                u64le(b, start);
                u64le(b, end);
                prefixed(b, |b| {
                    for (id, &n) in self.counts.iter().enumerate() {
                        if n > 0 {
                            u16le(b, id as u16);
                            u64le(b, n);
                        }
                    }
                });
            });
        });
        group(&mut s, op::CHUNK_INDEX, &|s| {
            for c in &self.chunk_indexes {
                record(s, op::CHUNK_INDEX, |b| {
                    u64le(b, c.start);
                    u64le(b, c.end);
                    u64le(b, c.offset);
                    u64le(b, c.length);
                    prefixed(b, |b| {
                        for &(id, at) in &c.message_index_offsets {
                            u16le(b, id);
                            u64le(b, at);
                        }
                    });
                    u64le(b, c.message_index_length);
                    string(b, c.compression);
                    u64le(b, c.compressed_size);
                    u64le(b, c.uncompressed_size);
                });
            }
        });
        group(&mut s, op::METADATA_INDEX, &|s| {
            for m in &self.metadata_indexes {
                record(s, op::METADATA_INDEX, |b| {
                    u64le(b, m.offset);
                    u64le(b, m.length);
                    string(b, &m.name);
                });
            }
        });
        let summary_offset_start = summary_start + s.len() as u64;
        for (opcode, start, length) in offsets {
            record(&mut s, op::SUMMARY_OFFSET, |b| {
                b.push(opcode);
                u64le(b, start);
                u64le(b, length);
            });
        }
        // The footer's CRC covers the summary and the footer up to the CRC itself.
        s.push(op::FOOTER);
        u64le(&mut s, 8 + 8 + 4);
        u64le(&mut s, summary_start);
        u64le(&mut s, summary_offset_start);
        let summary_crc = crc32fast::hash(&s);
        u32le(&mut s, summary_crc);
        s.extend_from_slice(MAGIC);
        self.out.write_all(&s)?;
        self.out.flush()?;
        Ok((
            self.out,
            Finished {
                chunks: self.chunk_indexes.len(),
            },
        ))
    }
}

fn write_schema(b: &mut Vec<u8>, s: &Schema) {
    record(b, op::SCHEMA, |b| {
        u16le(b, s.id);
        string(b, &s.name);
        string(b, &s.encoding);
        u32le(b, s.data.len() as u32);
        b.extend_from_slice(&s.data);
    });
}

fn write_channel(b: &mut Vec<u8>, c: &Channel) {
    record(b, op::CHANNEL, |b| {
        u16le(b, c.id);
        u16le(b, c.schema_id);
        string(b, &c.topic);
        string(b, &c.encoding);
        u32le(b, 0); // no channel metadata
    });
}
