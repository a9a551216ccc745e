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
#  4. copies every finished point.json (completed, or stopped at a fault: a result too) back to
#     docs/thesis-section4/campaign/points/, and writes the partial report of all of them into
#     docs/thesis-section4/campaign/report/ (report.md, its figures, thesis-section4/report.md).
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
finished() { find "$campaign/points" -name point.json 2>/dev/null | wc -l; }
echo "section4-campaign: $("$drumdem" --version) from $commit; $(finished) of 306 points finished before"

mkdir -p "$out/points"
for kept in "$campaign"/points/*/point.json; do
  [ -f "$kept" ] || continue
  id=$(basename "$(dirname "$kept")")
  [ -f "$out/points/$id/point.json" ] || { mkdir -p "$out/points/$id" && cp "$kept" "$out/points/$id/point.json"; }
done

started=$(date +%s)
status=0
timeout -s INT "$budget" "$drumdem" study "$study" --out "$out" --jobs 2 || status=$?
echo "section4-campaign: the study ran $(($(date +%s) - started)) s (exit $status: 0 finished, 124 stopped at the budget)"

copied=0
for done in "$out"/points/*/point.json; do
  [ -f "$done" ] || continue
  jq -e '.retry != true' "$done" >/dev/null || continue  # interrupted: not a result yet
  id=$(basename "$(dirname "$done")")
  mkdir -p "$campaign/points/$id"
  cmp -s "$done" "$campaign/points/$id/point.json" || { cp "$done" "$campaign/points/$id/point.json"; copied=$((copied + 1)); }
done
echo "section4-campaign: $copied points new or changed; $(finished) of 306 finished"
if [ "$(finished)" -eq 0 ]; then
  echo "section4-campaign: no point has finished yet, so there is no report; the running points keep their" \
    "checkpoints in $out (run this again to go on from them while that folder is there)"
  exit 0
fi

"$drumdem" study "$study" --out "$out" --report-only
rm -rf "$campaign/report"
mkdir -p "$campaign/report"
cp "$out"/report.md "$out"/points.csv "$campaign/report/"
find "$out" -maxdepth 1 -name '*.png' -exec cp {} "$campaign/report/" \;
[ -d "$out/thesis-section4" ] && cp -r "$out/thesis-section4" "$campaign/report/"
echo "section4-campaign: the partial report is in $campaign/report/report.md; commit $campaign"
