#pragma once
// An MCAP writer (docs/view.md, "The MCAP file"), written from the MCAP format
// specification: magic, header, schemas and channels, one uncompressed chunk per flush (with
// its CRC32) followed by its message indexes, then data end (with the data section's CRC),
// a summary (schemas, channels, statistics, chunk indexes), summary offsets and the footer
// with the summary's CRC. JSON messages, JSON Schema schemas; no compression.
//
// The file is written as it goes: every flush_chunk() ends in the file (flushed), so a run
// that dies leaves its complete chunks, which a streaming reader recovers; finish() writes
// the summary the viewers seek with. A failed write throws OutputError naming the file.

#include <cstdint>
#include <fstream>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace vantage::view {

/// CRC-32 (IEEE 802.3, reflected, as zlib) of `bytes`, continued from `crc` (0 to start).
[[nodiscard]] std::uint32_t crc32(std::string_view bytes, std::uint32_t crc = 0);

/// The bytes of MCAP records, little endian, as the specification lays them out.
class McapRecords {
 public:
  void u8(std::uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void string(std::string_view s);  ///< uint32 length prefix, then the bytes
  void bytes(std::string_view s) { out_.append(s); }
  /// Starts a record (opcode and a placeholder length); end_record() fills the length in.
  std::size_t begin_record(std::uint8_t opcode);
  void end_record(std::size_t begin);
  /// Fills in a uint32 byte length at `at` (from a placeholder) with what followed it.
  std::size_t placeholder_u32();
  void fill_u32(std::size_t at);

  [[nodiscard]] const std::string& data() const { return out_; }
  [[nodiscard]] std::size_t size() const { return out_.size(); }
  void clear() { out_.clear(); }

 private:
  void le(std::uint64_t v, int n);
  std::string out_;
};

struct McapSchema {
  std::string name;      ///< e.g. "foxglove.SceneUpdate"
  std::string encoding;  ///< "jsonschema"
  std::string data;      ///< the schema's text
};

struct McapChannel {
  std::string topic;
  std::uint16_t schema_id = 0;
  std::string message_encoding;  ///< "json"
};

class McapWriter {
 public:
  /// Opens (truncates) `path` and writes the magic and the header; throws OutputError.
  McapWriter(std::string path, std::string_view library);
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Ids from 1; schemas and channels are written at once, in the data section.
  std::uint16_t add_schema(const McapSchema& schema);
  std::uint16_t add_channel(const McapChannel& channel);

  /// Buffers a message into the current chunk (sequence numbers per channel from 0).
  void add_message(std::uint16_t channel, std::uint64_t log_time, std::uint64_t publish_time,
                   std::string_view data);
  /// Writes the current chunk and its message indexes, and flushes the file; nothing if the
  /// chunk is empty. `where` is added to the message of a failed write (e.g. "at line k=3").
  void flush_chunk(const std::string& where = "");
  /// Flushes the last chunk and writes data end, summary, summary offsets, footer and magic.
  void finish();

  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] std::uint64_t bytes_written() const { return position_; }

 private:
  void write(const std::string& bytes, const std::string& where);

  std::string path_;
  std::ofstream file_;
  std::uint64_t position_ = 0;
  std::uint32_t data_crc_ = 0;
  std::vector<McapSchema> schemas_;
  std::vector<McapChannel> channels_;
  std::vector<std::uint32_t> sequence_;        ///< next sequence number per channel
  std::vector<std::uint64_t> channel_counts_;  ///< messages per channel
  // The summary's chunk index records, encoded as each chunk is written: one chunk per record
  // line, so this grows with the run; encoded it takes about 70 bytes plus 10 per channel
  // of the chunk (a record per chunk held in a map took about 0.7 KiB).
  McapRecords chunk_indexes_;
  std::uint32_t chunk_count_ = 0;
  // The chunk being filled: its records and, per channel, (log time, offset in the records).
  McapRecords chunk_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_messages_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::uint64_t message_count_ = 0, first_time_ = 0, last_time_ = 0;
  bool finished_ = false;
};

}  // namespace vantage::view
