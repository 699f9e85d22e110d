#!/usr/bin/env bash
# The main demo: install the dependencies, build, and run the Table 1 scenario of the paper.
# Outputs (CSV logs and figures) go to out/table1/.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"

bash scripts/install_deps.sh
bash scripts/build.sh build

OUT=out/table1
build/apps/cli/cpwalk run scenarios/table1.yaml --out "$OUT"

echo
echo "demo: figures:"
found=0
while IFS= read -r f; do
  echo "  $ROOT/$f"
  found=1
done < <(find "$OUT" -type f \( -name '*.png' -o -name '*.pdf' -o -name '*.svg' \) | sort)
if ((found == 0)); then
  echo "  (none found under $ROOT/$OUT)" >&2
  exit 1
fi
