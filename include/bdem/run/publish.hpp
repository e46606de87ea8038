#pragma once
// Publishing a folder of outputs (docs/RUNS.md): the new folder is built
// complete beside the target ("staged"), then renamed into place in one
// step, so that a kill at any instant leaves the old folder or the new one
// at the target, never a mix of the two.
//
//   stage:   TARGET.bdem-publish/   files copied or hard-linked, fsynced
//   swap:    renameat2(RENAME_EXCHANGE) of the staged folder and TARGET
//            (Linux; renamex_np(RENAME_SWAP) on macOS): one atomic step;
//            a new TARGET is a plain rename
//   retire:  the old folder, now at TARGET.bdem-publish, is removed
//
// Where the file system has no atomic exchange, the swap is two renames
// (TARGET -> TARGET.bdem-old, staged -> TARGET); a kill between them
// leaves no TARGET for a moment, and recover_publish() (run before every
// publish and by RunFolder::open) completes the swap: the new folder,
// which was complete before the first rename.
#include <bdem/core/error.hpp>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <system_error>

#if defined(__unix__) || defined(__APPLE__)
#include <fcntl.h>
#include <stdio.h>
#include <unistd.h>
#define BDEM_PUBLISH_POSIX 1
#endif
#if defined(__linux__)
#include <sys/syscall.h>
#endif

namespace bdem {

struct PublishOptions {
  // false: the two-rename swap of file systems without an atomic exchange
  // (for tests of recover_publish).
  bool exchange = true;
  // Called after each step of the publish ("staged NAME", "swapped", ...):
  // tests stop the process there.
  std::function<void(std::string_view)> on_step;
};

namespace detail {

inline std::filesystem::path publish_name(const std::filesystem::path& target) {
  std::filesystem::path t = target.lexically_normal();
  return t.has_filename() ? t : t.parent_path();  // "out/" is "out"
}
inline std::filesystem::path publish_sibling(const std::filesystem::path& target, const char* suffix) {
  const std::filesystem::path t = publish_name(target);
  return t.parent_path() / (t.filename().string() + suffix);
}

// fsync of a file or folder, so that the data (or the entries) reach the
// disk before the rename that publishes them (a power cut, not only a kill).
inline void sync_path(const std::filesystem::path& p) {
#if defined(BDEM_PUBLISH_POSIX)
  const int fd = ::open(p.c_str(), O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
#else
  (void)p;
#endif
}

// Atomic exchange of two existing paths: 0, or -1 with errno (ENOSYS,
// EINVAL where the system or the file system has none).
inline int exchange_paths(const std::filesystem::path& a, const std::filesystem::path& b) {
#if defined(__linux__) && defined(SYS_renameat2)
  return int(::syscall(SYS_renameat2, AT_FDCWD, a.c_str(), AT_FDCWD, b.c_str(), 2 /* RENAME_EXCHANGE */));
#elif defined(__APPLE__) && defined(RENAME_SWAP)
  return ::renamex_np(a.c_str(), b.c_str(), RENAME_SWAP);
#else
  (void)a;
  (void)b;
  errno = ENOSYS;
  return -1;
#endif
}

inline void publish_step(const PublishOptions& o, std::string_view what) {
  if (o.on_step) o.on_step(what);
}

inline void rename_or_throw(const std::filesystem::path& from, const std::filesystem::path& to) {
  std::error_code ec;
  std::filesystem::rename(from, to, ec);
  if (ec) throw Error(from.string() + ": cannot rename to " + to.string() + ": " + ec.message());
}

}  // namespace detail

// The folder a publish into `target` is staged in (a sibling: the same file
// system, so that the swap is a rename), and the one the two-rename swap
// moves the old folder to.
inline std::filesystem::path publish_staging(const std::filesystem::path& target) {
  return detail::publish_sibling(target, ".bdem-publish");
}
inline std::filesystem::path publish_retired(const std::filesystem::path& target) {
  return detail::publish_sibling(target, ".bdem-old");
}

// Completes or undoes a publish into `target` that was stopped: a target
// missing between the two renames gets the staged folder (complete by
// then); a staged folder left beside an existing target (not yet swapped,
// or the old folder after the swap) and a retired one are removed.
inline void recover_publish(const std::filesystem::path& target) {
  namespace fs = std::filesystem;
  const fs::path staged = publish_staging(target), retired = publish_retired(target);
  std::error_code ec;
  if (fs::exists(retired, ec)) {
    if (!fs::exists(target, ec)) detail::rename_or_throw(fs::exists(staged, ec) ? staged : retired, target);
    fs::remove_all(retired, ec);
  }
  if (fs::exists(staged, ec) && fs::exists(target, ec)) fs::remove_all(staged, ec);
  if (ec) throw Error(target.string() + ": cannot clean up an earlier publish: " + ec.message());
}

// An empty staging folder for a publish into `target` (after recovering
// from an earlier stopped one).
inline std::filesystem::path begin_publish(const std::filesystem::path& target) {
  namespace fs = std::filesystem;
  recover_publish(target);
  const fs::path staged = publish_staging(target);
  std::error_code ec;
  fs::remove_all(staged, ec);
  fs::create_directories(staged, ec);
  if (ec) throw Error(staged.string() + ": cannot create the folder to publish from: " + ec.message());
  return staged;
}

// Puts `from` at `to` in a staged folder: a hard link when `link` and the
// file system allows (for files that are only ever replaced by a rename,
// never rewritten in place), else a copy; fsynced.
inline void stage_file(const std::filesystem::path& from, const std::filesystem::path& to, bool link) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (link) fs::create_hard_link(from, to, ec);
  if (!link || ec) {
    ec.clear();
    fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
    if (ec) throw Error(from.string() + ": cannot copy to " + to.string() + ": " + ec.message());
    detail::sync_path(to);
  }
}

// Replaces the folder `target` (or creates it) by the complete folder
// `staged`, in one atomic step where the system allows (see the top of
// this file), and removes the old folder.
inline void swap_into_place(const std::filesystem::path& staged, const std::filesystem::path& target,
                            const PublishOptions& options = {}) {
  namespace fs = std::filesystem;
  detail::sync_path(staged);
  std::error_code ec;
  if (!fs::exists(target, ec)) {
    detail::rename_or_throw(staged, target);
    detail::publish_step(options, "swapped");
  } else {
    int error = ENOSYS;
    if (options.exchange) error = detail::exchange_paths(staged, target) == 0 ? 0 : errno;
    if (error == 0) {
      detail::publish_step(options, "swapped");
      fs::remove_all(staged, ec);  // the old folder
    } else {
      if (error != ENOSYS && error != EINVAL && error != ENOTSUP)
        throw Error(staged.string() + ": cannot exchange with " + target.string() + ": " + std::strerror(error));
      const fs::path retired = publish_retired(target);
      fs::remove_all(retired, ec);
      detail::rename_or_throw(target, retired);
      detail::publish_step(options, "retired");
      detail::rename_or_throw(staged, target);
      detail::publish_step(options, "swapped");
      fs::remove_all(retired, ec);
    }
  }
  const fs::path parent = detail::publish_name(target).parent_path();
  detail::sync_path(parent.empty() ? fs::path(".") : parent);
  detail::publish_step(options, "done");
}

}  // namespace bdem
