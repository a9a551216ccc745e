#!/usr/bin/env bash
# Mutation check: each deliberately broken variant of the code in scripts/mutations/ must make
# the test it names fail. Why: a check that cannot fail proves nothing; this keeps every one of
# them able to (issue 16).
#
#   bash scripts/mutation-check.sh [NAME ...]     (default: every NAME.patch in scripts/mutations/)
#
# A mutation is two files: NAME.patch, a unified diff against the repository (applied with
# `git apply` from the repository root), and NAME.test, one line: the ctest -R regex whose run
# must FAIL with the patch applied. The script copies the working tree's tracked and untracked
# (not ignored) files into a scratch directory with its own build (DRUMDEM_MUTATION_DIR, default
# ${TMPDIR:-/tmp}/drumdem-mutation-check; kept between runs, so that only the first build is a
# full one), then for each mutation: applies the patch, rebuilds incrementally (-j${JOBS:-1}),
# runs the regex, expects a failure, reverts. It first runs every regex unmutated, which must
# pass: a test that fails without the mutation would count as "caught" for nothing.
# Prints NAME / test / result (caught, MISSED, or why it could not tell) and exits 1 unless
# every mutation is caught. Logs: SCRATCH/logs/NAME.log.
set -uo pipefail

repo=$(git -C "$(dirname "$0")/.." rev-parse --show-toplevel)
mutations="$repo/scripts/mutations"
scratch=${DRUMDEM_MUTATION_DIR:-${TMPDIR:-/tmp}/drumdem-mutation-check}
jobs=${JOBS:-1}
src="$scratch/src"
logs="$scratch/logs"
mkdir -p "$src" "$logs"

names=("$@")
if [ ${#names[@]} -eq 0 ]; then
  for p in "$mutations"/*.patch; do names+=("$(basename "$p" .patch)"); done
fi
for name in "${names[@]}"; do
  if [ ! -f "$mutations/$name.patch" ] || [ ! -f "$mutations/$name.test" ]; then
    echo "mutation-check: $name needs $name.patch and $name.test in scripts/mutations/" >&2
    exit 2
  fi
done

# The scratch source: the working tree as it is (tracked and untracked-not-ignored files); files
# gone from the tree go too. Only a file whose content changed is written, with a fresh mtime:
# copying the tree's own mtimes would leave a scratch object stale when the file was edited
# after its last copy but before that copy's build finished (the object is then the newer one).
(cd "$repo" && git ls-files -z --cached --others --exclude-standard) >"$scratch/files"
incoming="$scratch/incoming"
rm -rf "$incoming" && mkdir -p "$incoming"
(cd "$repo" && tar --null -T "$scratch/files" -cf - 2>/dev/null) | tar -xf - -C "$incoming"
(cd "$incoming" && find . -type f -print0) | while IFS= read -r -d '' f; do
  if ! cmp -s "$incoming/$f" "$src/$f"; then
    mkdir -p "$(dirname "$src/$f")" && cp "$incoming/$f" "$src/$f" && touch "$src/$f"
  fi
done
rm -rf "$incoming"
(cd "$src" && find . -path ./build -prune -o -type f -print0) | while IFS= read -r -d '' f; do
  grep -qxzF "${f#./}" "$scratch/files" || rm -f "$src/$f"
done

build() {
  (cd "$src" && bash scripts/configure.sh release -DDRUMDEM_WERROR=ON &&
    cmake --build --preset release -j"$jobs")
}

echo "mutation-check: building the scratch copy in $src (a full build the first time, incremental after)"
if ! build >"$logs/_baseline-build.log" 2>&1; then
  echo "mutation-check: the unmutated scratch copy does not build; see $logs/_baseline-build.log" >&2
  exit 2
fi

baseline_ok=1
for name in "${names[@]}"; do
  regex=$(head -n1 "$mutations/$name.test")
  if ! (cd "$src" && ctest --test-dir build -j1 --no-tests=error -R "$regex") >"$logs/$name.baseline.log" 2>&1; then
    echo "mutation-check: $name's test fails without the mutation: $regex (see $logs/$name.baseline.log)" >&2
    baseline_ok=0
  fi
done
[ $baseline_ok -eq 1 ] || exit 2

missed=0
results=()
for name in "${names[@]}"; do
  regex=$(head -n1 "$mutations/$name.test")
  log="$logs/$name.log"
  if ! (cd "$src" && git apply "$mutations/$name.patch") >"$log" 2>&1; then
    result="PATCH DOES NOT APPLY"
    missed=$((missed + 1))
  elif ! build >>"$log" 2>&1; then
    result="BUILD FAILED"
    missed=$((missed + 1))
  elif (cd "$src" && ctest --test-dir build -j1 --no-tests=error -R "$regex" --output-on-failure) >>"$log" 2>&1; then
    result="MISSED"
    missed=$((missed + 1))
  else
    result="caught"
  fi
  (cd "$src" && git apply -R "$mutations/$name.patch") >>"$log" 2>&1 || true
  results+=("$(printf '%-38s %-100s %s' "$name" "$regex" "$result")")
  echo "${results[-1]}"
done
# Leave the scratch build matching the unmutated tree for the next run.
build >"$logs/_final-build.log" 2>&1 || true

echo
printf '%-38s %-100s %s\n' "NAME" "test" "result"
printf '%s\n' "${results[@]}"
echo
echo "mutation-check: $((${#names[@]} - missed)) of ${#names[@]} caught (logs: $logs)"
[ $missed -eq 0 ]
