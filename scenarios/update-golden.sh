#!/bin/sh
# Regenerates scenarios/golden/*.golden: runs every scenario of scenarios/
# in virtual time with --update-golden. Review the diff before committing.
#   scenarios/update-golden.sh [path/to/director]
set -e
here=$(cd "$(dirname "$0")" && pwd)
director=${1:-$here/../build/bin/director}
for s in "$here"/*.yaml; do
  case $(basename "$s") in rig-*|realtime-*) continue ;; esac
  "$director" bench --virtual -q --report "${TMPDIR:-/tmp}/director-golden/$(basename "$s" .yaml)" \
    --golden "$here/golden" --update-golden "$s" || true
done
