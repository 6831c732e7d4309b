#include "vantage/view/mcap_writer.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <utility>

#include "vantage/io/output_error.hpp"

namespace vantage::view {

namespace {

// Record opcodes of the MCAP specification (docs/view.md, "The MCAP file").
enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};

constexpr std::array<std::uint32_t, 256> crc_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int bit = 0; bit < 8; ++bit) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}
constexpr auto kCrcTable = crc_table();

}  // namespace

std::uint32_t crc32(std::string_view bytes, std::uint32_t crc) {
  crc = ~crc;
  for (const char ch : bytes)
    crc = kCrcTable[(crc ^ static_cast<std::uint8_t>(ch)) & 0xFFU] ^ (crc >> 8);
  return ~crc;
}

void McapRecords::le(std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xFFU));
}

void McapRecords::string(std::string_view s) {
  u32(static_cast<std::uint32_t>(s.size()));
  out_.append(s);
}

std::size_t McapRecords::begin_record(std::uint8_t opcode) {
  u8(opcode);
  const std::size_t at = out_.size();
  u64(0);
  return at;
}

void McapRecords::end_record(std::size_t begin) {
  const std::uint64_t length = out_.size() - begin - 8;
  for (int i = 0; i < 8; ++i) out_[begin + i] = static_cast<char>((length >> (8 * i)) & 0xFFU);
}

std::size_t McapRecords::placeholder_u32() {
  const std::size_t at = out_.size();
  u32(0);
  return at;
}

void McapRecords::fill_u32(std::size_t at) {
  const auto length = static_cast<std::uint32_t>(out_.size() - at - 4);
  for (int i = 0; i < 4; ++i) out_[at + i] = static_cast<char>((length >> (8 * i)) & 0xFFU);
}

namespace {

void schema_record(McapRecords& r, std::uint16_t id, const McapSchema& s) {
  const auto rec = r.begin_record(kSchema);
  r.u16(id);
  r.string(s.name);
  r.string(s.encoding);
  r.string(s.data);
  r.end_record(rec);
}

void channel_record(McapRecords& r, std::uint16_t id, const McapChannel& c) {
  const auto rec = r.begin_record(kChannel);
  r.u16(id);
  r.u16(c.schema_id);
  r.string(c.topic);
  r.string(c.message_encoding);
  r.u32(0);  // metadata: an empty map
  r.end_record(rec);
}

}  // namespace

McapWriter::McapWriter(std::string path, std::string_view library) : path_(std::move(path)) {
  errno = 0;
  file_.open(path_, std::ios::binary | std::ios::trunc);
  if (!file_) throw OutputError(path_, OutputError::last_system_error("cannot open it"));
  McapRecords r;
  r.bytes(kMagic);
  const auto rec = r.begin_record(kHeader);
  r.string("");  // profile: none (JSON messages of no middleware's profile)
  r.string(library);
  r.end_record(rec);
  write(r.data(), "");
}

void McapWriter::write(const std::string& bytes, const std::string& where) {
  errno = 0;
  file_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  file_.flush();
  if (!file_)
    throw OutputError(path_, OutputError::last_system_error("the write failed") +
                                 (where.empty() ? "" : " (" + where + ")"));
  position_ += bytes.size();
  if (!finished_) data_crc_ = crc32(bytes, data_crc_);
}

std::uint16_t McapWriter::add_schema(const McapSchema& schema) {
  schemas_.push_back(schema);
  const auto id = static_cast<std::uint16_t>(schemas_.size());
  McapRecords r;
  schema_record(r, id, schema);
  write(r.data(), "");
  return id;
}

std::uint16_t McapWriter::add_channel(const McapChannel& channel) {
  channels_.push_back(channel);
  sequence_.push_back(0);
  channel_counts_.push_back(0);
  const auto id = static_cast<std::uint16_t>(channels_.size());
  McapRecords r;
  channel_record(r, id, channel);
  write(r.data(), "");
  return id;
}

void McapWriter::add_message(std::uint16_t channel, std::uint64_t log_time,
                             std::uint64_t publish_time, std::string_view data) {
  const std::size_t c = channel - 1U;
  if (chunk_.size() == 0) chunk_start_ = chunk_end_ = log_time;
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  chunk_messages_[channel].emplace_back(log_time, chunk_.size());
  const auto rec = chunk_.begin_record(kMessage);
  chunk_.u16(channel);
  chunk_.u32(sequence_[c]++);
  chunk_.u64(log_time);
  chunk_.u64(publish_time);
  chunk_.bytes(data);
  chunk_.end_record(rec);
  if (message_count_ == 0) first_time_ = last_time_ = log_time;
  first_time_ = std::min(first_time_, log_time);
  last_time_ = std::max(last_time_, log_time);
  ++message_count_;
  ++channel_counts_[c];
}

void McapWriter::flush_chunk(const std::string& where) {
  if (chunk_.size() == 0) return;
  McapRecords r;
  const auto rec = r.begin_record(kChunk);
  r.u64(chunk_start_);
  r.u64(chunk_end_);
  r.u64(chunk_.size());  // uncompressed size
  r.u32(crc32(chunk_.data()));
  r.string("");  // compression: none
  r.u64(chunk_.size());
  r.bytes(chunk_.data());
  r.end_record(rec);
  const std::uint64_t chunk_length = r.size();
  std::vector<std::pair<std::uint16_t, std::uint64_t>> index_offsets;
  for (const auto& [channel, entries] : chunk_messages_) {
    index_offsets.emplace_back(channel, position_ + r.size());
    const auto mrec = r.begin_record(kMessageIndex);
    r.u16(channel);
    r.u32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [time, offset] : entries) {
      r.u64(time);
      r.u64(offset);
    }
    r.end_record(mrec);
  }
  const std::uint64_t index_length = r.size() - chunk_length;
  const auto rec_index = chunk_indexes_.begin_record(kChunkIndex);
  chunk_indexes_.u64(chunk_start_);
  chunk_indexes_.u64(chunk_end_);
  chunk_indexes_.u64(position_);
  chunk_indexes_.u64(chunk_length);
  const auto map = chunk_indexes_.placeholder_u32();
  for (const auto& [channel, offset] : index_offsets) {
    chunk_indexes_.u16(channel);
    chunk_indexes_.u64(offset);
  }
  chunk_indexes_.fill_u32(map);
  chunk_indexes_.u64(index_length);
  chunk_indexes_.string("");          // compression
  chunk_indexes_.u64(chunk_.size());  // compressed size: the same, uncompressed
  chunk_indexes_.u64(chunk_.size());
  chunk_indexes_.end_record(rec_index);
  ++chunk_count_;
  write(r.data(), where);
  chunk_.clear();
  chunk_messages_.clear();
}

void McapWriter::finish() {
  flush_chunk("");
  McapRecords end;
  const auto end_rec = end.begin_record(kDataEnd);
  end.u32(data_crc_);
  end.end_record(end_rec);
  write(end.data(), "");
  finished_ = true;

  // The summary: each group's offset and length go into the summary offsets after it.
  const std::uint64_t summary_start = position_;
  McapRecords s;
  struct Group {
    std::uint8_t opcode;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](std::uint8_t opcode, std::size_t from) {
    if (s.size() > from) groups.push_back({opcode, summary_start + from, s.size() - from});
  };
  std::size_t from = s.size();
  for (std::size_t i = 0; i < schemas_.size(); ++i)
    schema_record(s, static_cast<std::uint16_t>(i + 1), schemas_[i]);
  group(kSchema, from);
  from = s.size();
  for (std::size_t i = 0; i < channels_.size(); ++i)
    channel_record(s, static_cast<std::uint16_t>(i + 1), channels_[i]);
  group(kChannel, from);
  from = s.size();
  {
    const auto rec = s.begin_record(kStatistics);
    s.u64(message_count_);
    s.u16(static_cast<std::uint16_t>(schemas_.size()));
    s.u32(static_cast<std::uint32_t>(channels_.size()));
    s.u32(0);  // attachments
    s.u32(0);  // metadata
    s.u32(chunk_count_);
    s.u64(first_time_);
    s.u64(last_time_);
    const auto map = s.placeholder_u32();
    for (std::size_t i = 0; i < channel_counts_.size(); ++i) {
      s.u16(static_cast<std::uint16_t>(i + 1));
      s.u64(channel_counts_[i]);
    }
    s.fill_u32(map);
    s.end_record(rec);
  }
  group(kStatistics, from);
  from = s.size();
  s.bytes(chunk_indexes_.data());
  group(kChunkIndex, from);
  const std::uint64_t summary_offset_start = summary_start + s.size();
  for (const Group& g : groups) {
    const auto rec = s.begin_record(kSummaryOffset);
    s.u8(g.opcode);
    s.u64(g.start);
    s.u64(g.length);
    s.end_record(rec);
  }
  // The footer's CRC covers the summary, the summary offsets and the footer up to the CRC.
  const auto rec = s.begin_record(kFooter);
  s.u64(summary_start);
  s.u64(summary_offset_start);
  s.u32(0);
  s.end_record(rec);
  std::string bytes = s.data();
  const std::uint32_t crc = crc32(std::string_view(bytes).substr(0, bytes.size() - 4));
  for (int i = 0; i < 4; ++i)
    bytes[bytes.size() - 4 + i] = static_cast<char>((crc >> (8 * i)) & 0xFFU);
  bytes.append(kMagic);
  write(bytes, "");
  errno = 0;
  file_.close();
  if (!file_) throw OutputError(path_, OutputError::last_system_error("closing it failed"));
}

}  // namespace vantage::view
