#!/usr/bin/env bash
# Regenerates fixtures/bunny-noisy.stl and docs/images/*.png; pass --check to verify them.
set -euo pipefail
cd "$(dirname "$0")/.."
exec cargo xtask make-doc-images "$@"
