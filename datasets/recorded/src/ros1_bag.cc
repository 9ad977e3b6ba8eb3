// ROS1 bag reader on Debian's rosbag_storage (see ros1_bag.h). Every exception of the bag library is
// caught here and becomes an InputError naming the file.
#include "leash/recorded/ros1_bag.h"

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/PointField.h>

#include <bzlib.h>
#include <roslz4/lz4s.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "leash/core/error.h"
#include "quote.h"

namespace leash::recorded {

bool ros1BagSupported() { return true; }

struct Ros1Bag::Impl {
  std::string path;
  rosbag::Bag bag;
};

namespace {

std::string cannotRead(const std::string& path, const std::string& reason) {
  return path + ": cannot read ROS1 bag: " + reason;
}

// ---- structural check -------------------------------------------------------------------------------
// rosbag_storage trusts the file's offsets and lengths: a corrupt index entry or chunk makes it read
// outside its buffers (segfault) or loop. Before the library sees a file, walk every record of the bag
// (format 2.0: "#ROSBAG V2.0\n", then records of [u32 header_len][header][u32 data_len][data], header
// = fields [u32 len]["name=value"]) and check that every length stays inside its container, every
// index entry points at a message record of the chunk before it, every chunk info at a chunk, and
// every connection id used is declared. Compressed (bz2, lz4) chunks are decompressed with the same
// libraries rosbag uses, to exactly their `size` field, and walked like uncompressed ones.

struct BagFormatError {
  std::string reason;
};

using Fields = std::map<std::string, std::string>;

/// Largest decompressed chunk accepted [bytes]. rosbag writes chunks of about 768 KB (a chunk holds
/// whole messages, so one larger message makes a larger chunk); the cap bounds the memory a small
/// corrupt file can claim.
constexpr std::uint64_t kMaxChunkBytes = std::uint64_t{256} << 20;

/// Random access to the bytes records are read from: the file, or one decompressed chunk.
class Bytes {
 public:
  virtual ~Bytes() = default;
  virtual std::uint64_t size() const = 0;
  /// Copies n bytes at pos; throws BagFormatError if they are not all there.
  virtual void read(std::uint64_t pos, void* out, std::uint64_t n) = 0;
  /// "file" or "chunk": what a length runs past the end of.
  virtual const char* name() const = 0;
  std::uint32_t u32(std::uint64_t pos) {
    std::uint8_t b[4];
    read(pos, b, 4);
    return static_cast<std::uint32_t>(b[0]) | static_cast<std::uint32_t>(b[1]) << 8 |
           static_cast<std::uint32_t>(b[2]) << 16 | static_cast<std::uint32_t>(b[3]) << 24;
  }

 protected:
  void checkRange(std::uint64_t pos, std::uint64_t n) const {
    if (pos > size() || n > size() - pos)
      throw BagFormatError{"truncated: wanted " + std::to_string(n) + " bytes at byte " + std::to_string(pos) +
                           " of a " + std::to_string(size()) + "-byte " + name()};
  }
};

class FileBytes : public Bytes {
 public:
  explicit FileBytes(const std::string& path) : in_(path, std::ios::binary) {
    if (!in_) throw BagFormatError{"cannot open file"};
    in_.seekg(0, std::ios::end);
    size_ = static_cast<std::uint64_t>(in_.tellg());
  }
  std::uint64_t size() const override { return size_; }
  const char* name() const override { return "file"; }
  void read(std::uint64_t pos, void* out, std::uint64_t n) override {
    checkRange(pos, n);
    in_.seekg(static_cast<std::streamoff>(pos));
    in_.read(static_cast<char*>(out), static_cast<std::streamsize>(n));
    if (!in_) throw BagFormatError{"read error at byte " + std::to_string(pos)};
  }

 private:
  std::ifstream in_;
  std::uint64_t size_ = 0;
};

class MemoryBytes : public Bytes {
 public:
  MemoryBytes(std::unique_ptr<char[]> data, std::uint64_t size) : data_(std::move(data)), size_(size) {}
  std::uint64_t size() const override { return size_; }
  const char* name() const override { return "chunk"; }
  void read(std::uint64_t pos, void* out, std::uint64_t n) override {
    checkRange(pos, n);
    if (n > 0) std::memcpy(out, data_.get() + pos, n);
  }

 private:
  std::unique_ptr<char[]> data_;
  std::uint64_t size_;
};

std::uint64_t leU(const std::string& v, std::size_t bytes, const char* name, std::uint64_t at) {
  if (v.size() != bytes)
    throw BagFormatError{"record at byte " + std::to_string(at) + ": field '" + name + "' has " +
                         std::to_string(v.size()) + " bytes, expected " + std::to_string(bytes)};
  std::uint64_t x = 0;
  for (std::size_t i = 0; i < bytes; ++i) x |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(v[i])) << (8 * i);
  return x;
}

Fields parseFields(const std::string& h, std::uint64_t at) {
  Fields f;
  std::size_t i = 0;
  while (i < h.size()) {
    if (h.size() - i < 4) throw BagFormatError{"record at byte " + std::to_string(at) + ": truncated header field"};
    std::uint32_t len = 0;
    for (int k = 0; k < 4; ++k) len |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(h[i + k])) << (8 * k);
    i += 4;
    if (len > h.size() - i)
      throw BagFormatError{"record at byte " + std::to_string(at) + ": header field longer than its header"};
    const std::string field = h.substr(i, len);
    i += len;
    const auto eq = field.find('=');
    if (eq == std::string::npos)
      throw BagFormatError{"record at byte " + std::to_string(at) + ": header field without '='"};
    f[field.substr(0, eq)] = field.substr(eq + 1);
  }
  return f;
}

const std::string& need(const Fields& f, const char* name, std::uint64_t at) {
  const auto it = f.find(name);
  if (it == f.end())
    throw BagFormatError{"record at byte " + std::to_string(at) + ": header has no '" + name + "' field"};
  return it->second;
}

struct Record {
  std::uint64_t pos = 0;       // start of the record
  std::uint64_t data_pos = 0;  // start of its data
  std::uint32_t data_len = 0;
  Fields fields;
  int op = -1;
  std::uint64_t end() const { return data_pos + data_len; }
};

/// Reads the record at `pos` of `bytes`, which must end at or before `limit` (the end of `bytes`, or
/// of the uncompressed chunk holding it).
Record readRecord(Bytes& bytes, std::uint64_t pos, std::uint64_t limit) {
  Record r;
  r.pos = pos;
  const char* container = limit == bytes.size() ? bytes.name() : "chunk";
  const std::uint32_t header_len = bytes.u32(pos);
  if (header_len > limit - pos - 4 || limit - pos - 4 - header_len < 4)
    throw BagFormatError{"record at byte " + std::to_string(pos) + ": header length " + std::to_string(header_len) +
                         " runs past the end of its " + container};
  std::string header(header_len, '\0');
  bytes.read(pos + 4, header.data(), header_len);
  r.fields = parseFields(header, pos);
  r.data_len = bytes.u32(pos + 4 + header_len);
  r.data_pos = pos + 8 + header_len;
  if (r.data_len > limit - r.data_pos)
    throw BagFormatError{"record at byte " + std::to_string(pos) + ": data length " + std::to_string(r.data_len) +
                         " runs past the end of its " + container};
  const std::string& op = need(r.fields, "op", pos);
  if (op.size() != 1) throw BagFormatError{"record at byte " + std::to_string(pos) + ": op field is not one byte"};
  r.op = static_cast<std::uint8_t>(op[0]);
  return r;
}

/// Decompresses the data of the chunk record `r` (`compression` bz2 or lz4) to exactly `size` bytes,
/// as rosbag will; throws BagFormatError (naming the chunk) if the data is corrupt or does not
/// decompress to that size.
std::unique_ptr<MemoryBytes> decompressChunk(Bytes& file, const Record& r, const std::string& compression,
                                             std::uint64_t size) {
  const std::string at = "chunk at byte " + std::to_string(r.pos);
  if (size > kMaxChunkBytes)
    throw BagFormatError{at + ": size " + std::to_string(size) + " bytes is more than the " +
                         std::to_string(kMaxChunkBytes >> 20) + " MiB leash accepts for one chunk"};
  std::vector<char> in(r.data_len);
  file.read(r.data_pos, in.data(), r.data_len);
  // One byte more than the chunk claims, so that longer output is seen as such; left uninitialised, so
  // a claimed size costs memory only as far as the data really decompresses.
  std::unique_ptr<char[]> out(new char[size + 1]);
  auto out_len = static_cast<unsigned int>(size + 1);
  bool ok = false;
  if (compression == "bz2") {
    const int rc = BZ2_bzBuffToBuffDecompress(out.get(), &out_len, in.data(), r.data_len, 0, 0);
    ok = rc == BZ_OK;
    if (rc == BZ_OUTBUFF_FULL)
      throw BagFormatError{at + ": decompresses to more than the " + std::to_string(size) +
                           " bytes its size field says"};
  } else {
    const int rc = roslz4_buffToBuffDecompress(in.data(), r.data_len, out.get(), &out_len);
    ok = rc == ROSLZ4_OK;
    if (rc == ROSLZ4_OUTPUT_SMALL)
      throw BagFormatError{at + ": decompresses to more than the " + std::to_string(size) +
                           " bytes its size field says"};
  }
  if (!ok) throw BagFormatError{at + ": corrupt " + compression + " data"};
  if (out_len != size)
    throw BagFormatError{at + ": decompresses to " + std::to_string(out_len) + " bytes, its size field says " +
                         std::to_string(size)};
  return std::make_unique<MemoryBytes>(std::move(out), size);
}

/// What the walk collects about the records it has seen.
struct BagIds {
  std::set<std::uint32_t> connections, used_connections;
};

/// Walks the records of one uncompressed chunk body ([begin, end) of `bytes`): messages and
/// connections only. Records the message offsets relative to `begin` in `messages`. `where` names the
/// chunk in errors of a decompressed one ("" for a chunk read from the file itself).
void walkChunk(Bytes& bytes, std::uint64_t begin, std::uint64_t end, const std::string& where, BagIds& ids,
               std::set<std::uint32_t>& messages) {
  try {
    for (std::uint64_t p = begin; p < end;) {
      const Record m = readRecord(bytes, p, end);
      if (m.op == 0x02) {
        ids.used_connections.insert(static_cast<std::uint32_t>(leU(need(m.fields, "conn", p), 4, "conn", p)));
        leU(need(m.fields, "time", p), 8, "time", p);
        messages.insert(static_cast<std::uint32_t>(p - begin));
      } else if (m.op == 0x07) {
        ids.connections.insert(static_cast<std::uint32_t>(leU(need(m.fields, "conn", p), 4, "conn", p)));
      } else {
        throw BagFormatError{"record at byte " + std::to_string(p) + " inside a chunk has op " +
                             std::to_string(m.op) + ", expected a message (2) or connection (7)"};
      }
      p = m.end();
    }
  } catch (const BagFormatError& e) {
    if (where.empty()) throw;
    throw BagFormatError{where + ": " + e.reason};
  }
}

void checkBagStructure(const std::string& path) {
  FileBytes file(path);
  const std::string magic = "#ROSBAG V2.0\n";
  std::string first(magic.size(), '\0');
  if (file.size() < magic.size()) throw BagFormatError{"not a ROS1 bag: no '#ROSBAG V2.0' line"};
  file.read(0, first.data(), first.size());
  if (first != magic) throw BagFormatError{"not a ROS1 bag 2.0: the file does not start with '#ROSBAG V2.0'"};

  BagIds ids;
  std::set<std::uint64_t> record_starts, chunk_starts;
  std::set<std::uint32_t> chunk_messages;  // message offsets inside the last chunk (uncompressed)
  bool have_chunk = false, have_header = false;
  std::uint64_t index_pos = 0;
  std::vector<std::uint64_t> chunk_info_targets;
  for (std::uint64_t pos = magic.size(); pos < file.size();) {
    const Record r = readRecord(file, pos, file.size());
    const std::string at = "record at byte " + std::to_string(pos);
    record_starts.insert(pos);
    switch (r.op) {
      case 0x03:  // bag header
        index_pos = leU(need(r.fields, "index_pos", pos), 8, "index_pos", pos);
        have_header = true;
        break;
      case 0x05: {  // chunk
        const std::string& compression = need(r.fields, "compression", pos);
        const std::uint64_t size = leU(need(r.fields, "size", pos), 4, "size", pos);
        chunk_starts.insert(pos);
        have_chunk = true;
        chunk_messages.clear();
        if (compression == "none") {
          if (size != r.data_len)
            throw BagFormatError{at + ": uncompressed chunk of " + std::to_string(r.data_len) +
                                 " bytes claims size " + std::to_string(size)};
          walkChunk(file, r.data_pos, r.end(), "", ids, chunk_messages);
        } else if (compression == "bz2" || compression == "lz4") {
          const std::unique_ptr<MemoryBytes> body = decompressChunk(file, r, compression, size);
          walkChunk(*body, 0, body->size(), "decompressed " + compression + " chunk at byte " + std::to_string(pos),
                    ids, chunk_messages);
        } else {
          throw BagFormatError{at + ": unknown chunk compression '" + compression + "'"};
        }
        break;
      }
      case 0x04: {  // index data of the chunk before
        if (!have_chunk) throw BagFormatError{at + ": index record before any chunk"};
        if (leU(need(r.fields, "ver", pos), 4, "ver", pos) != 1)
          throw BagFormatError{at + ": index record version is not 1"};
        ids.used_connections.insert(static_cast<std::uint32_t>(leU(need(r.fields, "conn", pos), 4, "conn", pos)));
        const std::uint64_t count = leU(need(r.fields, "count", pos), 4, "count", pos);
        if (count * 12 != r.data_len)
          throw BagFormatError{at + ": index record of " + std::to_string(count) + " entries has " +
                               std::to_string(r.data_len) + " data bytes"};
        for (std::uint64_t k = 0; k < count; ++k) {
          const std::uint32_t offset = file.u32(r.data_pos + 12 * k + 8);
          if (chunk_messages.count(offset) == 0)
            throw BagFormatError{at + ": index entry " + std::to_string(k) + " points at offset " +
                                 std::to_string(offset) + ", which is not a message of its chunk"};
        }
        break;
      }
      case 0x06: {  // chunk info
        if (leU(need(r.fields, "ver", pos), 4, "ver", pos) != 1)
          throw BagFormatError{at + ": chunk info version is not 1"};
        chunk_info_targets.push_back(leU(need(r.fields, "chunk_pos", pos), 8, "chunk_pos", pos));
        const std::uint64_t count = leU(need(r.fields, "count", pos), 4, "count", pos);
        if (count * 8 != r.data_len)
          throw BagFormatError{at + ": chunk info of " + std::to_string(count) + " connections has " +
                               std::to_string(r.data_len) + " data bytes"};
        for (std::uint64_t k = 0; k < count; ++k) ids.used_connections.insert(file.u32(r.data_pos + 8 * k));
        break;
      }
      case 0x07:  // connection
        ids.connections.insert(static_cast<std::uint32_t>(leU(need(r.fields, "conn", pos), 4, "conn", pos)));
        break;
      case 0x02:  // a message outside a chunk
        ids.used_connections.insert(static_cast<std::uint32_t>(leU(need(r.fields, "conn", pos), 4, "conn", pos)));
        break;
      default:
        throw BagFormatError{at + ": unknown record op " + std::to_string(r.op)};
    }
    pos = r.end();
  }
  if (!have_header) throw BagFormatError{"no bag header record"};
  if (index_pos == 0 || record_starts.count(index_pos) == 0)
    throw BagFormatError{"the bag header's index position " + std::to_string(index_pos) +
                         " is not the start of a record (unindexed or corrupt bag; 'rosbag reindex' can repair it)"};
  for (std::uint64_t target : chunk_info_targets)
    if (chunk_starts.count(target) == 0)
      throw BagFormatError{"a chunk info points at byte " + std::to_string(target) + ", which is not a chunk"};
  for (std::uint32_t c : ids.used_connections)
    if (ids.connections.count(c) == 0)
      throw BagFormatError{"connection " + std::to_string(c) + " is used but never declared"};
}

TimeNs toNs(const ros::Time& t) { return static_cast<TimeNs>(t.toNSec()); }

/// Bounded reader of one serialized message: every length is checked against the bytes left before
/// anything is allocated (ros::serialization resizes first, so a corrupt array length would allocate
/// gigabytes).
class Cursor {
 public:
  Cursor(const std::vector<std::uint8_t>& bytes, std::string where) : bytes_(bytes), where_(std::move(where)) {}
  template <class T>
  T pod() {
    T x;
    take(sizeof(T));
    std::memcpy(&x, bytes_.data() + i_ - sizeof(T), sizeof(T));
    return x;
  }
  std::string str() {
    const std::uint32_t n = pod<std::uint32_t>();
    take(n);
    return std::string(reinterpret_cast<const char*>(bytes_.data()) + i_ - n, n);
  }
  template <class T>
  std::vector<T> array() {
    const std::uint32_t n = pod<std::uint32_t>();
    if (n > (bytes_.size() - i_) / sizeof(T))
      throw BagFormatError{where_ + ": an array of " + std::to_string(n) + " elements is longer than the message"};
    std::vector<T> v(n);
    if (n > 0) std::memcpy(v.data(), bytes_.data() + i_, sizeof(T) * n);
    i_ += sizeof(T) * n;
    return v;
  }
  /// The message header (seq, stamp, frame_id): stamp in ns, frame_id into `frame_id`.
  TimeNs header(std::string& frame_id) {
    pod<std::uint32_t>();  // seq
    const std::uint32_t sec = pod<std::uint32_t>();
    const std::uint32_t nsec = pod<std::uint32_t>();
    frame_id = str();
    return static_cast<TimeNs>(sec) * 1'000'000'000 + nsec;
  }
  /// Throws unless every byte was consumed.
  void finish() const {
    if (i_ != bytes_.size())
      throw BagFormatError{where_ + ": " + std::to_string(bytes_.size() - i_) + " bytes left after the message"};
  }

 private:
  void take(std::size_t n) {
    if (n > bytes_.size() - i_) throw BagFormatError{where_ + ": message is shorter than its type"};
    i_ += n;
  }
  const std::vector<std::uint8_t>& bytes_;
  std::size_t i_ = 0;
  std::string where_;
};

/// Checks that `topic` exists with type `type` (and the md5sum of `Msg`), then calls
/// `fn(cursor, index, record_time)` per message with its serialized bytes, translating the bag
/// library's exceptions.
template <class Msg, class Fn>
void forEachMessage(const std::string& path, rosbag::Bag& bag, const std::string& topic,
                    const std::string& type, Fn&& fn) {
  try {
    rosbag::View all(bag);
    std::vector<std::string> names;
    std::string found_type, found_md5;
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      names.push_back(c->topic);
      if (c->topic == topic) {
        found_type = c->datatype;
        found_md5 = c->md5sum;
      }
    }
    if (std::find(names.begin(), names.end(), topic) == names.end()) {
      std::sort(names.begin(), names.end());
      names.erase(std::unique(names.begin(), names.end()), names.end());
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + internal::quoteForMessage(n);
      throw InputError(path + ": no topic " + topic + " in the bag (topics: " +
                       (list.empty() ? "none" : list) + ")");
    }
    if (found_type != type)
      throw InputError(path + ": topic " + topic + " has type " + internal::quoteForMessage(found_type) + ", not " +
                       type);
    const std::string md5 = ros::message_traits::MD5Sum<Msg>::value();
    if (found_md5 != md5)
      throw InputError(cannotRead(path, "topic " + topic + " has " + type + " md5sum " +
                                            internal::quoteForMessage(found_md5) +
                                            ", this reader knows " + md5));
    rosbag::View view(bag, rosbag::TopicQuery(topic));
    std::size_t index = 0;
    std::vector<std::uint8_t> bytes;
    for (const rosbag::MessageInstance& m : view) {
      bytes.assign(m.size(), 0);
      ros::serialization::OStream stream(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
      m.write(stream);
      Cursor cursor(bytes, "message " + std::to_string(index) + " on " + topic);
      fn(cursor, index, toNs(m.getTime()));
      cursor.finish();
      ++index;
    }
  } catch (const InputError&) {
    throw;
  } catch (const BagFormatError& e) {
    throw InputError(cannotRead(path, e.reason));
  } catch (const std::exception& e) {
    throw InputError(cannotRead(path, e.what()));
  }
}

/// Byte offset and size (4 or 8) of float field `name`; throws a reason string if absent or unusable.
std::pair<std::uint32_t, int> floatField(const sensor_msgs::PointCloud2& cloud, const char* name) {
  for (const auto& f : cloud.fields) {
    if (f.name != name) continue;
    if (f.datatype == sensor_msgs::PointField::FLOAT32) return {f.offset, 4};
    if (f.datatype == sensor_msgs::PointField::FLOAT64) return {f.offset, 8};
    throw std::string("field ") + name + " has datatype " + std::to_string(f.datatype) +
        ", expected FLOAT32 (7) or FLOAT64 (8)";
  }
  throw std::string("no field ") + name;
}

float readFloat(const std::uint8_t* p, int size) {
  if (size == 4) {
    float f;
    std::memcpy(&f, p, sizeof f);
    return f;
  }
  double d;
  std::memcpy(&d, p, sizeof d);
  return static_cast<float>(d);
}

}  // namespace

Ros1Bag::Ros1Bag(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  try {
    checkBagStructure(path);
  } catch (const BagFormatError& e) {
    throw InputError(cannotRead(path, e.reason));
  }
  try {
    impl_->bag.open(path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw InputError(cannotRead(path, e.what()));
  }
}

Ros1Bag::~Ros1Bag() = default;
Ros1Bag::Ros1Bag(Ros1Bag&&) noexcept = default;
Ros1Bag& Ros1Bag::operator=(Ros1Bag&&) noexcept = default;

const std::string& Ros1Bag::path() const { return impl_->path; }

std::vector<BagTopicInfo> Ros1Bag::topics() const {
  try {
    rosbag::View all(impl_->bag);
    std::map<std::string, BagTopicInfo> by_topic;
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      BagTopicInfo& info = by_topic[c->topic];
      info.topic = c->topic;
      info.type = c->datatype;
    }
    for (auto& [topic, info] : by_topic)
      info.message_count = rosbag::View(impl_->bag, rosbag::TopicQuery(topic)).size();
    std::vector<BagTopicInfo> out;
    for (auto& [topic, info] : by_topic) out.push_back(std::move(info));
    return out;
  } catch (const std::exception& e) {
    throw InputError(cannotRead(impl_->path, e.what()));
  }
}

std::vector<LaserScanMsg> Ros1Bag::readLaserScans(const std::string& topic) const {
  std::vector<LaserScanMsg> out;
  forEachMessage<sensor_msgs::LaserScan>(
      impl_->path, impl_->bag, topic, "sensor_msgs/LaserScan", [&](Cursor& c, std::size_t, TimeNs record_ns) {
        LaserScanMsg s;
        s.stamp_ns = c.header(s.frame_id);
        s.record_time_ns = record_ns;
        s.angle_min_rad = c.pod<float>();
        s.angle_max_rad = c.pod<float>();
        s.angle_increment_rad = c.pod<float>();
        s.time_increment_s = c.pod<float>();
        s.scan_time_s = c.pod<float>();
        s.range_min_m = c.pod<float>();
        s.range_max_m = c.pod<float>();
        s.ranges_m = c.array<float>();
        s.intensities = c.array<float>();
        out.push_back(std::move(s));
      });
  return out;
}

std::vector<PointCloudMsg> Ros1Bag::readPointClouds(const std::string& topic) const {
  std::vector<PointCloudMsg> out;
  const std::string& path = impl_->path;
  forEachMessage<sensor_msgs::PointCloud2>(
      path, impl_->bag, topic, "sensor_msgs/PointCloud2", [&](Cursor& cur, std::size_t index, TimeNs record_ns) {
        const std::string where = path + ": topic " + topic + " message " + std::to_string(index) + ": ";
        sensor_msgs::PointCloud2 m;  // layout fields only; data is kept in `data`
        PointCloudMsg c;
        c.stamp_ns = cur.header(c.frame_id);
        c.record_time_ns = record_ns;
        m.height = cur.pod<std::uint32_t>();
        m.width = cur.pod<std::uint32_t>();
        const std::uint32_t num_fields = cur.pod<std::uint32_t>();
        for (std::uint32_t f = 0; f < num_fields; ++f) {
          sensor_msgs::PointField pf;
          pf.name = cur.str();
          pf.offset = cur.pod<std::uint32_t>();
          pf.datatype = cur.pod<std::uint8_t>();
          pf.count = cur.pod<std::uint32_t>();
          m.fields.push_back(pf);
        }
        m.is_bigendian = cur.pod<std::uint8_t>();
        m.point_step = cur.pod<std::uint32_t>();
        m.row_step = cur.pod<std::uint32_t>();
        const std::vector<std::uint8_t> data = cur.array<std::uint8_t>();
        m.is_dense = cur.pod<std::uint8_t>();
        c.width = m.width;
        c.height = m.height;
        c.is_dense = m.is_dense != 0;
        std::pair<std::uint32_t, int> fx, fy, fz;
        try {
          fx = floatField(m, "x");
          fy = floatField(m, "y");
          fz = floatField(m, "z");
        } catch (const std::string& reason) {
          throw InputError(where + reason);
        }
        if (m.is_bigendian) throw InputError(where + "big-endian clouds are not supported");
        const std::uint64_t need_point = std::max({std::uint64_t{fx.first} + fx.second,
                                                   std::uint64_t{fy.first} + fy.second,
                                                   std::uint64_t{fz.first} + fz.second});
        if (m.point_step < need_point)
          throw InputError(where + "point_step " + std::to_string(m.point_step) +
                           " is smaller than the x/y/z fields need (" + std::to_string(need_point) + ")");
        const std::uint64_t row_bytes = std::uint64_t{m.width} * m.point_step;
        if (m.row_step < row_bytes)
          throw InputError(where + "row_step " + std::to_string(m.row_step) +
                           " is smaller than width * point_step (" + std::to_string(row_bytes) + ")");
        const std::uint64_t need_data = std::uint64_t{m.height} * m.row_step;
        if (data.size() < need_data)
          throw InputError(where + "data has " + std::to_string(data.size()) + " bytes, height * row_step is " +
                           std::to_string(need_data));
        c.points.reserve(std::uint64_t{m.width} * m.height);
        for (std::uint32_t r = 0; r < m.height; ++r)
          for (std::uint32_t k = 0; k < m.width; ++k) {
            const std::uint8_t* p = data.data() + std::uint64_t{r} * m.row_step + std::uint64_t{k} * m.point_step;
            c.points.push_back({readFloat(p + fx.first, fx.second), readFloat(p + fy.first, fy.second),
                                readFloat(p + fz.first, fz.second)});
          }
        out.push_back(std::move(c));
      });
  return out;
}

std::vector<OdometryMsg> Ros1Bag::readOdometry(const std::string& topic) const {
  std::vector<OdometryMsg> out;
  forEachMessage<nav_msgs::Odometry>(
      impl_->path, impl_->bag, topic, "nav_msgs/Odometry", [&](Cursor& c, std::size_t, TimeNs record_ns) {
        OdometryMsg o;
        o.stamp_ns = c.header(o.frame_id);
        o.record_time_ns = record_ns;
        o.child_frame_id = c.str();
        for (double& x : o.position_m) x = c.pod<double>();
        const double qx = c.pod<double>(), qy = c.pod<double>(), qz = c.pod<double>(), qw = c.pod<double>();
        o.orientation_wxyz = {qw, qx, qy, qz};
        for (double& x : o.pose_covariance) x = c.pod<double>();
        for (double& x : o.linear_mps) x = c.pod<double>();
        for (double& x : o.angular_radps) x = c.pod<double>();
        for (double& x : o.twist_covariance) x = c.pod<double>();
        out.push_back(std::move(o));
      });
  return out;
}

}  // namespace leash::recorded
