#pragma once
// Checkpoint files (docs/RELIABILITY.md, "Checkpoints and restart"): the
// whole state of a run in one versioned binary file, for a bit-identical
// continuation.
//
//   offset  size  field
//   0       8     magic "BDEMCKPT"
//   8       4     format version (uint32)
//   12      4     byte-order mark 0x01020304 (uint32, as written)
//   16      8     payload size in bytes (uint64)
//   24      8     FNV-1a 64 checksum of the payload (uint64)
//   32      ...   payload
//
// The payload is a sequence of named sections ("simulation", "rig",
// "driver", ...), each a tag string followed by its fields in a fixed
// order; every owner of state writes and reads its own fields through one
// `checkpoint(Archive&)` member, so saving and loading cannot disagree.
// Numbers are raw bytes of this machine (the byte-order mark and the
// Simulation's model signature refuse a file from another layout).
// Reading checks magic, version, size, checksum, section tags and every
// length, and throws bdem::Error naming the file and what is wrong.
//
// write_file_atomically(): temporary file in the same folder, write,
// fsync, rename, fsync of the folder: a kill at any instant leaves either
// the previous file or the new one, never a mix.
#include <bdem/core/error.hpp>
#include <bdem/core/vector.hpp>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#if defined(__unix__) || defined(__APPLE__)
#include <fcntl.h>
#include <unistd.h>
#define BDEM_CHECKPOINT_POSIX 1
#endif

namespace bdem {

inline constexpr char checkpoint_magic[8] = {'B', 'D', 'E', 'M', 'C', 'K', 'P', 'T'};
inline constexpr std::uint32_t checkpoint_format_version = 6;  // 6: the bond store checkpoints its own column list
inline constexpr std::uint32_t checkpoint_byte_order = 0x01020304u;
inline constexpr std::size_t checkpoint_header_size = 32;

namespace detail {
inline std::uint64_t fnv1a64(const char* data, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::size_t k = 0; k < n; ++k) {
    h ^= std::uint64_t(static_cast<unsigned char>(data[k]));
    h *= 0x100000001b3ull;
  }
  return h;
}

template <class T>
struct is_vec3 : std::false_type {};
template <class S>
struct is_vec3<Eigen::Matrix<S, 3, 1>> : std::true_type {};

template <class T, class Archive>
concept has_checkpoint_member = requires(T& t, Archive& a) { t.checkpoint(a); };

// Eigen's fixed 3-vectors are three contiguous scalars, without padding.
template <class T>
inline constexpr bool raw_bytes = std::is_trivially_copyable_v<T> || is_vec3<T>::value;
}  // namespace detail

// Writes fields to a payload in memory.
class CheckpointWriter {
public:
  static constexpr bool loading = false;

  void bytes(const void* p, std::size_t n) {
    if (n > 0) payload_.append(static_cast<const char*>(p), n);  // an empty vector's data() may be null
  }

  template <class T>
  void operator()(const T& v) {
    if constexpr (detail::has_checkpoint_member<T, CheckpointWriter>) {
      const_cast<T&>(v).checkpoint(*this);
    } else if constexpr (detail::raw_bytes<T>) {
      bytes(&v, sizeof v);
    } else {
      static_assert(sizeof(T) == 0, "no checkpoint encoding for this type");
    }
  }
  void operator()(const std::string& s) {
    (*this)(std::uint64_t(s.size()));
    bytes(s.data(), s.size());
  }
  template <class T, class A>
  void operator()(const std::vector<T, A>& v) {
    (*this)(std::uint64_t(v.size()));
    if constexpr (detail::raw_bytes<T> && !detail::has_checkpoint_member<T, CheckpointWriter>)
      bytes(v.data(), v.size() * sizeof(T));
    else
      for (const auto& x : v) (*this)(x);
  }
  // A named section: the reader checks the name, so a shifted or foreign
  // payload fails at the first section, with its name.
  void section(std::string_view name) { (*this)(std::string(name)); }
  // A value the reader compares with its own (parameters the state depends on).
  template <class T>
  void expect(const T& v, std::string_view) { (*this)(v); }

  const std::string& payload() const { return payload_; }

  // The whole file: header and payload.
  std::string file() const {
    std::string out(checkpoint_header_size, '\0');
    const std::uint64_t size = payload_.size();
    const std::uint64_t sum = detail::fnv1a64(payload_.data(), payload_.size());
    std::memcpy(&out[0], checkpoint_magic, 8);
    std::memcpy(&out[8], &checkpoint_format_version, 4);
    std::memcpy(&out[12], &checkpoint_byte_order, 4);
    std::memcpy(&out[16], &size, 8);
    std::memcpy(&out[24], &sum, 8);
    return out + payload_;
  }

private:
  std::string payload_;
};

// Reads fields back, refusing a file that is not what it claims to be.
class CheckpointReader {
public:
  static constexpr bool loading = true;

  // `file`: the whole file's bytes; `name` is used in error messages.
  CheckpointReader(std::string file, std::string name) : data_(std::move(file)), name_(std::move(name)) {
    if (data_.size() < 8 || std::memcmp(data_.data(), checkpoint_magic, 8) != 0)
      fail("not a bdem checkpoint (no 'BDEMCKPT' magic at the start)");
    if (data_.size() < checkpoint_header_size)
      fail(detail::concat("truncated: ", data_.size(), " bytes, shorter than the ",
                          checkpoint_header_size, "-byte header"));
    std::uint32_t version = 0, order = 0;
    std::uint64_t size = 0, sum = 0;
    std::memcpy(&version, &data_[8], 4);
    std::memcpy(&order, &data_[12], 4);
    std::memcpy(&size, &data_[16], 8);
    std::memcpy(&sum, &data_[24], 8);
    if (order != checkpoint_byte_order)
      fail("written on a machine with another byte order; checkpoints are not portable across it");
    if (version != checkpoint_format_version)
      fail(detail::concat("format version ", version, ", this program reads version ",
                          checkpoint_format_version, " only (written by another bdem version?)"));
    const std::uint64_t have = data_.size() - checkpoint_header_size;
    if (have < size)
      fail(detail::concat("truncated: the payload has ", have, " of its ", size,
                          " bytes (the run was killed while writing, or the file was cut)"));
    if (have > size)
      fail(detail::concat("corrupt: ", have - size, " bytes after the ", size, "-byte payload"));
    if (detail::fnv1a64(data_.data() + checkpoint_header_size, size) != sum)
      fail("corrupt: the payload checksum does not match (the file was altered or damaged)");
    at_ = checkpoint_header_size;
  }

  static CheckpointReader open(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path.string() + ": cannot open the checkpoint (no such file?)");
    std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) throw Error(path.string() + ": read failed");
    return CheckpointReader(std::move(data), path.string());
  }

  void bytes(void* p, std::size_t n) {
    if (n > data_.size() - at_)
      fail(detail::concat("truncated in section '", section_, "': ", n, " bytes wanted at offset ",
                          at_, ", ", data_.size() - at_, " left"));
    if (n == 0) return;  // an empty vector's data() may be null (found by fuzz_checkpoint)
    std::memcpy(p, data_.data() + at_, n);
    at_ += n;
  }

  template <class T>
  void operator()(T& v) {
    if constexpr (detail::has_checkpoint_member<T, CheckpointReader>) {
      v.checkpoint(*this);
    } else if constexpr (std::is_same_v<T, bool>) {
      // A bool's bytes other than 0 and 1 are not a bool (found by fuzz_checkpoint).
      unsigned char b = 0;
      bytes(&b, 1);
      if (b > 1) fail(detail::concat("corrupt: a flag in section '", section_, "' is ", int(b), ", not 0 or 1"));
      v = b == 1;
    } else if constexpr (detail::raw_bytes<T>) {
      bytes(&v, sizeof v);
    } else {
      static_assert(sizeof(T) == 0, "no checkpoint encoding for this type");
    }
  }
  void operator()(std::string& s) {
    s.resize(length(1));
    bytes(s.data(), s.size());
  }
  template <class T, class A>
  void operator()(std::vector<T, A>& v) {
    if constexpr (detail::raw_bytes<T> && !detail::has_checkpoint_member<T, CheckpointReader>) {
      v.resize(length(sizeof(T)));
      bytes(v.data(), v.size() * sizeof(T));
    } else {
      v.resize(length(1));
      for (auto& x : v) (*this)(x);
    }
  }
  void section(std::string_view name) {
    std::string found;
    section_ = name;
    (*this)(found);
    if (found != name)
      fail(detail::concat("section '", name, "' expected, found '", found.substr(0, 40),
                          "' (a checkpoint of another program or layout)"));
  }
  // The stored value must equal `v` (what this run was configured with).
  template <class T>
  void expect(const T& v, std::string_view what) {
    T stored{};
    (*this)(stored);
    if (!(stored == v))
      fail(detail::concat(what, " is ", stored, " in the checkpoint but ", v,
                          " in this run (a checkpoint of another configuration)"));
  }
  void expect(const std::string& v, std::string_view what) {
    std::string stored;
    (*this)(stored);
    if (stored != v)
      fail(detail::concat(what, " is '", stored.substr(0, 200), "' in the checkpoint but '",
                          v.substr(0, 200), "' in this run"));
  }

  // All of the payload was read (a file longer than its reader is foreign).
  void finish() const {
    if (at_ != data_.size())
      fail(detail::concat("corrupt: ", data_.size() - at_, " unread bytes after section '", section_, "'"));
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw Error(detail::concat(name_, ": ", what));
  }
  const std::string& name() const { return name_; }

private:
  // A length, checked against what is left so a corrupt length fails here.
  std::size_t length(std::size_t element) {
    std::uint64_t n = 0;
    bytes(&n, sizeof n);
    if (element > 0 && n > (data_.size() - at_) / element)
      fail(detail::concat("truncated or corrupt in section '", section_, "': a length of ", n,
                          " elements of ", element, " bytes at offset ", at_ - 8, ", ",
                          data_.size() - at_, " bytes left"));
    return std::size_t(n);
  }

  std::string data_;
  std::string name_;
  std::string section_ = "header";
  std::size_t at_ = 0;
};

// Replaces `path` by `content` so that a crash at any instant leaves the
// old file or the new one: a temporary in the same folder (same file
// system, so the rename is atomic), write, fsync, rename, fsync(folder).
inline void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  const std::filesystem::path tmp = path.string() + ".tmp";
#if defined(BDEM_CHECKPOINT_POSIX)
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw Error(path.string() + ": cannot create " + tmp.string() + " (does the folder exist?)");
  std::size_t done = 0;
  while (done < content.size()) {
    const ::ssize_t w = ::write(fd, content.data() + done, content.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      ::close(fd);
      ::unlink(tmp.c_str());
      throw Error(path.string() + ": write failed (disk full?)");
    }
    done += std::size_t(w);
  }
  const bool synced = ::fsync(fd) == 0;
  const bool closed = ::close(fd) == 0;
  if (!synced || !closed) {
    ::unlink(tmp.c_str());
    throw Error(path.string() + ": write failed at fsync/close (disk full?)");
  }
#else
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(content.data(), std::streamsize(content.size()));
    out.close();
    if (!out) throw Error(path.string() + ": write failed (disk full?)");
  }
#endif
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw Error(path.string() + ": cannot rename " + tmp.string() + " into place");
  }
#if defined(BDEM_CHECKPOINT_POSIX)
  // The rename itself reaches the disk with the folder's entry.
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
  const int dfd = ::open(folder.c_str(), O_RDONLY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
#endif
}

inline void write_checkpoint_file(const std::filesystem::path& path, const CheckpointWriter& w) {
  write_file_atomically(path, w.file());
}

}  // namespace bdem
