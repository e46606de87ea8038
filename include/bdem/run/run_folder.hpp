#pragma once
// The folder of a run (docs/RUNS.md):
//
//   DIR/               the outputs of the last run that ended or was stopped
//   DIR/in_progress/   the run at work: its stored inputs, checkpoints and
//                      growing outputs (the "work folder")
//
// Everything is written in the work folder. When the run ends, or is
// stopped, its outputs are published: a complete new DIR is staged beside
// DIR and renamed into place in one step (run/publish.hpp), so a kill at
// any instant leaves DIR with the old outputs or the new ones. A stopped
// run's new DIR carries a copy of the work folder, for --resume; a
// finished run's has none; files of the user's in DIR (not outputs of a
// run) are carried over. A run that fails never publishes: DIR keeps the
// outputs of the run before.
#include <bdem/core/error.hpp>
#include <bdem/run/publish.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace bdem {

class RunFolder {
public:
  static constexpr const char* work_name = "in_progress";
  static constexpr const char* frames_name = "vtk";  // VTK frames: written once each, never in place

  // `outputs`: the names a publish may put in `out` (a publish replaces the
  // whole folder, so open() refuses a folder holding anything else);
  // `restart_files`: the work folder's files that are not outputs (they
  // stay in the work folder).
  RunFolder(std::filesystem::path out, std::vector<std::string> outputs, std::vector<std::string> restart_files)
      : out_(std::move(out)), work_(out_ / work_name), outputs_(std::move(outputs)),
        restart_files_(std::move(restart_files)) {}

  const std::filesystem::path& out() const { return out_; }
  const std::filesystem::path& work() const { return work_; }
  std::filesystem::path checkpoint_file() const { return work_ / "checkpoint.bin"; }
  std::filesystem::path frames() const { return work_ / frames_name; }

  // Before anything is written: completes a publish that a kill stopped,
  // then refuses an `out` that a publish must not replace: the current
  // folder or one above it, or a folder holding a folder (or a device, a
  // socket...) that is not an output of a run. Files of the user's there
  // are kept: a publish carries them into the new folder.
  void open() const {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path target = publish_target();
    recover_publish(target);
    if (!fs::exists(target, ec)) return;
    if (!fs::is_directory(target, ec)) throw Error(out_.string() + ": exists and is not a folder");
    const fs::path here = fs::weakly_canonical(fs::current_path(), ec);
    for (fs::path p = here; !p.empty(); p = p.parent_path()) {
      if (p == target)
        throw Error(out_.string() + ": is the current folder or holds it; a run publishes its outputs by "
                                    "replacing its whole folder: give a folder of its own");
      if (p == p.parent_path()) break;
    }
    for (const auto& e : fs::directory_iterator(target)) check_entry(e);
  }

  // A file of the work folder that a resumed run needs.
  std::filesystem::path stored(const std::string& name) const {
    const std::filesystem::path p = work_ / name;
    std::error_code ec;
    if (!std::filesystem::exists(p, ec))
      throw Error(out_.string() + ": no run to resume (no " + p.string() + "; a run that ended normally leaves none)");
    return p;
  }

  // A fresh run: an empty work folder (a stale one is discarded) with its
  // frames folder.
  void start_fresh() const {
    std::error_code ec;
    std::filesystem::remove_all(work_, ec);
    std::filesystem::create_directories(frames());
  }

  // A resumed run: the frames folder without the frames numbered `from` on
  // (written after the checkpoint; all of them: from = 0).
  void remove_frames(std::uint64_t from) const {
    namespace fs = std::filesystem;
    fs::create_directories(frames());
    for (const auto& e : fs::directory_iterator(frames())) {
      const std::string name = e.path().filename().string();
      char* end = nullptr;
      const unsigned long long k = std::strtoull(name.c_str(), &end, 10);
      if (end != name.c_str() && *end == '_' && k >= from) fs::remove(e.path());
    }
  }

  // Replaces the outputs in `out` by those of the work folder: every file
  // but the restart files and temporaries, and the frames; with
  // `keep_work` (a stopped run) a copy of the work folder too. The files
  // in `out` that are not outputs of a run (the user's) are carried over.
  void publish(bool keep_work, const PublishOptions& options = {}) const {
    namespace fs = std::filesystem;
    const fs::path target = publish_target();
    const fs::path staged = begin_publish(target);
    for (const auto& e : fs::directory_iterator(work_)) {
      const std::string name = e.path().filename().string();
      if (!e.is_regular_file() || name.ends_with(".tmp") ||
          std::find(restart_files_.begin(), restart_files_.end(), name) != restart_files_.end())
        continue;
      // A finished run's work folder is not written again: links will do.
      stage_file(e.path(), staged / name, !keep_work);
      detail::publish_step(options, "staged " + name);
    }
    stage_frames(frames(), staged / frames_name, options);
    if (keep_work) {
      fs::create_directories(staged / work_name);
      for (const auto& e : fs::directory_iterator(work_)) {
        const std::string name = e.path().filename().string();
        if (!e.is_regular_file() || name.ends_with(".tmp")) continue;
        // Appended in place on resume: copies; a checkpoint is replaced by a rename.
        stage_file(e.path(), staged / work_name / name, name == "checkpoint.bin");
        detail::publish_step(options, "staged " + std::string(work_name) + "/" + name);
      }
      stage_frames(frames(), staged / work_name / frames_name, options);
    }
    std::error_code ec;
    if (fs::exists(target, ec))
      for (const auto& e : fs::directory_iterator(target)) {
        const std::string name = e.path().filename().string();
        if (!check_entry(e) || fs::exists(fs::symlink_status(staged / name, ec))) continue;
        if (e.is_symlink()) fs::copy_symlink(e.path(), staged / name);
        else stage_file(e.path(), staged / name, true);
        detail::publish_step(options, "kept " + name);
      }
    swap_into_place(staged, target, options);
  }

private:
  // `out` with its links resolved: the folder a publish replaces.
  std::filesystem::path publish_target() const {
    std::error_code ec;
    const auto p = std::filesystem::weakly_canonical(std::filesystem::absolute(out_, ec), ec);
    return ec ? out_ : detail::publish_name(p);
  }

  // Whether an entry of `out` is the user's (not an output, the work
  // folder or a temporary); refuses one that a publish cannot carry over.
  bool check_entry(const std::filesystem::directory_entry& e) const {
    const std::string name = e.path().filename().string();
    if (name == work_name || name.ends_with(".tmp") ||
        std::find(outputs_.begin(), outputs_.end(), name) != outputs_.end())
      return false;
    if (!e.is_symlink() && !e.is_regular_file())
      throw Error(out_.string() + ": holds '" + name + "', which is not a file nor an output of this run; a "
                  "run publishes by replacing the whole folder (files of yours are carried over, folders "
                  "are not): move it away or give another folder");
    return true;
  }

  static void stage_frames(const std::filesystem::path& from, const std::filesystem::path& to,
                           const PublishOptions& options) {
    namespace fs = std::filesystem;
    fs::create_directories(to);
    std::error_code ec;
    if (!fs::exists(from, ec)) return;
    for (const auto& e : fs::directory_iterator(from))
      if (e.is_regular_file() && !e.path().filename().string().ends_with(".tmp")) {
        stage_file(e.path(), to / e.path().filename(), true);
        detail::publish_step(options, "staged " + e.path().filename().string());
      }
    detail::sync_path(to);
  }

  std::filesystem::path out_, work_;
  std::vector<std::string> outputs_, restart_files_;
};

}  // namespace bdem
