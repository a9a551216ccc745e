#!/usr/bin/env bash
# Runs the whole section-4 grid (studies/thesis-section4.toml: 306 runs, about 23 h of this 2-core
# VM by --plan) across sessions that each have a few hours, none of which keeps runs/:
#  1. builds the one frozen commit named in docs/thesis-section4/campaign/commit, in a worktree of
#     its own (DRUMDEM_CAMPAIGN_DIR, default ${TMPDIR:-/tmp}/drumdem-section4-campaign; kept, so
#     that only the first session of a machine builds it);
#  2. puts back the points finished so far (docs/thesis-section4/campaign/points/ID/point.json)
#     into runs/thesis-section4/points/: a build of the same commit has the same engine and build
#     fingerprints, so the study takes each of them as already done, without its frames;
#  3. runs the study with --jobs 2 for BUDGET seconds, then stops it the way Ctrl-C does (the
#     running points keep their checkpoints in runs/, and go on from them if runs/ is still there);
#  4. once the grid has finished, gives what is left of BUDGET to its stand-ins
#     (studies/thesis-section4-stand-ins.toml, this checkout's: the frozen commit predates them; the
#     frozen build runs them, into runs/thesis-section4/stand-ins/, kept under
#     docs/thesis-section4/campaign/stand-ins/ the same way). That study file and its scene are
#     read from this checkout, so they must not change while the campaign lasts (a changed scene
#     makes the report below refuse the grid's points, whose identity holds its text);
#  5. copies every finished point.json (completed, or stopped at a fault: a result too) back to
#     docs/thesis-section4/campaign/points/, and writes the partial report of all of them into
#     docs/thesis-section4/campaign/report/ (report.md, its figures, thesis-section4/report.md).
#     The report is written by this checkout's build when there is one (build/app/drumdem, with
#     this checkout's studies/thesis-section4.toml, which names the stand-ins: its claims report
#     judges a grid configuration that stopped on its stand-in), otherwise by the frozen build.
# Commit docs/thesis-section4/campaign/ afterwards. The frozen commit is not this checkout's: the
# scene and study files are read from the frozen worktree, so that every point has one identity.
#
#   bash scripts/section4-campaign.sh BUDGET_SECONDS
set -euo pipefail
if [ $# -ne 1 ] || ! [[ $1 =~ ^[0-9]+$ ]]; then
  echo "usage: bash scripts/section4-campaign.sh BUDGET_SECONDS (the study's wall time this session)" >&2
  exit 2
fi
budget=$1
repo=$(git -C "$(dirname "$0")/.." rev-parse --show-toplevel)
campaign="$repo/docs/thesis-section4/campaign"
commit=$(tr -d '[:space:]' <"$campaign/commit")
frozen=${DRUMDEM_CAMPAIGN_DIR:-${TMPDIR:-/tmp}/drumdem-section4-campaign}
out="$repo/runs/thesis-section4"
command -v jq >/dev/null || { echo "section4-campaign: needs jq (scripts/install-deps.sh installs it)" >&2; exit 2; }

if [ ! -d "$frozen/.git" ] && [ ! -f "$frozen/.git" ]; then
  git -C "$repo" worktree prune
  git -C "$repo" worktree add --detach "$frozen" "$commit"
fi
[ "$(git -C "$frozen" rev-parse HEAD)" = "$(git -C "$repo" rev-parse "$commit^{commit}")" ] || {
  echo "section4-campaign: $frozen holds $(git -C "$frozen" rev-parse --short HEAD), not the frozen $commit;" \
    "remove it or set DRUMDEM_CAMPAIGN_DIR" >&2
  exit 2
}
drumdem="$frozen/build/app/drumdem"
[ -x "$drumdem" ] || (cd "$frozen" && bash scripts/build.sh drumdem)
study="$frozen/studies/thesis-section4.toml"
count() { find "$1" -name point.json 2>/dev/null | wc -l || true; }  # a folder not made yet: 0
finished() { count "$campaign/points"; }
echo "section4-campaign: $("$drumdem" --version) from $commit; $(finished) of 306 points finished before"

stand_ins="$repo/studies/thesis-section4-stand-ins.toml"
restore() {  # kept -> runs
  mkdir -p "$2"
  for kept in "$1"/*/point.json; do
    [ -f "$kept" ] || continue
    id=$(basename "$(dirname "$kept")")
    [ -f "$2/$id/point.json" ] || { mkdir -p "$2/$id" && cp "$kept" "$2/$id/point.json"; }
  done
}
restore "$campaign/points" "$out/points"
restore "$campaign/stand-ins/points" "$out/stand-ins/points"

started=$(date +%s)
status=0
timeout -s INT "$budget" "$drumdem" study "$study" --out "$out" --jobs 2 || status=$?
echo "section4-campaign: the study ran $(($(date +%s) - started)) s (exit $status: 0 finished, 124 stopped at the budget)"
left=$((budget - ($(date +%s) - started)))
if [ "$status" -eq 0 ] && [ "$left" -gt 60 ]; then
  timeout -s INT "$left" "$drumdem" study "$stand_ins" --out "$out/stand-ins" --jobs 2 || status=$?
  echo "section4-campaign: its stand-ins ran until $(date -u +%H:%M:%S) (exit $status: 0 finished, 124 stopped at the budget)"
fi

copied=0
keep() {  # runs -> kept
  for done in "$1"/*/point.json; do
    [ -f "$done" ] || continue
    jq -e '.retry != true' "$done" >/dev/null || continue  # interrupted: not a result yet
    id=$(basename "$(dirname "$done")")
    mkdir -p "$2/$id"
    cmp -s "$done" "$2/$id/point.json" || { cp "$done" "$2/$id/point.json"; copied=$((copied + 1)); }
  done
}
keep "$out/points" "$campaign/points"
keep "$out/stand-ins/points" "$campaign/stand-ins/points"
stand_ins_finished=$(count "$campaign/stand-ins/points")
echo "section4-campaign: $copied points new or changed; $(finished) of 306 finished, and $stand_ins_finished of 30 stand-ins"
if [ "$(finished)" -eq 0 ]; then
  echo "section4-campaign: no point has finished yet, so there is no report; the running points keep their" \
    "checkpoints in $out (run this again to go on from them while that folder is there)"
  exit 0
fi

checkout_drumdem="$repo/build/app/drumdem"
if [ -x "$checkout_drumdem" ] &&
  "$checkout_drumdem" study "$repo/studies/thesis-section4.toml" --out "$out" --plan >/dev/null 2>&1; then
  "$checkout_drumdem" study "$repo/studies/thesis-section4.toml" --out "$out" --report-only
else
  echo "section4-campaign: no build of this checkout that reads its studies/thesis-section4.toml" \
    "(bash scripts/build.sh drumdem): the frozen build writes the report, without the stand-ins"
  "$drumdem" study "$study" --out "$out" --report-only
fi
rm -rf "$campaign/report"
mkdir -p "$campaign/report"
cp "$out"/report.md "$out"/points.csv "$campaign/report/"
find "$out" -maxdepth 1 -name '*.png' -exec cp {} "$campaign/report/" \;
[ -d "$out/thesis-section4" ] && cp -r "$out/thesis-section4" "$campaign/report/"
echo "section4-campaign: the partial report is in $campaign/report/report.md; commit $campaign"
