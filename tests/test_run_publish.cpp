// Publishing a run's outputs (run/publish.hpp, run/run_folder.hpp): a kill
// during the publish step leaves the old outputs or the new ones in the
// run folder, never a mix.
//  * a child process publishes and kills itself (SIGKILL) after each step
//    of the publish in turn (every file staged, the swap, the clean-up),
//    with the atomic exchange and with the two-rename swap of file systems
//    without one, for a finished run and for a stopped one (which keeps its
//    work folder for --resume): the folder holds exactly the old outputs
//    or exactly the new ones, before and after recovery (RunFolder::open);
//  * the same with kills at random instants of a real publish of a few
//    hundred files;
//  * a file of the user's in the folder is in both;
//  * open() refuses a folder that a publish must not replace.
#include "check.hpp"

#include <bdem/run/run_folder.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <string>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using Files = std::map<std::string, std::string>;

namespace {

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
}

// Every file under `dir` and its bytes; `work`: only the work folder's,
// else all but the work folder's.
Files snapshot(const fs::path& dir, bool work) {
  Files files;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).generic_string();
    if (!e.is_regular_file() || rel.starts_with("in_progress/") != work) continue;
    std::ifstream in(e.path(), std::ios::binary);
    files[rel] = std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return files;
}

bdem::RunFolder folder(const fs::path& out) {
  return bdem::RunFolder(out, {"curve.csv", "summary.json", "stress_strain.png", "vtk"},
                         {"run_config.json", "checkpoint.bin"});
}

// DIR with the outputs of an earlier run and a work folder with a new
// run's outputs (`frames` VTK files, a curve of `curve_bytes`).
void set_up(const fs::path& out, int frames, std::size_t curve_bytes) {
  fs::remove_all(out);
  fs::remove_all(bdem::publish_staging(out));
  fs::remove_all(bdem::publish_retired(out));
  write(out / "curve.csv", "old curve\n");
  write(out / "summary.json", "{\"old\": 1}\n");
  write(out / "stress_strain.png", "old picture");  // the new run has none
  write(out / "notes.txt", "the user's");            // not an output: carried over
  write(out / "vtk" / "0_initial_particles.vtu", "old frame 0");
  write(out / "vtk" / "7_final_particles.vtu", "old frame 7");
  const fs::path work = out / "in_progress";
  write(work / "curve.csv", std::string(curve_bytes, 'n'));
  write(work / "summary.json", "{\"new\": 2}\n");
  write(work / "run_config.json", "{}\n");
  write(work / "checkpoint.bin", "state");
  write(work / "curve.csv.tmp", "half written");
  for (int k = 0; k < frames; ++k) write(work / "vtk" / (std::to_string(k) + "_particles.vtu"), "new frame " + std::to_string(k));
}

struct Expected {
  Files old_outputs, new_outputs, work;
};

Expected expected(const fs::path& out) {
  Expected e;
  e.old_outputs = snapshot(out, false);
  e.work = snapshot(out, true);
  for (const auto& [rel, bytes] : e.work) {
    const std::string name = rel.substr(std::string("in_progress/").size());
    if (name != "run_config.json" && name != "checkpoint.bin" && !name.ends_with(".tmp")) e.new_outputs[name] = bytes;
  }
  e.new_outputs["notes.txt"] = e.old_outputs.at("notes.txt");
  return e;
}

// The folder holds the old outputs (with the work folder as it was) or the
// new ones (with a copy of the work folder when it is kept, without any
// otherwise). Returns 'o', 'n', or 'x' for a mix.
char state(const fs::path& out, const Expected& e, bool keep_work) {
  const Files outputs = snapshot(out, false), work = snapshot(out, true);
  Files kept = e.work;
  std::erase_if(kept, [](const auto& f) { return f.first.ends_with(".tmp"); });
  if (outputs == e.old_outputs && work == e.work) return 'o';
  if (outputs == e.new_outputs && work == (keep_work ? kept : Files{})) return 'n';
  return 'x';
}

// Publishes in a child process that kills itself at its `kill_at`-th step
// (0: never); returns the number of steps when it was not killed.
int publish_in_child(const fs::path& out, bool keep_work, bool exchange, int kill_at) {
  const pid_t pid = fork();
  if (pid == 0) {
    int steps = 0;
    bdem::PublishOptions o;
    o.exchange = exchange;
    o.on_step = [&](std::string_view) {
      if (++steps == kill_at) raise(SIGKILL);
    };
    try {
      folder(out).publish(keep_work, o);
    } catch (...) {
      _exit(100);
    }
    _exit(std::min(steps, 200));
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

}  // namespace

int main() {
  const fs::path dir = fs::temp_directory_path() / ("bdem_test_publish_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "run";
  // Does this file system exchange two folders atomically?
  fs::create_directories(dir / "a");
  fs::create_directories(dir / "b");
  const bool atomic = bdem::detail::exchange_paths(dir / "a", dir / "b") == 0;
  std::printf("atomic exchange of folders in %s: %s\n", dir.c_str(), atomic ? "yes" : "no (two renames)");

  std::puts("a kill after each step of the publish: the old outputs or the new ones");
  for (const bool exchange : {true, false})
    for (const bool keep_work : {false, true}) {
      set_up(out, 3, 100);
      const int steps = publish_in_child(out, keep_work, exchange, 0);
      CHECK(steps > 5 && steps < 100);
      const Expected e = [&] {
        set_up(out, 3, 100);
        return expected(out);
      }();
      int olds = 0, news = 0, gaps = 0;
      for (int k = 1; k <= steps; ++k) {
        set_up(out, 3, 100);
        const int rc = publish_in_child(out, keep_work, exchange, k);
        CHECK(rc == -SIGKILL);
        const char before = state(out, e, keep_work);
        // Between the two renames of the fallback: no folder, the new one staged.
        const bool gap = before == 'x' && !fs::exists(out) && fs::exists(bdem::publish_retired(out));
        CHECK(before != 'x' || gap);
        folder(out).open();  // recovery
        const char after = state(out, e, keep_work);
        CHECK(after == 'o' || after == 'n');
        CHECK(gap ? after == 'n' : after == before);
        CHECK(!fs::exists(bdem::publish_staging(out)) && !fs::exists(bdem::publish_retired(out)));
        (after == 'o' ? olds : news) += 1;
        gaps += gap;
      }
      std::printf("  %s swap, %s: %d kill points: %d left the old outputs, %d the new ones "
                  "(%d between the two renames, completed by recovery)\n",
                  exchange ? "atomic exchange" : "two-rename", keep_work ? "stopped run" : "finished run",
                  steps, olds, news, gaps);
      CHECK(olds > 0 && news > 0 && gaps == (exchange && atomic ? 0 : 1));
      // Uninterrupted: the new outputs.
      set_up(out, 3, 100);
      CHECK(publish_in_child(out, keep_work, exchange, 0) == steps);
      CHECK(state(out, e, keep_work) == 'n');
    }

  std::puts("kills at random instants of a real publish (400 frames, a 4 MB curve)");
  {
    std::mt19937_64 random(12345);
    set_up(out, 400, 4u << 20);
    const Expected e = expected(out);
    const auto t0 = std::chrono::steady_clock::now();
    CHECK(publish_in_child(out, true, true, 0) == 200);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CHECK(state(out, e, true) == 'n');
    int counts[2] = {0, 0};
    for (int trial = 0; trial < 24; ++trial) {
      const bool keep_work = trial % 2 == 1;
      set_up(out, 400, 4u << 20);
      const pid_t pid = fork();
      if (pid == 0) {
        folder(out).publish(keep_work);
        _exit(0);
      }
      const double delay = std::uniform_real_distribution<double>(0, 1.2 * seconds)(random);
      std::this_thread::sleep_for(std::chrono::duration<double>(delay));
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
      const char before = state(out, e, keep_work);
      folder(out).open();
      const char after = state(out, e, keep_work);
      CHECK(before != 'x' && before == after);
      ++counts[after == 'n'];
    }
    std::printf("  publish %.3f s; 24 kills: %d left the old outputs, %d the new ones, none a mix\n", seconds,
                counts[0], counts[1]);
  }

  std::puts("a first publish creates the folder; a link to a folder is published through");
  {
    const fs::path fresh = dir / "fresh";
    write(fresh / "in_progress" / "curve.csv", "c");
    folder(fresh).publish(false);
    CHECK(snapshot(fresh, false) == (Files{{"curve.csv", "c"}}) && !fs::exists(fresh / "in_progress"));
    CHECK(fs::is_directory(fresh / "vtk"));
    fs::create_directory_symlink(fresh, dir / "link");
    write(dir / "link" / "in_progress" / "curve.csv", "d");
    folder(dir / "link").publish(false);
    CHECK(fs::is_symlink(dir / "link") && snapshot(fresh, false) == (Files{{"curve.csv", "d"}}));
  }

  std::puts("open() refuses a folder that a publish must not replace");
  {
    set_up(out, 1, 10);
    folder(out).open();
    fs::create_directories(out / "mine");
    CHECK_THROWS_WITH(folder(out).open(), "holds 'mine'", "not a file nor an output of this run");
    fs::remove(out / "mine");
    const fs::path cwd = fs::current_path();
    fs::current_path(out / "vtk");
    CHECK_THROWS_WITH(folder(out).open(), "is the current folder or holds it");
    CHECK_THROWS_WITH(folder(".").open(), "is the current folder or holds it");
    fs::current_path(cwd);
    write(dir / "file", "x");
    CHECK_THROWS_WITH(folder(dir / "file").open(), "not a folder");
    folder(dir / "absent").open();  // nothing there yet: fine
  }
  fs::remove_all(dir);
  return check::report("test_run_publish");
}
