# Sourced by the scripts that time this tree against an earlier commit
# (compare_engine_versions.sh, compare_bench_step.sh).
#   build_at_commit COMMIT SRC BUILD TARGET [cmake options...]: TARGET of
#     COMMIT, from a worktree at SRC (made once), built in BUILD, Release;
#   build_here TARGET: TARGET of this tree (the release preset).
build_at_commit() {
  local commit=$1 src=$2 build=$3 target=$4
  shift 4
  if [ ! -d "$src" ]; then git worktree add -f --detach "$src" "$commit" > /dev/null; fi
  cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release -DBDEM_BUILD_TESTS=OFF "$@" > /dev/null
  cmake --build "$build" -j "$(nproc)" --target "$target" > /dev/null
}
build_here() {
  cmake --preset release > /dev/null
  cmake --build --preset release -j "$(nproc)" --target "$1" > /dev/null
}
